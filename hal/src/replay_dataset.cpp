#include "wayword/hal/replay_dataset.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>

#include "wayword/hal/replay_text.h"

namespace wayword::hal {

namespace fs = std::filesystem;
using replay_text::LineCursor;
using replay_text::parseFiniteDouble;
using replay_text::parseTimestamp;
using replay_text::splitFields;

namespace {

constexpr std::size_t kMaxFields = 16;
using Fields = std::array<std::string_view, kMaxFields>;

/* Parsing state of one list file: its name for messages and the last timestamp. */
class ListParser
{
public:
	explicit ListParser(std::string path) : path_(std::move(path)) {}

	Status error(int line, const std::string &what) const
	{
		return makeError(StatusCode::kParseError, path_, ":", line, ": ", what);
	}

	/* Checks the field count and parses the leading timestamp, which must not go back. */
	Status timestampAndCount(const Fields &fields, std::size_t count, std::size_t expected,
				 const char *layout, int line, Timestamp &t)
	{
		if (count != expected)
			return error(line, detail::concat("expected ", expected, " fields '", layout,
							  "', found ", count));
		if (!parseTimestamp(fields[0], t))
			return error(line, detail::concat("timestamp '", fields[0], "' is not a number"));
		if (haveLast_ && t < last_)
			return error(line, detail::concat("timestamp ", replay_text::formatTimestamp(t),
							  " goes backwards (previous line: ",
							  replay_text::formatTimestamp(last_), ")"));
		last_ = t;
		haveLast_ = true;
		return Status::ok();
	}

	Status number(std::string_view field, const char *name, int line, double &out) const
	{
		if (!parseFiniteDouble(field, out))
			return error(line, detail::concat(name, " '", field, "' is not a finite number"));
		return Status::ok();
	}

	const std::string &path() const { return path_; }

private:
	std::string path_;
	Timestamp last_ = 0;
	bool haveLast_ = false;
};

/* Runs `parseLine` on each content line of an optional or required file. */
Status forEachLine(const std::string &path, bool required, bool &present,
		   const std::function<Status(std::string_view, int)> &parseLine)
{
	std::error_code ec;
	present = fs::exists(path, ec);
	if (!present)
		return required ? makeError(StatusCode::kNotFound, path, ": required file is missing")
				: Status::ok();
	if (!fs::is_regular_file(path, ec))
		return makeError(StatusCode::kIoError, path, ": is not a regular file");
	Expected<std::string> content = replay_text::readFile(path);
	if (!content)
		return content.status();
	LineCursor cursor(*content);
	std::string_view line;
	int number = 0;
	while (cursor.next(line, number))
		WAYWORD_RETURN_IF_ERROR(parseLine(line, number));
	return Status::ok();
}

Status parseImageList(const std::string &directory, const std::string &name,
		      std::vector<ImageEntry> &out)
{
	ListParser parser(directory + "/" + name);
	bool present = false;
	Status status = forEachLine(parser.path(), true, present, [&](std::string_view line, int number) {
		Fields fields;
		const std::size_t count = splitFields(line, fields);
		ImageEntry entry;
		WAYWORD_RETURN_IF_ERROR(parser.timestampAndCount(fields, count, 2, "t FILE", number,
								 entry.timestamp));
		entry.path = std::string(fields[1]);
		entry.line = number;
		std::error_code ec;
		const fs::path image = fs::path(directory) / entry.path;
		if (!fs::is_regular_file(image, ec))
			return parser.error(number, "image " + entry.path + " is missing");
		out.push_back(std::move(entry));
		return Status::ok();
	});
	WAYWORD_RETURN_IF_ERROR(status);
	if (out.empty())
		return makeError(StatusCode::kParseError, parser.path(), ": lists no images");
	return Status::ok();
}

Status parsePoseList(const std::string &path, bool &present, std::vector<VioPose> &out)
{
	ListParser parser(path);
	return forEachLine(path, false, present, [&](std::string_view line, int number) {
		Fields fields;
		const std::size_t count = splitFields(line, fields);
		VioPose pose;
		WAYWORD_RETURN_IF_ERROR(parser.timestampAndCount(fields, count, 8,
								 "t tx ty tz qx qy qz qw", number,
								 pose.timestamp));
		static constexpr const char *kNames[] = {"tx", "ty", "tz", "qx", "qy", "qz", "qw"};
		double values[7];
		for (std::size_t i = 0; i < 7; ++i)
			WAYWORD_RETURN_IF_ERROR(parser.number(fields[i + 1], kNames[i], number, values[i]));
		const double norm = std::sqrt(values[3] * values[3] + values[4] * values[4] +
					      values[5] * values[5] + values[6] * values[6]);
		if (std::abs(norm - 1.0) > 1e-3)
			return parser.error(number, detail::concat("quaternion norm is ", norm,
								   ", expected 1"));
		pose.T_world_camera.translation = {values[0], values[1], values[2]};
		pose.T_world_camera.rotation = {values[3], values[4], values[5], values[6]};
		out.push_back(pose);
		return Status::ok();
	});
}

Status parseImu(const std::string &path, bool &present, std::vector<ImuSample> &out)
{
	ListParser parser(path);
	return forEachLine(path, false, present, [&](std::string_view line, int number) {
		Fields fields;
		const std::size_t count = splitFields(line, fields);
		ImuSample sample;
		WAYWORD_RETURN_IF_ERROR(parser.timestampAndCount(fields, count, 7, "t ax ay az gx gy gz",
								 number, sample.timestamp));
		static constexpr const char *kNames[] = {"ax", "ay", "az", "gx", "gy", "gz"};
		for (std::size_t i = 0; i < 3; ++i) {
			WAYWORD_RETURN_IF_ERROR(parser.number(fields[i + 1], kNames[i], number, sample.accel[i]));
			WAYWORD_RETURN_IF_ERROR(parser.number(fields[i + 4], kNames[i + 3], number, sample.gyro[i]));
		}
		out.push_back(sample);
		return Status::ok();
	});
}

Status parseLexicon(const std::string &path, bool &present, std::vector<std::string> &out)
{
	return forEachLine(path, false, present, [&](std::string_view line, int) {
		const std::size_t first = line.find_first_not_of(" \t");
		const std::size_t last = line.find_last_not_of(" \t\r");
		out.emplace_back(line.substr(first, last - first + 1));
		return Status::ok();
	});
}

Status parseWords(const std::string &path, bool &present, std::vector<WordTruth> &out)
{
	ListParser parser(path);
	return forEachLine(path, false, present, [&](std::string_view line, int number) {
		Fields fields;
		const std::size_t count = splitFields(line, fields);
		WordTruth word;
		WAYWORD_RETURN_IF_ERROR(parser.timestampAndCount(fields, count, 10,
								 "t TEXT u0 v0 u1 v1 u2 v2 u3 v3",
								 number, word.timestamp));
		word.text = std::string(fields[1]);
		for (std::size_t i = 0; i < 8; ++i)
			WAYWORD_RETURN_IF_ERROR(parser.number(fields[i + 2], "corner coordinate", number,
							      word.quad[i]));
		out.push_back(std::move(word));
		return Status::ok();
	});
}

Status parseLandmarksGt(const std::string &path, bool &present, std::vector<LandmarkTruth> &out)
{
	ListParser parser(path);
	return forEachLine(path, false, present, [&](std::string_view line, int number) {
		Fields fields;
		const std::size_t count = splitFields(line, fields);
		if (count != 9)
			return parser.error(number, detail::concat("expected 9 fields 'TEXT x y z nx ny nz w h', found ",
								   count));
		LandmarkTruth landmark;
		landmark.text = std::string(fields[0]);
		static constexpr const char *kNames[] = {"x", "y", "z", "nx", "ny", "nz", "w", "h"};
		double values[8];
		for (std::size_t i = 0; i < 8; ++i)
			WAYWORD_RETURN_IF_ERROR(parser.number(fields[i + 1], kNames[i], number, values[i]));
		landmark.position = {values[0], values[1], values[2]};
		landmark.normal = {values[3], values[4], values[5]};
		landmark.width = values[6];
		landmark.height = values[7];
		out.push_back(std::move(landmark));
		return Status::ok();
	});
}

} /* namespace */

Expected<ReplayDataset> ReplayDataset::open(const std::string &directory)
{
	std::error_code ec;
	if (!fs::is_directory(directory, ec))
		return makeError(StatusCode::kNotFound, directory, ": not a directory");
	if (fs::is_empty(directory, ec))
		return makeError(StatusCode::kNotFound, directory,
				 ": directory is empty (a replay needs rgb.txt, depth.txt and calibration.yaml)");

	ReplayDataset dataset;
	dataset.directory_ = directory;
	while (dataset.directory_.size() > 1 && dataset.directory_.back() == '/')
		dataset.directory_.pop_back();
	const std::string &dir = dataset.directory_;

	Expected<Calibration> calibration = readCalibration(dir + "/calibration.yaml");
	if (!calibration)
		return calibration.status();
	dataset.calibration_ = *calibration;

	WAYWORD_RETURN_IF_ERROR(parseImageList(dir, "rgb.txt", dataset.rgb_));
	WAYWORD_RETURN_IF_ERROR(parseImageList(dir, "depth.txt", dataset.depth_));
	WAYWORD_RETURN_IF_ERROR(parsePoseList(dir + "/odometry.txt", dataset.hasOdometry_, dataset.odometry_));
	WAYWORD_RETURN_IF_ERROR(parseImu(dir + "/imu.txt", dataset.hasImu_, dataset.imu_));
	WAYWORD_RETURN_IF_ERROR(parsePoseList(dir + "/groundtruth.txt", dataset.hasGroundTruth_,
					      dataset.groundTruth_));
	WAYWORD_RETURN_IF_ERROR(parseLexicon(dir + "/lexicon.txt", dataset.hasLexicon_, dataset.lexicon_));
	WAYWORD_RETURN_IF_ERROR(parseWords(dir + "/words.txt", dataset.hasWords_, dataset.words_));
	WAYWORD_RETURN_IF_ERROR(parseLandmarksGt(dir + "/landmarks_gt.txt", dataset.hasLandmarksGt_,
						 dataset.landmarksGt_));
	return dataset;
}

std::string ReplayDataset::imagePath(const ImageEntry &entry) const
{
	return (fs::path(directory_) / entry.path).string();
}

Timestamp ReplayDataset::firstTimestamp() const
{
	Timestamp first = std::numeric_limits<Timestamp>::max();
	if (!rgb_.empty()) first = std::min(first, rgb_.front().timestamp);
	if (!depth_.empty()) first = std::min(first, depth_.front().timestamp);
	if (!odometry_.empty()) first = std::min(first, odometry_.front().timestamp);
	if (!imu_.empty()) first = std::min(first, imu_.front().timestamp);
	return first;
}

Timestamp ReplayDataset::lastTimestamp() const
{
	Timestamp last = std::numeric_limits<Timestamp>::min();
	if (!rgb_.empty()) last = std::max(last, rgb_.back().timestamp);
	if (!depth_.empty()) last = std::max(last, depth_.back().timestamp);
	if (!odometry_.empty()) last = std::max(last, odometry_.back().timestamp);
	if (!imu_.empty()) last = std::max(last, imu_.back().timestamp);
	return last;
}

} /* namespace wayword::hal */
