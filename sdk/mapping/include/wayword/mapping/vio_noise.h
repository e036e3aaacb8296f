#pragma once

// How far the device's VIO is trusted between two keyframes. VIO drift is
// correlated (a slowly varying velocity bias, a yaw random walk), but a smoother
// assumes independent steps; the model therefore grows with the square root of the
// distance walked, with coefficients chosen so that the accumulated uncertainty
// matches the drift measured over a loop (tens of metres), not over one step: on
// the default simulated session the VIO is off by 0.41 m per horizontal axis (RMS)
// after 54 m, and 0.04 * sqrt(54) = 0.29 m, so the gate (3.4 sigma) admits it.
// Roll and pitch of a gravity-aligned VIO are observable and get a small constant.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace wayword::mapping {

struct VioNoiseModel {
	double horizontal_sigma_per_sqrt_m = 0.04;  /* m per sqrt(m walked), each horizontal axis */
	double vertical_sigma_per_sqrt_m = 0.004;   /* m per sqrt(m walked) */
	double translation_sigma_floor = 0.002;     /* m per keyframe step (standing still) */
	double yaw_sigma_per_sqrt_m = 0.0016;       /* rad per sqrt(m walked) */
	double yaw_sigma_floor = 0.0005;            /* rad per keyframe step */
	double tilt_sigma = 0.0005;                 /* rad per keyframe step, roll and pitch */
	/* A step longer than this (m) or a gap longer than max_gap (s) is a VIO jump or gap. */
	double max_step = 1.5;
	double max_gap = 1.0;
	double jump_sigma = 1.0;                    /* m and rad: what a jump or a gap is trusted to */
};

/*
 * Covariance of the relative pose T_a_b = T_w_a^-1 T_w_b in the body tangent of the
 * between factor (dt, dtheta in frame b), from the model. `jump` widens it to
 * jump_sigma (the VIO reset or skipped).
 */
Eigen::Matrix<double, 6, 6> vioRelativeCovariance(const Eigen::Isometry3d &T_w_a, const Eigen::Isometry3d &T_w_b,
						  const VioNoiseModel &model, bool jump);

} /* namespace wayword::mapping */
