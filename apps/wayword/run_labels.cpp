#include "run_labels.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <utility>

namespace wayword::app {
namespace {

/* "1448.400000" -> nanoseconds, exactly: digits, optionally a point and at most nine more. */
bool parseSeconds(const std::string &text, Timestamp &out)
{
	const std::size_t point = text.find('.');
	const std::string whole = text.substr(0, point), fraction = point == std::string::npos ? "" : text.substr(point + 1);
	if (whole.empty() || fraction.size() > 9 || (point != std::string::npos && fraction.empty()))
		return false;
	const auto digits = [](const std::string &s) { return std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; }); };
	if (!digits(whole) || !digits(fraction) || whole.size() > 10)
		return false;
	Timestamp seconds = 0, nanos = 0;
	std::from_chars(whole.data(), whole.data() + whole.size(), seconds);
	std::string padded = fraction;
	padded.resize(9, '0');
	std::from_chars(padded.data(), padded.data() + padded.size(), nanos);
	out = seconds * kNanosecondsPerSecond + nanos;
	return true;
}

bool parseNumber(const std::string &text, double &out)
{
	const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
	return ec == std::errc() && end == text.data() + text.size() && std::isfinite(out);
}

/* The fields of each line that is neither blank nor a '#' comment, with its 1-based number. */
template <typename PerLine>
Status forEachLine(const std::string &path, std::size_t fieldCount, const char *layout, PerLine perLine)
{
	std::ifstream in(path);
	if (!in)
		return makeError(StatusCode::kNotFound, path, ": cannot open (a `wayword run` output directory holds it)");
	std::string line;
	for (int number = 1; std::getline(in, line); ++number) {
		if (line.empty() || line[0] == '#')
			continue;
		std::istringstream split(line);
		std::vector<std::string> fields;
		for (std::string f; split >> f;)
			fields.push_back(f);
		if (fields.empty())
			continue;
		if (fields.size() != fieldCount)
			return makeError(StatusCode::kParseError, path, ":", number, ": expected ", fieldCount, " fields '", layout, "', found ", fields.size());
		WAYWORD_RETURN_IF_ERROR(perLine(fields, number));
	}
	return Status::ok();
}

} /* namespace */

Expected<RunLabels> readRunLabels(const std::string &runDir, int minReadings)
{
	/* The landmarks of the final map. */
	std::map<int, std::string> landmarks;
	const std::string landmarksPath = runDir + "/landmarks.txt";
	WAYWORD_RETURN_IF_ERROR(forEachLine(landmarksPath, 8, "id TEXT x y z sxx syy szz", [&](const std::vector<std::string> &f, int line) -> Status {
		int id = -1;
		const auto [end, ec] = std::from_chars(f[0].data(), f[0].data() + f[0].size(), id);
		if (ec != std::errc() || end != f[0].data() + f[0].size() || id < 0)
			return makeError(StatusCode::kParseError, landmarksPath, ":", line, ": landmark id '", f[0], "' is not a non-negative integer");
		landmarks[id] = f[1];
		return Status::ok();
	}));

	/* The mapper's decisions: (time, text) -> the landmarks the readings went to, in order. */
	std::map<std::pair<Timestamp, std::string>, std::vector<int>> placed;
	std::map<int, int> readingsOf;
	const std::string associationsPath = runDir + "/associations.txt";
	WAYWORD_RETURN_IF_ERROR(forEachLine(associationsPath, 8, "timestamp OUTCOME landmark TEXT mahalanobis2 x y z", [&](const std::vector<std::string> &f, int line) -> Status {
		Timestamp t = 0;
		if (!parseSeconds(f[0], t))
			return makeError(StatusCode::kParseError, associationsPath, ":", line, ": timestamp '", f[0], "' is not a decimal number of seconds");
		const std::string &outcome = f[1];
		if (outcome != "mapped" && outcome != "loop_closure" && outcome != "promoted" && outcome != "rejected")
			return makeError(StatusCode::kParseError, associationsPath, ":", line, ": outcome '", outcome, "' is not mapped, loop_closure, promoted or rejected");
		int id = -1;
		const auto [end, ec] = std::from_chars(f[2].data(), f[2].data() + f[2].size(), id);
		if (ec != std::errc() || end != f[2].data() + f[2].size())
			return makeError(StatusCode::kParseError, associationsPath, ":", line, ": landmark '", f[2], "' is not an integer");
		/* A gated-out reading is kept in the order, as no landmark, so later readings of the frame still pair up. */
		const bool kept = outcome != "rejected";
		placed[{t, f[3]}].push_back(kept ? id : -1);
		if (kept)
			++readingsOf[id];
		return Status::ok();
	}));

	RunLabels labels;
	std::set<std::string> used;
	std::map<std::pair<Timestamp, std::string>, std::size_t> taken;
	const std::string detectionsPath = runDir + "/detections.txt";
	WAYWORD_RETURN_IF_ERROR(forEachLine(detectionsPath, 11, "timestamp TEXT score u0 v0 u1 v1 u2 v2 u3 v3", [&](const std::vector<std::string> &f, int line) -> Status {
		hal::WordTruth word;
		if (!parseSeconds(f[0], word.timestamp))
			return makeError(StatusCode::kParseError, detectionsPath, ":", line, ": timestamp '", f[0], "' is not a decimal number of seconds");
		double score = 0.0;
		if (!parseNumber(f[2], score))
			return makeError(StatusCode::kParseError, detectionsPath, ":", line, ": score '", f[2], "' is not a finite number");
		for (std::size_t k = 0; k < 8; ++k)
			if (!parseNumber(f[3 + k], word.quad[k]))
				return makeError(StatusCode::kParseError, detectionsPath, ":", line, ": corner coordinate '", f[3 + k], "' is not a finite number");
		word.text = f[1];
		++labels.readings;
		/* Readings without depth have no association: they are not labels. */
		const auto key = std::make_pair(word.timestamp, word.text);
		const auto it = placed.find(key);
		std::size_t &next = taken[key];
		if (it == placed.end() || next >= it->second.size()) {
			++labels.without_landmark;
			return Status::ok();
		}
		const int id = it->second[next++];
		if (id < 0 || !landmarks.count(id) || landmarks[id] != word.text) {
			++labels.without_landmark;
			return Status::ok();
		}
		if (readingsOf[id] < minReadings) {
			++labels.weak_landmark;
			return Status::ok();
		}
		used.insert(word.text);
		labels.words.push_back(std::move(word));
		return Status::ok();
	}));
	labels.map_texts.assign(used.begin(), used.end());
	return labels;
}

} /* namespace wayword::app */
