#pragma once

#include <array>
#include <cstdint>
#include <random>

#include <Eigen/Geometry>

#include "wayword/hal/samples.h"
#include "wayword/hal/sim/scene.h"
#include "wayword/hal/sim/trajectory.h"

namespace wayword::hal::sim {

/*
 * ImuSimulator: accelerometer and gyro readings consistent with the trajectory.
 *
 * Specific force and angular rate are taken from the trajectory's pose by central
 * differences (2 ms, on a C2 spline, so the truncation error is far below the
 * sensor noise); then a bias that follows a random walk and white noise are added.
 * The IMU frame is the walker's body frame (x forward, y left, z up) placed by
 * T_camera_imu.
 *
 * Thread contract: thread-bound (it keeps the bias state and its random stream).
 */
class ImuSimulator
{
public:
	ImuSimulator(const WalkTrajectory &trajectory, const ImuSpec &spec, const Eigen::Isometry3d &T_camera_imu,
		     std::uint64_t seed, bool ideal);

	/* The reading at t (s); successive calls must have increasing t. */
	ImuSample sample(double t, Timestamp stamp);

	/* Noise-free values at t, for tests. */
	void truth(double t, Eigen::Vector3d &accel, Eigen::Vector3d &gyro) const;
	Eigen::Isometry3d imuPose(double t) const;

	const Eigen::Vector3d &accelBias() const { return accelBias_; }
	const Eigen::Vector3d &gyroBias() const { return gyroBias_; }

private:
	const WalkTrajectory &trajectory_;
	ImuSpec spec_;
	Eigen::Isometry3d T_camera_imu_;
	std::mt19937_64 random_;
	bool ideal_;
	Eigen::Vector3d accelBias_ = Eigen::Vector3d::Zero();
	Eigen::Vector3d gyroBias_ = Eigen::Vector3d::Zero();
	double lastT_ = -1.0;
};

/*
 * VioSimulator: the device's visual-inertial odometry, drifting as a real one does.
 *
 * Roll and pitch stay exact (VIO sees gravity). Yaw takes a random walk, and the
 * position integrates the true displacement through that yaw error plus a slowly
 * varying horizontal velocity bias (an Ornstein-Uhlenbeck process over distance,
 * correlation length 100 m), so the error grows about linearly with the distance
 * walked, on a loop as on a straight line, as a real VIO's does. drift_percent is
 * the RMS horizontal position error after 100 m of straight walking, in percent of
 * the distance; it splits into bias (0.95) and yaw (0.3) contributions whose squares
 * add to about one.
 *
 * Thread contract: thread-bound.
 */
class VioSimulator
{
public:
	VioSimulator(const VioSpec &spec, std::uint64_t seed, bool ideal);

	/* Next VIO pose given the true camera pose at the same time. */
	Eigen::Isometry3d next(const Eigen::Isometry3d &T_world_camera_true);

	double yawError() const { return yaw_; }

	/* Noise parameters derived from drift_percent (documented above). */
	static double yawWalkPerSqrtMetre(double drift_percent);
	static double velocityBiasSigma(double drift_percent);
	static constexpr double kReference = 100.0; /* m */

private:
	std::mt19937_64 random_;
	bool started_ = false;
	double yaw_ = 0.0;
	double yawWalk_ = 0.0;
	double biasSigma_ = 0.0;
	Eigen::Vector2d bias_ = Eigen::Vector2d::Zero();
	Eigen::Vector3d previousTrue_ = Eigen::Vector3d::Zero();
	Eigen::Vector3d position_ = Eigen::Vector3d::Zero();
};

/* hal::Pose from an Eigen isometry (TUM quaternion order). */
Pose toPose(const Eigen::Isometry3d &T);
Eigen::Isometry3d fromPose(const Pose &pose);

} /* namespace wayword::hal::sim */
