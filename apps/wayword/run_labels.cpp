#include "run_labels.h"

#include <array>
#include <charconv>
#include <map>
#include <set>
#include <string_view>
#include <utility>

#include "wayword/hal/replay_text.h"

namespace wayword::app {
namespace {

using hal::replay_text::LineCursor;
using hal::replay_text::parseFiniteDouble;
using hal::replay_text::parseTimestamp;
using hal::replay_text::splitFields;

/* The longest line layout of the three files (detections.txt). */
constexpr std::size_t kMaxFields = 11;
using Fields = std::array<std::string_view, kMaxFields>;

bool parseInt(std::string_view text, int &out)
{
	const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
	return ec == std::errc() && end == text.data() + text.size();
}

/* The fields of each line that is neither blank nor a '#' comment, with its 1-based number. */
template <typename PerLine>
Status forEachLine(const std::string &path, std::size_t fieldCount, const char *layout, PerLine perLine)
{
	const Expected<std::string> content = hal::replay_text::readFile(path);
	if (!content)
		return makeError(content.status().code(), content.status().message(), " (a `wayword run` output directory holds it)");
	LineCursor cursor(*content);
	std::string_view line;
	int number = 0;
	Fields fields;
	while (cursor.next(line, number)) {
		const std::size_t found = splitFields(line, fields);
		if (found != fieldCount)
			return makeError(StatusCode::kParseError, path, ":", number, ": expected ", fieldCount, " fields '", layout, "', found ", found);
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
	WAYWORD_RETURN_IF_ERROR(forEachLine(landmarksPath, 8, "id TEXT x y z sxx syy szz", [&](const Fields &f, int line) -> Status {
		int id = -1;
		if (!parseInt(f[0], id) || id < 0)
			return makeError(StatusCode::kParseError, landmarksPath, ":", line, ": landmark id '", f[0], "' is not a non-negative integer");
		landmarks[id] = std::string(f[1]);
		return Status::ok();
	}));

	/* The mapper's decisions: (time, text) -> the landmarks the readings went to, in order. */
	std::map<std::pair<Timestamp, std::string>, std::vector<int>> placed;
	std::map<int, int> readingsOf;
	const std::string associationsPath = runDir + "/associations.txt";
	WAYWORD_RETURN_IF_ERROR(forEachLine(associationsPath, 8, "timestamp OUTCOME landmark TEXT mahalanobis2 x y z", [&](const Fields &f, int line) -> Status {
		Timestamp t = 0;
		if (!parseTimestamp(f[0], t))
			return makeError(StatusCode::kParseError, associationsPath, ":", line, ": timestamp '", f[0], "' is not a decimal number of seconds");
		const std::string_view outcome = f[1];
		if (outcome != "mapped" && outcome != "loop_closure" && outcome != "promoted" && outcome != "verified" && outcome != "rejected")
			return makeError(StatusCode::kParseError, associationsPath, ":", line, ": outcome '", outcome,
					 "' is not mapped, loop_closure, promoted, verified or rejected");
		int id = -1;
		if (!parseInt(f[2], id))
			return makeError(StatusCode::kParseError, associationsPath, ":", line, ": landmark '", f[2], "' is not an integer");
		/* A gated-out reading is kept in the order, as no landmark, so later readings of the frame still pair up. */
		const bool kept = outcome != "rejected";
		placed[{t, std::string(f[3])}].push_back(kept ? id : -1);
		if (kept)
			++readingsOf[id];
		return Status::ok();
	}));

	RunLabels labels;
	std::set<std::string> used;
	std::map<std::pair<Timestamp, std::string>, std::size_t> taken;
	const std::string detectionsPath = runDir + "/detections.txt";
	WAYWORD_RETURN_IF_ERROR(forEachLine(detectionsPath, 11, "timestamp TEXT score u0 v0 u1 v1 u2 v2 u3 v3", [&](const Fields &f, int line) -> Status {
		hal::WordTruth word;
		if (!parseTimestamp(f[0], word.timestamp))
			return makeError(StatusCode::kParseError, detectionsPath, ":", line, ": timestamp '", f[0], "' is not a decimal number of seconds");
		double score = 0.0;
		if (!parseFiniteDouble(f[2], score))
			return makeError(StatusCode::kParseError, detectionsPath, ":", line, ": score '", f[2], "' is not a finite number");
		for (std::size_t k = 0; k < 8; ++k)
			if (!parseFiniteDouble(f[3 + k], word.quad[k]))
				return makeError(StatusCode::kParseError, detectionsPath, ":", line, ": corner coordinate '", f[3 + k], "' is not a finite number");
		word.text = std::string(f[1]);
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
