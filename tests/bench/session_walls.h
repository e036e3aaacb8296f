// The walls of a recorded or simulated session for the text-spotter benchmarks: each
// RGB frame's depth frame in a WallRectifier, so word windows are rectified onto their
// wall as the pipeline decodes them. Needs the pipeline library (WAYWORD_BENCH_RECTIFY).
#pragma once

#include <algorithm>
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "wayword/pipeline/pipeline.h"
#include "wayword/pipeline/replay_rectifier.h"

namespace wayword::bench {

class SessionWalls
{
public:
	SessionWalls() = default;
	SessionWalls(const SessionWalls &) = delete; /* the rectifier borrows the dataset */
	SessionWalls &operator=(const SessionWalls &) = delete;

	/* Opens `dir`, whose rgb.txt must list `rgbFrames` frames; an empty string when it did, else why not. */
	std::string open(const std::string &dir, std::size_t rgbFrames, const textspot::RectifierConfig &config = {})
	{
		Expected<hal::ReplayDataset> opened = hal::ReplayDataset::open(dir);
		if (!opened)
			return opened.status().toString();
		if (opened->rgb().size() != rgbFrames)
			return "rgb.txt lists differ";
		dataset_.emplace(std::move(*opened));
		walls_ = std::make_unique<pipeline::ReplayRectifier>(*dataset_, true, config);
		return {};
	}
	/* The rectifier holding the depth frame of RGB frame `frame`; null when not opened. */
	textspot::WallRectifier *at(std::size_t frame) { return walls_ ? walls_->at(dataset_->rgb()[frame].timestamp) : nullptr; }
	/*
	 * How far the image of a point `depth` metres ahead of the camera moves over an
	 * exposure of `seconds` centred on RGB frame `frame`, by the VIO poses (odometry.txt,
	 * interpolated), px: the motion blur of the frame, as the simulator renders it.
	 * False without odometry.
	 */
	bool streakAt(std::size_t frame, double seconds, double depth, double &dx, double &dy) const
	{
		if (!dataset_ || dataset_->odometry().size() < 2)
			return false;
		const std::vector<hal::VioPose> &odometry = dataset_->odometry();
		const auto poseAt = [&](Timestamp t) {
			auto b = std::lower_bound(odometry.begin(), odometry.end(), t, [](const hal::VioPose &p, Timestamp at) { return p.timestamp < at; });
			b = b == odometry.end() ? b - 1 : b == odometry.begin() ? b + 1 : b;
			const auto a = b - 1;
			return pipeline::interpolatePose(a->timestamp, pipeline::toIsometry(a->T_world_camera), b->timestamp, pipeline::toIsometry(b->T_world_camera), t);
		};
		const Timestamp t = dataset_->rgb()[frame].timestamp, half = static_cast<Timestamp>(seconds * 0.5e9);
		const Eigen::Vector3d P = poseAt(t) * Eigen::Vector3d(0, 0, depth);
		const Eigen::Vector3d from = poseAt(t - half).inverse() * P, to = poseAt(t + half).inverse() * P;
		const hal::CameraIntrinsics &rgb = dataset_->calibration().rgb;
		dx = rgb.fx * (to.x() / to.z() - from.x() / from.z());
		dy = rgb.fy * (to.y() / to.z() - from.y() / from.z());
		return true;
	}
	/* The rectifier with the counts of every frame so far; null when not opened. */
	const textspot::WallRectifier *rectifier() const { return walls_ ? &walls_->rectifier() : nullptr; }

private:
	std::optional<hal::ReplayDataset> dataset_;
	std::unique_ptr<pipeline::ReplayRectifier> walls_;
};

} /* namespace wayword::bench */
