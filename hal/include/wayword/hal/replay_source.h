#pragma once

#include <memory>
#include <string>
#include <vector>

#include "wayword/hal/frame_pool.h"
#include "wayword/hal/replay_dataset.h"
#include "wayword/hal/source.h"

namespace wayword::hal {

struct ReplayOptions {
	/*
	 * Playback speed relative to the recording: 0 delivers as fast as possible,
	 * 1 paces at real time, 2 at twice real time, and so on.
	 */
	double speed = 0.0;
	/* Frame buffers per image stream: the depth of the queues behind the source, plus 2. */
	std::size_t pool_frames = 8;
	/* Skip the optional streams the caller does not want. */
	bool deliver_imu = true;
	bool deliver_odometry = true;
};

/*
 * ReplaySource: plays back a recorded session directory (REPLAY_FORMAT.md) as one
 * merged, time-ordered stream of RGB, depth, VIO and IMU samples.
 *
 * The text files are parsed and validated when it opens (ReplayDataset); images are
 * decoded lazily, straight into buffers of two frame pools sized from the
 * calibration, so playback allocates no frame memory. An image that cannot be
 * decoded, has the wrong size or (depth) is not 16-bit stops playback with an error
 * naming the list file, line and image. Samples with equal timestamps come out in
 * the order IMU, VIO, depth, RGB.
 *
 * Thread contract: thread-bound (see Source).
 */
class ReplaySource final : public Source
{
public:
	static Expected<std::unique_ptr<ReplaySource>> open(const std::string &directory,
							     ReplayOptions options = {});

	const SourceInfo &info() const override { return info_; }
	Status next(Sample &out) override;
	SourceStats stats() const override;

	const ReplayDataset &dataset() const { return dataset_; }

private:
	ReplaySource(ReplayDataset dataset, ReplayOptions options);

	Status decodeIntoPool(const ImageEntry &entry, const char *list, const char *stream, std::size_t size,
			      const CameraIntrinsics &camera, int type, int flags, FramePool &pool, FrameRef &buffer);
	Status decodeRgb(const ImageEntry &entry, std::uint64_t sequence, Sample &out);
	Status decodeDepth(const ImageEntry &entry, std::uint64_t sequence, Sample &out);
	void pace(Timestamp t);

	ReplayDataset dataset_;
	ReplayOptions options_;
	SourceInfo info_;
	std::unique_ptr<FramePool> rgbPool_;
	std::unique_ptr<FramePool> depthPool_;
	std::vector<std::uint8_t> fileBuffer_;

	std::size_t rgbNext_ = 0;
	std::size_t depthNext_ = 0;
	std::size_t odometryNext_ = 0;
	std::size_t imuNext_ = 0;

	bool paceStarted_ = false;
	Timestamp paceWallStart_ = 0;
	Timestamp paceStreamStart_ = 0;
	SourceStats stats_;
};

} /* namespace wayword::hal */
