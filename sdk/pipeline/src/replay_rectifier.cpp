#include "wayword/pipeline/replay_rectifier.h"

#include <cstdlib>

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

} /* namespace wayword::pipeline */
