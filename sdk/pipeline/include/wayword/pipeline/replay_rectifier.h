#pragma once

#include <cstddef>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "wayword/hal/replay_dataset.h"
#include "wayword/textspot/wall_rectifier.h"

namespace wayword::pipeline {

/*
 * ReplayRectifier: the spotter's wall rectifier fed with the depth frame nearest each
 * RGB frame of a replay (within 100 ms), as the pipeline's source pairs them, and
 * with gravity from the VIO pose nearest it (the scene priors' vertical), for
 * tools that walk a replay's frames themselves (`wayword spot`, `wayword train`,
 * benchmarks) instead of running the pipeline.
 *
 * Thread contract: thread-bound. Ownership: borrows the dataset (which must outlive
 * it); owns the rectifier and the current depth image. Reading a depth PNG allocates:
 * this is a tool path, not the fixed-memory pipeline.
 */
class ReplayRectifier
{
public:
	ReplayRectifier(const hal::ReplayDataset &dataset, bool enabled, const textspot::RectifierConfig &config = {});

	/* The rectifier holding the depth frame of the RGB frame at t; null when disabled or without depth frames. */
	textspot::WallRectifier *at(Timestamp t);
	/* The rectifier itself, for its counts (windows rectified, and without a wall by reason). */
	const textspot::WallRectifier &rectifier() const { return rectifier_; }

private:
	const hal::ReplayDataset &dataset_;
	bool enabled_;
	textspot::WallRectifier rectifier_;
	std::size_t next_ = 0, nextPose_ = 0;
	cv::Mat depth_;
};

/*
 * The motion blur of a replay's RGB frame at t over an exposure of `exposure` seconds,
 * px, as the pipeline takes it: motionStreak over the replay's VIO segment around t
 * (the last one when t is past its end). Zero without two VIO poses.
 */
Eigen::Vector2d replayMotionStreak(const hal::ReplayDataset &dataset, Timestamp t, double exposure);

} /* namespace wayword::pipeline */
