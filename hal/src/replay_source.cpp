#include "wayword/hal/replay_source.h"

#include <limits>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "image_file.h"

namespace wayword::hal {

Expected<std::unique_ptr<ReplaySource>> ReplaySource::open(const std::string &directory,
							    ReplayOptions options)
{
	if (!(options.speed >= 0.0) || options.speed > 1000.0)
		return makeError(StatusCode::kInvalidArgument, "replay speed ", options.speed,
				 " is outside 0 (as fast as possible) .. 1000");
	if (options.pool_frames < 1)
		return makeError(StatusCode::kInvalidArgument, "replay needs at least 1 frame buffer");

	Expected<ReplayDataset> dataset = ReplayDataset::open(directory);
	if (!dataset)
		return dataset.status();

	std::unique_ptr<ReplaySource> source(new ReplaySource(std::move(*dataset), options));
	const Calibration &calibration = source->dataset_.calibration();
	const auto pixels = [](const CameraIntrinsics &camera) {
		return static_cast<std::size_t>(camera.width) * static_cast<std::size_t>(camera.height);
	};
	Expected<std::unique_ptr<FramePool>> rgbPool =
		FramePool::create(options.pool_frames, pixels(calibration.rgb) * 3);
	if (!rgbPool)
		return rgbPool.status();
	Expected<std::unique_ptr<FramePool>> depthPool =
		FramePool::create(options.pool_frames, pixels(calibration.depth) * 2);
	if (!depthPool)
		return depthPool.status();
	source->rgbPool_ = std::move(*rgbPool);
	source->depthPool_ = std::move(*depthPool);
	return source;
}

ReplaySource::ReplaySource(ReplayDataset dataset, ReplayOptions options)
	: dataset_(std::move(dataset)), options_(options)
{
	info_.uri = "replay:" + dataset_.directory();
	info_.calibration = dataset_.calibration();
	info_.lexicon = dataset_.lexicon();
	info_.has_odometry = dataset_.hasOdometry() && options_.deliver_odometry;
	info_.has_imu = dataset_.hasImu() && options_.deliver_imu;
}

SourceStats ReplaySource::stats() const
{
	SourceStats stats = stats_;
	stats.frames_dropped_pool_empty = rgbPool_->exhausted() + depthPool_->exhausted();
	return stats;
}

void ReplaySource::pace(Timestamp t)
{
	if (options_.speed <= 0.0)
		return;
	if (!paceStarted_) {
		paceStarted_ = true;
		paceWallStart_ = MonotonicClock::now();
		paceStreamStart_ = t;
		return;
	}
	const double offset = static_cast<double>(t - paceStreamStart_) / options_.speed;
	sleepUntil(paceWallStart_ + static_cast<Duration>(offset));
}

Status ReplaySource::next(Sample &out)
{
	constexpr Timestamp kNone = std::numeric_limits<Timestamp>::max();
	for (;;) {
		const auto &imu = dataset_.imu();
		const auto &odometry = dataset_.odometry();
		const auto &depth = dataset_.depth();
		const auto &rgb = dataset_.rgb();
		const Timestamp tImu = options_.deliver_imu && imuNext_ < imu.size()
					       ? imu[imuNext_].timestamp : kNone;
		const Timestamp tVio = options_.deliver_odometry && odometryNext_ < odometry.size()
					       ? odometry[odometryNext_].timestamp : kNone;
		const Timestamp tDepth = depthNext_ < depth.size() ? depth[depthNext_].timestamp : kNone;
		const Timestamp tRgb = rgbNext_ < rgb.size() ? rgb[rgbNext_].timestamp : kNone;
		const Timestamp t = std::min(std::min(tImu, tVio), std::min(tDepth, tRgb));
		if (t == kNone)
			return Status(StatusCode::kEndOfStream, "");

		pace(t);
		/* Ties: IMU, VIO, depth, RGB, so a frame's motion is known when it arrives. */
		if (t == tImu) {
			out = imu[imuNext_++];
		} else if (t == tVio) {
			out = odometry[odometryNext_++];
		} else if (t == tDepth) {
			const std::uint64_t sequence = depthNext_;
			Status status = decodeDepth(depth[depthNext_++], sequence, out);
			if (status.code() == StatusCode::kResourceExhausted)
				continue; /* counted by the pool */
			WAYWORD_RETURN_IF_ERROR(status);
		} else {
			const std::uint64_t sequence = rgbNext_;
			Status status = decodeRgb(rgb[rgbNext_++], sequence, out);
			if (status.code() == StatusCode::kResourceExhausted)
				continue;
			WAYWORD_RETURN_IF_ERROR(status);
		}
		++stats_.delivered;
		return Status::ok();
	}
}

namespace {

Status imageError(const std::string &directory, const char *list, const ImageEntry &entry,
		  const std::string &what)
{
	return makeError(StatusCode::kParseError, directory, "/", list, ":", entry.line, ": image ",
			 entry.path, " ", what);
}

} /* namespace */

/*
 * Decodes the image in fileBuffer_ straight into a buffer of `pool`. OpenCV reuses a
 * destination of the right size and type, so a changed data pointer means the image
 * did not match the calibration.
 */
Status ReplaySource::decodeIntoPool(const ImageEntry &entry, const char *list, const char *stream, std::size_t size,
				    const CameraIntrinsics &camera, int type, int flags, FramePool &pool, FrameRef &buffer)
{
	buffer = pool.acquire();
	if (!buffer)
		return makeError(StatusCode::kResourceExhausted, stream, " frame pool empty");
	cv::Mat pixels(camera.height, camera.width, type, buffer.data());
	try {
		cv::Mat encoded(1, static_cast<int>(size), CV_8U, fileBuffer_.data());
		if (cv::imdecode(encoded, flags, &pixels).empty())
			pixels.release();
	} catch (const cv::Exception &e) {
		return imageError(dataset_.directory(), list, entry, "cannot be decoded: " + e.err);
	}
	if (pixels.empty())
		return imageError(dataset_.directory(), list, entry, "cannot be decoded (truncated or corrupt)");
	if (pixels.data != buffer.data())
		return imageError(dataset_.directory(), list, entry,
				  detail::concat("is ", pixels.cols, "x", pixels.rows, " but calibration.yaml says ", stream,
						 " is ", camera.width, "x", camera.height));
	return Status::ok();
}

Status ReplaySource::decodeRgb(const ImageEntry &entry, std::uint64_t sequence, Sample &out)
{
	const CameraIntrinsics &camera = dataset_.calibration().rgb;
	std::size_t size = 0;
	Status read = readFileInto(dataset_.imagePath(entry), fileBuffer_, size);
	if (!read)
		return imageError(dataset_.directory(), "rgb.txt", entry, "cannot be read: " + read.message());

	/*
	 * OpenCV leaves the output untouched when no codec recognises the bytes, and
	 * libjpeg fills a truncated JPEG with grey, so both are checked here first.
	 */
	const std::uint8_t *bytes = fileBuffer_.data();
	const bool isPng = size >= 8 && bytes[0] == 0x89 && bytes[1] == 'P' && bytes[2] == 'N' && bytes[3] == 'G';
	const bool isJpeg = size >= 4 && bytes[0] == 0xFF && bytes[1] == 0xD8 && bytes[2] == 0xFF;
	if (!isPng && !isJpeg)
		return imageError(dataset_.directory(), "rgb.txt", entry,
				  "cannot be decoded: not a PNG or JPEG file");
	if (isJpeg && !(bytes[size - 2] == 0xFF && bytes[size - 1] == 0xD9))
		return imageError(dataset_.directory(), "rgb.txt", entry,
				  "cannot be decoded: JPEG is truncated (no end-of-image marker)");

	FrameRef buffer;
	WAYWORD_RETURN_IF_ERROR(decodeIntoPool(entry, "rgb.txt", "rgb", size, camera, CV_8UC3,
					       cv::IMREAD_COLOR | cv::IMREAD_IGNORE_ORIENTATION, *rgbPool_, buffer));

	RgbFrame frame;
	frame.timestamp = entry.timestamp;
	frame.sequence = sequence;
	frame.width = camera.width;
	frame.height = camera.height;
	frame.format = PixelFormat::kBgr8;
	frame.buffer = std::move(buffer);
	out = std::move(frame);
	return Status::ok();
}

Status ReplaySource::decodeDepth(const ImageEntry &entry, std::uint64_t sequence, Sample &out)
{
	const Calibration &calibration = dataset_.calibration();
	const CameraIntrinsics &camera = calibration.depth;
	std::size_t size = 0;
	Status read = readFileInto(dataset_.imagePath(entry), fileBuffer_, size);
	if (!read)
		return imageError(dataset_.directory(), "depth.txt", entry, "cannot be read: " + read.message());

	int bitDepth = 0, colourType = 0, width = 0, height = 0;
	if (!pngHeader(fileBuffer_.data(), size, bitDepth, colourType, width, height))
		return imageError(dataset_.directory(), "depth.txt", entry,
				  "is not a PNG (depth must be 16-bit single-channel PNG)");
	if (bitDepth != 16 || colourType != 0)
		return imageError(dataset_.directory(), "depth.txt", entry,
				  detail::concat("is a ", bitDepth, "-bit PNG of colour type ", colourType,
						 "; depth must be 16-bit grey (type 0)"));

	FrameRef buffer;
	WAYWORD_RETURN_IF_ERROR(decodeIntoPool(entry, "depth.txt", "depth", size, camera, CV_16UC1, cv::IMREAD_UNCHANGED,
					       *depthPool_, buffer));

	DepthFrame frame;
	frame.timestamp = entry.timestamp;
	frame.sequence = sequence;
	frame.width = camera.width;
	frame.height = camera.height;
	frame.scale = calibration.depth_scale;
	frame.buffer = std::move(buffer);
	out = std::move(frame);
	return Status::ok();
}

} /* namespace wayword::hal */
