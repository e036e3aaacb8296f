#include "wayword/pipeline/replay_rectifier.h"

#include <algorithm>
#include <cstdlib>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "wayword/pipeline/pipeline.h"

namespace wayword::pipeline {

ReplayRectifier::ReplayRectifier(const hal::ReplayDataset &dataset, bool enabled, const textspot::RectifierConfig &config)
	: dataset_(dataset), enabled_(enabled && !dataset.depth().empty()),
	  rectifier_(makeRectifier(dataset.calibration(), PipelineConfig{}.depth, config))
{
}

textspot::WallRectifier *ReplayRectifier::at(Timestamp t)
{
	if (!enabled_)
		return nullptr;
	const auto &depths = dataset_.depth();
	while (next_ + 1 < depths.size() && std::llabs(depths[next_ + 1].timestamp - t) <= std::llabs(depths[next_].timestamp - t))
		++next_;
	depth_.release();
	if (std::llabs(depths[next_].timestamp - t) <= 100'000'000) /* 100 ms, as the pipeline's pairing */
		depth_ = cv::imread(dataset_.imagePath(depths[next_]), cv::IMREAD_UNCHANGED);
	/* Gravity from the VIO pose nearest the frame, for the scene priors. */
	const auto &poses = dataset_.odometry();
	while (nextPose_ + 1 < poses.size() && std::llabs(poses[nextPose_ + 1].timestamp - t) <= std::llabs(poses[nextPose_].timestamp - t))
		++nextPose_;
	if (!poses.empty())
		rectifier_.setDown(gravityInCamera(toIsometry(poses[nextPose_].T_world_camera)));
	const bool usable = depth_.type() == CV_16UC1 && depth_.isContinuous();
	rectifier_.setDepth({usable ? depth_.ptr<std::uint16_t>() : nullptr, depth_.cols, depth_.rows, dataset_.calibration().depth_scale});
	return &rectifier_;
}

Eigen::Vector2d replayMotionStreak(const hal::ReplayDataset &dataset, Timestamp t, double exposure)
{
	const std::vector<hal::VioPose> &poses = dataset.odometry();
	if (poses.size() < 2 || exposure <= 0.0)
		return Eigen::Vector2d::Zero();
	auto b = std::lower_bound(poses.begin(), poses.end(), t, [](const hal::VioPose &p, Timestamp at) { return p.timestamp < at; });
	b = b == poses.end() ? b - 1 : b == poses.begin() ? b + 1 : b;
	const auto a = b - 1;
	return motionStreak(a->timestamp, toIsometry(a->T_world_camera), b->timestamp, toIsometry(b->T_world_camera), exposure,
			    dataset.calibration().rgb.fx, dataset.calibration().rgb.fy);
}

} /* namespace wayword::pipeline */
