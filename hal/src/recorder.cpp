#include "wayword/hal/recorder.h"

#include <filesystem>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "wayword/hal/replay_text.h"

namespace wayword::hal {

namespace fs = std::filesystem;
using replay_text::formatDouble;
using replay_text::tokenOfText;

namespace {

constexpr const char *kPoseHeader = "# timestamp tx ty tz qx qy qz qw\n";

/* One text line built in a fixed buffer, so recording a sample allocates no line. */
class Line
{
public:
	Line &timestamp(Timestamp t) { return text(formatTimestamp(t)); }
	Line &number(double value) { return text(formatDouble(value)); }
	Line &text(std::string_view value)
	{
		if (length_ > 0 && length_ < sizeof(buffer_))
			buffer_[length_++] = ' ';
		for (char c : value) {
			if (length_ >= sizeof(buffer_) - 2)
				break;
			buffer_[length_++] = c;
		}
		return *this;
	}
	Status writeTo(std::FILE *file, const std::string &path)
	{
		buffer_[length_++] = '\n';
		if (std::fwrite(buffer_, 1, length_, file) != length_)
			return makeError(StatusCode::kIoError, path, ": write failed (disk full?)");
		return Status::ok();
	}

private:
	char buffer_[1024];
	std::size_t length_ = 0;
};

Status writeWholeFile(const std::string &path, const std::string &header,
		      const std::vector<std::string> &lines)
{
	std::unique_ptr<std::FILE, int (*)(std::FILE *)> file(std::fopen(path.c_str(), "w"), &std::fclose);
	if (!file)
		return makeError(StatusCode::kIoError, path, ": cannot create");
	bool ok = std::fputs(header.c_str(), file.get()) >= 0;
	for (const std::string &line : lines)
		ok = ok && std::fputs(line.c_str(), file.get()) >= 0 && std::fputc('\n', file.get()) != EOF;
	if (!ok || std::fflush(file.get()) != 0)
		return makeError(StatusCode::kIoError, path, ": write failed");
	return Status::ok();
}

} /* namespace */

Expected<std::unique_ptr<Recorder>> Recorder::create(const std::string &directory,
						      const Calibration &calibration,
						      RecorderOptions options)
{
	if (options.rgb_extension != ".png" && options.rgb_extension != ".jpg")
		return makeError(StatusCode::kInvalidArgument, "recorder: rgb_extension '",
				 options.rgb_extension, "' must be .png or .jpg");
	std::error_code ec;
	if (fs::exists(fs::path(directory) / "rgb.txt", ec) && !options.overwrite)
		return makeError(StatusCode::kFailedPrecondition, directory,
				 ": already holds a replay (rgb.txt); choose another directory or overwrite");
	fs::create_directories(fs::path(directory) / "rgb", ec);
	if (ec)
		return makeError(StatusCode::kIoError, directory, "/rgb: cannot create: ", ec.message());
	fs::create_directories(fs::path(directory) / "depth", ec);
	if (ec)
		return makeError(StatusCode::kIoError, directory, "/depth: cannot create: ", ec.message());
	WAYWORD_RETURN_IF_ERROR(writeCalibration(directory + "/calibration.yaml", calibration));

	std::unique_ptr<Recorder> recorder(new Recorder(directory, std::move(options)));
	recorder->calibration_ = calibration;
	return recorder;
}

Recorder::Recorder(std::string directory, RecorderOptions options)
	: directory_(std::move(directory)), options_(std::move(options))
{
}

Recorder::~Recorder()
{
	(void)close();
}

Status Recorder::openList(const char *name, const char *header, std::FILE *&file)
{
	if (file)
		return Status::ok();
	const std::string path = directory_ + "/" + name;
	file = std::fopen(path.c_str(), "w");
	if (!file)
		return makeError(StatusCode::kIoError, path, ": cannot create");
	/* A large buffer: one write system call per many lines. */
	std::setvbuf(file, nullptr, _IOFBF, 1 << 16);
	if (std::fputs(header, file) < 0)
		return makeError(StatusCode::kIoError, path, ": write failed");
	return Status::ok();
}

Status Recorder::checkOrder(Timestamp t, Timestamp &last, const char *stream)
{
	if (t < last)
		return makeError(StatusCode::kInvalidArgument, "recorder: ", stream, " timestamp ",
				 formatTimestamp(t), " is before the previous one (",
				 formatTimestamp(last), ")");
	last = t;
	return Status::ok();
}

std::string Recorder::imageName(const char *folder, Timestamp t, bool repeatsPrevious,
				int &repeat, const char *extension)
{
	std::string name = std::string(folder) + "/" + formatTimestamp(t);
	repeat = repeatsPrevious ? repeat + 1 : 0;
	if (repeat > 0)
		name += "_" + std::to_string(repeat);
	return name + extension;
}

Status Recorder::write(const Sample &sample)
{
	Status status = std::visit(
		[this](const auto &s) -> Status {
			using T = std::decay_t<decltype(s)>;
			if constexpr (std::is_same_v<T, RgbFrame>)
				return writeRgb(s);
			else if constexpr (std::is_same_v<T, DepthFrame>)
				return writeDepth(s);
			else if constexpr (std::is_same_v<T, VioPose>)
				return writeOdometry(s);
			else
				return writeImu(s);
		},
		sample);
	if (!status && firstError_.isOk())
		firstError_ = status;
	return status;
}

Status Recorder::writeRgb(const RgbFrame &frame)
{
	if (frame.width != calibration_.rgb.width || frame.height != calibration_.rgb.height)
		return makeError(StatusCode::kInvalidArgument, "recorder: rgb frame is ", frame.width, "x",
				 frame.height, ", calibration says ", calibration_.rgb.width, "x",
				 calibration_.rgb.height);
	if (!frame.buffer)
		return makeError(StatusCode::kInvalidArgument, "recorder: rgb frame without pixels");
	const bool repeatsPrevious = rgbCount_ > 0 && frame.timestamp == lastRgb_;
	if (rgbCount_ > 0)
		WAYWORD_RETURN_IF_ERROR(checkOrder(frame.timestamp, lastRgb_, "rgb"));
	lastRgb_ = frame.timestamp;
	const std::string name = imageName("rgb", frame.timestamp, repeatsPrevious, rgbRepeat_,
					   options_.rgb_extension.c_str());

	const int type = frame.format == PixelFormat::kGray8 ? CV_8UC1 : CV_8UC3;
	cv::Mat pixels(frame.height, frame.width, type, frame.buffer.data());
	std::vector<int> params;
	if (options_.rgb_extension == ".png")
		params = {cv::IMWRITE_PNG_COMPRESSION, options_.png_compression};
	else
		params = {cv::IMWRITE_JPEG_QUALITY, options_.jpeg_quality};
	const std::string path = directory_ + "/" + name;
	try {
		if (!cv::imwrite(path, pixels, params))
			return makeError(StatusCode::kIoError, path, ": cannot write image");
	} catch (const cv::Exception &e) {
		return makeError(StatusCode::kIoError, path, ": cannot write image: ", e.err);
	}
	WAYWORD_RETURN_IF_ERROR(openList("rgb.txt", "# color images\n# timestamp filename\n", rgbList_));
	Line line;
	WAYWORD_RETURN_IF_ERROR(line.timestamp(frame.timestamp).text(name).writeTo(rgbList_, directory_ + "/rgb.txt"));
	++rgbCount_;
	return Status::ok();
}

Status Recorder::writeDepth(const DepthFrame &frame)
{
	if (frame.width != calibration_.depth.width || frame.height != calibration_.depth.height)
		return makeError(StatusCode::kInvalidArgument, "recorder: depth frame is ", frame.width, "x",
				 frame.height, ", calibration says ", calibration_.depth.width, "x",
				 calibration_.depth.height);
	if (!frame.buffer)
		return makeError(StatusCode::kInvalidArgument, "recorder: depth frame without pixels");
	const bool repeatsPrevious = depthCount_ > 0 && frame.timestamp == lastDepth_;
	if (depthCount_ > 0)
		WAYWORD_RETURN_IF_ERROR(checkOrder(frame.timestamp, lastDepth_, "depth"));
	lastDepth_ = frame.timestamp;
	const std::string name = imageName("depth", frame.timestamp, repeatsPrevious, depthRepeat_, ".png");

	cv::Mat pixels(frame.height, frame.width, CV_16UC1, frame.buffer.data());
	const std::string path = directory_ + "/" + name;
	try {
		if (!cv::imwrite(path, pixels, {cv::IMWRITE_PNG_COMPRESSION, options_.png_compression}))
			return makeError(StatusCode::kIoError, path, ": cannot write image");
	} catch (const cv::Exception &e) {
		return makeError(StatusCode::kIoError, path, ": cannot write image: ", e.err);
	}
	WAYWORD_RETURN_IF_ERROR(openList("depth.txt", "# depth maps\n# timestamp filename\n", depthList_));
	Line line;
	WAYWORD_RETURN_IF_ERROR(line.timestamp(frame.timestamp).text(name).writeTo(depthList_, directory_ + "/depth.txt"));
	++depthCount_;
	return Status::ok();
}

Status Recorder::writeOdometry(const VioPose &pose)
{
	if (odometryCount_ > 0)
		WAYWORD_RETURN_IF_ERROR(checkOrder(pose.timestamp, lastOdometry_, "odometry"));
	lastOdometry_ = pose.timestamp;
	WAYWORD_RETURN_IF_ERROR(openList("odometry.txt", (std::string("# VIO poses T_world_camera\n") + kPoseHeader).c_str(),
					 odometryList_));
	Line line;
	line.timestamp(pose.timestamp);
	for (double v : pose.T_world_camera.translation)
		line.number(v);
	for (double v : pose.T_world_camera.rotation)
		line.number(v);
	WAYWORD_RETURN_IF_ERROR(line.writeTo(odometryList_, directory_ + "/odometry.txt"));
	++odometryCount_;
	return Status::ok();
}

Status Recorder::writeImu(const ImuSample &sample)
{
	if (imuCount_ > 0)
		WAYWORD_RETURN_IF_ERROR(checkOrder(sample.timestamp, lastImu_, "imu"));
	lastImu_ = sample.timestamp;
	WAYWORD_RETURN_IF_ERROR(openList("imu.txt", "# IMU samples in the IMU frame (m/s^2, rad/s)\n"
						    "# timestamp ax ay az gx gy gz\n", imuList_));
	Line line;
	line.timestamp(sample.timestamp);
	for (double v : sample.accel)
		line.number(v);
	for (double v : sample.gyro)
		line.number(v);
	WAYWORD_RETURN_IF_ERROR(line.writeTo(imuList_, directory_ + "/imu.txt"));
	++imuCount_;
	return Status::ok();
}

Status Recorder::writeLexicon(const std::vector<std::string> &lexicon)
{
	return writeWholeFile(directory_ + "/lexicon.txt", "# task lexicon, one word or phrase a line\n", lexicon);
}

Status Recorder::writeGroundTruth(const std::vector<VioPose> &poses)
{
	std::vector<std::string> lines;
	lines.reserve(poses.size());
	for (const VioPose &pose : poses) {
		std::string line = formatTimestamp(pose.timestamp);
		for (double v : pose.T_world_camera.translation)
			line += " " + formatDouble(v);
		for (double v : pose.T_world_camera.rotation)
			line += " " + formatDouble(v);
		lines.push_back(std::move(line));
	}
	return writeWholeFile(directory_ + "/groundtruth.txt",
			      std::string("# ground truth T_world_camera (evaluation only)\n") + kPoseHeader, lines);
}

Status Recorder::writeWords(const std::vector<WordTruth> &words)
{
	std::vector<std::string> lines;
	lines.reserve(words.size());
	for (const WordTruth &word : words) {
		std::string line = formatTimestamp(word.timestamp) + " " + tokenOfText(word.text);
		for (double v : word.quad)
			line += " " + formatDouble(v);
		lines.push_back(std::move(line));
	}
	return writeWholeFile(directory_ + "/words.txt",
			      "# visible lexicon words (evaluation only)\n# timestamp TEXT u0 v0 u1 v1 u2 v2 u3 v3\n",
			      lines);
}

Status Recorder::writeLandmarksGt(const std::vector<LandmarkTruth> &landmarks)
{
	std::vector<std::string> lines;
	lines.reserve(landmarks.size());
	for (const LandmarkTruth &landmark : landmarks) {
		std::string line = tokenOfText(landmark.text);
		for (double v : landmark.position)
			line += " " + formatDouble(v);
		for (double v : landmark.normal)
			line += " " + formatDouble(v);
		line += " " + formatDouble(landmark.width) + " " + formatDouble(landmark.height);
		lines.push_back(std::move(line));
	}
	return writeWholeFile(directory_ + "/landmarks_gt.txt",
			      "# text landmarks (evaluation only)\n# TEXT x y z nx ny nz w h\n", lines);
}

Status Recorder::close()
{
	/* rgb.txt and depth.txt are required: an empty recording still has them. */
	if (!rgbList_ && firstError_.isOk() && !directory_.empty())
		(void)openList("rgb.txt", "# color images\n# timestamp filename\n", rgbList_);
	if (!depthList_ && firstError_.isOk() && !directory_.empty())
		(void)openList("depth.txt", "# depth maps\n# timestamp filename\n", depthList_);
	for (std::FILE **file : {&rgbList_, &depthList_, &odometryList_, &imuList_}) {
		if (*file) {
			if (std::fclose(*file) != 0 && firstError_.isOk())
				firstError_ = makeError(StatusCode::kIoError, directory_, ": closing a list file failed");
			*file = nullptr;
		}
	}
	directory_.clear();
	return firstError_;
}

} /* namespace wayword::hal */
