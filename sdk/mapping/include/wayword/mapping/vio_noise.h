#pragma once

// How far the device's VIO is trusted between two keyframes. VIO drift is
// correlated: a slowly varying velocity bias and a yaw random walk. A smoother that
// takes the steps as independent must make each one loose enough for their sum to
// hold the drift over a loop (0.04 m per sqrt(m) held 0.41 m after 54 m), and then
// every reading's noise bends the path from step to step. So the drift rate (metres
// of position error per metre walked, world frame) is a state of the smoother, one
// per keyframe: a step is trusted for what the VIO does over 0.3 m (0.01 m per
// sqrt(m)), and the drift adds up linearly, as it does. The rate is a first-order
// Gauss-Markov process over the distance walked: a device's drift, 1 % of the
// distance (drift_rate_sigma), decorrelating over about 100 m of walking
// (drift_rate_correlation_m). drift_rate_sigma 0 leaves the rate out (then
// horizontal_sigma_per_sqrt_m must hold the loop's drift, as it did: 0.04). Roll and
// pitch of a gravity-aligned VIO are observable and get a small constant.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace wayword::mapping {

struct VioNoiseModel {
	double horizontal_sigma_per_sqrt_m = 0.01;  /* m per sqrt(m walked), each horizontal axis, beyond the drift rate's */
	double vertical_sigma_per_sqrt_m = 0.004;   /* m per sqrt(m walked) */
	double translation_sigma_floor = 0.002;     /* m per keyframe step (standing still) */
	double yaw_sigma_per_sqrt_m = 0.0016;       /* rad per sqrt(m walked) */
	double yaw_sigma_floor = 0.0005;            /* rad per keyframe step */
	double tilt_sigma = 0.0005;                 /* rad per keyframe step, roll and pitch */
	/* A step longer than this (m) or a gap longer than max_gap (s) is a VIO jump or gap. */
	double max_step = 1.5;
	double max_gap = 1.0;
	double jump_sigma = 1.0;                    /* m and rad: what a jump or a gap is trusted to */
	/*
	 * The VIO's drift rate (metres of error per metre walked, world frame) as a state of
	 * the smoother, one per keyframe, so that the steps can be trusted for what they
	 * are locally while their error still adds up linearly over a loop. drift_rate_sigma:
	 * its spread, each horizontal axis (0: no drift states, the steps alone). From one
	 * keyframe to the next it keeps exp(-walked / drift_rate_correlation_m) of itself
	 * and takes the rest anew.
	 */
	double drift_rate_sigma = 0.01;
	double drift_rate_vertical_sigma = 0.001;
	double drift_rate_correlation_m = 100.0;

	bool modelsDriftRate() const { return drift_rate_sigma > 0.0; }
};

/*
 * Covariance of the relative pose T_a_b = T_w_a^-1 T_w_b in the body tangent of the
 * between factor (dt, dtheta in frame b), from the model. `jump` widens it to
 * jump_sigma (the VIO reset or skipped).
 */
Eigen::Matrix<double, 6, 6> vioRelativeCovariance(const Eigen::Isometry3d &T_w_a, const Eigen::Isometry3d &T_w_b,
						  const VioNoiseModel &model, bool jump);

/*
 * Position variance (m^2, each horizontal axis) that the drift rate alone gathers over
 * `walked` metres, L, from its stationary spread sigma with correlation length l: the
 * integral of the process, 2 sigma^2 l^2 (L / l - 1 + exp(-L / l)). Zero where the rate
 * is not modelled.
 */
double vioDriftVariance(const VioNoiseModel &model, double walked);

} /* namespace wayword::mapping */
