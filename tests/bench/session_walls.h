// The walls of a recorded or simulated session for the text-spotter benchmarks: each
// RGB frame's depth frame in a WallRectifier, so word windows are rectified onto their
// wall as the pipeline decodes them. Needs the pipeline library (WAYWORD_BENCH_RECTIFY).
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>

#include <Eigen/Core>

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
	/* The motion blur of RGB frame `frame` over an exposure of `seconds`, px, as the pipeline takes it (replayMotionStreak); false when not opened. */
	bool streakAt(std::size_t frame, double seconds, double &dx, double &dy) const
	{
		if (!dataset_)
			return false;
		const Eigen::Vector2d streak = pipeline::replayMotionStreak(*dataset_, dataset_->rgb()[frame].timestamp, seconds);
		dx = streak.x(), dy = streak.y();
		return true;
	}
	/* The rectifier with the counts of every frame so far; null when not opened. */
	const textspot::WallRectifier *rectifier() const { return walls_ ? &walls_->rectifier() : nullptr; }

private:
	std::optional<hal::ReplayDataset> dataset_;
	std::unique_ptr<pipeline::ReplayRectifier> walls_;
};

} /* namespace wayword::bench */
