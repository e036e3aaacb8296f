#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "wayword/core/status.h"
#include "wayword/hal/sim/world.h"

namespace wayword::hal::sim {

/*
 * WalkTrajectory: a person walking the corridor loop with a phone, as a smooth
 * function of time.
 *
 * The walker follows the corridor centreline with a slow lateral wander, at a speed
 * that drifts between min_speed and max_speed and sometimes stops in front of a
 * sign; the head turns towards signs within aim_distance, sweeps slowly from side
 * to side, and bobs with each step. Position and yaw/pitch/roll are sampled every
 * 5 ms and used as control points of uniform cubic B-splines, so the pose is C2:
 * acceleration and angular velocity are continuous, as they are for a real body.
 *
 * Thread contract: immutable after build(); any thread may evaluate it.
 */
class WalkTrajectory
{
public:
	/* `max_duration` <= 0: walk all the scene's laps. */
	static Expected<WalkTrajectory> build(const World &world, std::uint64_t seed, double max_duration);

	double duration() const { return duration_; }

	/* T_world_camera of the RGB camera's optical frame at time t (s from start). */
	Eigen::Isometry3d cameraPose(double t) const;

	/* Distance walked (m) by time t. */
	double distance(double t) const;

	/* The walker's loop length and the number of laps actually walked. */
	double loopLength() const { return loopLength_; }

	static constexpr double kKnotSpacing = 0.005; /* s */

private:
	struct Knot {
		double x, y, z, yaw, pitch, roll, s;
	};
	Knot evaluate(double t) const;

	std::vector<Knot> knots_;
	double duration_ = 0.0;
	double loopLength_ = 0.0;
};

/* The fixed rotation from the walker's body (x forward, y left, z up) to the optical frame. */
Eigen::Matrix3d bodyToCameraRotation();

} /* namespace wayword::hal::sim */
