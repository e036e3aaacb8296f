#include "wayword/hal/sim/sensors.h"

#include <cmath>

namespace wayword::hal::sim {

namespace {

constexpr double kGravity = 9.80665;

Eigen::Vector3d gaussian3(std::mt19937_64 &random, double sigma)
{
	std::normal_distribution<double> n(0.0, sigma);
	return {n(random), n(random), n(random)};
}

} /* namespace */

Pose toPose(const Eigen::Isometry3d &T)
{
	Pose pose;
	const Eigen::Quaterniond q(T.rotation());
	pose.translation = {T.translation().x(), T.translation().y(), T.translation().z()};
	pose.rotation = {q.x(), q.y(), q.z(), q.w()};
	return pose;
}

Eigen::Isometry3d fromPose(const Pose &pose)
{
	Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
	T.linear() = Eigen::Quaterniond(pose.rotation[3], pose.rotation[0], pose.rotation[1], pose.rotation[2])
			     .normalized()
			     .toRotationMatrix();
	T.translation() = Eigen::Vector3d(pose.translation[0], pose.translation[1], pose.translation[2]);
	return T;
}

ImuSimulator::ImuSimulator(const WalkTrajectory &trajectory, const ImuSpec &spec, const Eigen::Isometry3d &T_camera_imu,
			   std::uint64_t seed, bool ideal)
	: trajectory_(trajectory), spec_(spec), T_camera_imu_(T_camera_imu), random_(seed ^ 0x1234567ull), ideal_(ideal)
{
	if (!ideal_) {
		accelBias_ = gaussian3(random_, spec_.accel_bias);
		gyroBias_ = gaussian3(random_, spec_.gyro_bias);
	}
}

Eigen::Isometry3d ImuSimulator::imuPose(double t) const
{
	return trajectory_.cameraPose(t) * T_camera_imu_;
}

void ImuSimulator::truth(double t, Eigen::Vector3d &accel, Eigen::Vector3d &gyro) const
{
	constexpr double h = 0.002;
	const Eigen::Isometry3d before = imuPose(t - h), now = imuPose(t), after = imuPose(t + h);
	const Eigen::Vector3d acceleration = (after.translation() - 2.0 * now.translation() + before.translation()) / (h * h);
	accel = now.rotation().transpose() * (acceleration + Eigen::Vector3d(0, 0, kGravity));
	const Eigen::AngleAxisd delta(before.rotation().transpose() * after.rotation());
	gyro = delta.axis() * delta.angle() / (2 * h);
	/* The rotation from t-h to t+h is expressed in the frame at t-h; move it to t. */
	gyro = (now.rotation().transpose() * before.rotation()) * gyro;
}

ImuSample ImuSimulator::sample(double t, Timestamp stamp)
{
	Eigen::Vector3d accel, gyro;
	truth(t, accel, gyro);
	if (!ideal_) {
		const double dt = lastT_ < 0.0 ? 0.0 : t - lastT_;
		accelBias_ += gaussian3(random_, spec_.accel_bias_walk * std::sqrt(dt));
		gyroBias_ += gaussian3(random_, spec_.gyro_bias_walk * std::sqrt(dt));
		accel += accelBias_ + gaussian3(random_, spec_.accel_noise);
		gyro += gyroBias_ + gaussian3(random_, spec_.gyro_noise);
	}
	lastT_ = t;
	ImuSample sample;
	sample.timestamp = stamp;
	sample.accel = {accel.x(), accel.y(), accel.z()};
	sample.gyro = {gyro.x(), gyro.y(), gyro.z()};
	return sample;
}

double VioSimulator::yawWalkPerSqrtMetre(double drift_percent)
{
	/* RMS lateral error of a yaw random walk after L m: sigma * L^1.5 / sqrt(3). */
	return 0.3 * drift_percent / 100.0 * kReference * std::sqrt(3.0) / std::pow(kReference, 1.5);
}

double VioSimulator::velocityBiasSigma(double drift_percent)
{
	/*
	 * Integrated error of an Ornstein-Uhlenbeck velocity bias (stationary sigma per
	 * axis, correlation length l) after L = l metres, over two axes:
	 * RMS = sqrt(2 * 2 * e^-1) * sigma * l = 1.2131 sigma l.
	 */
	return 0.95 * drift_percent / 100.0 / 1.2131;
}

VioSimulator::VioSimulator(const VioSpec &spec, std::uint64_t seed, bool ideal) : random_(seed ^ 0xABCDEF12ull)
{
	if (!ideal) {
		yawWalk_ = yawWalkPerSqrtMetre(spec.drift_percent);
		biasSigma_ = velocityBiasSigma(spec.drift_percent);
		std::normal_distribution<double> n(0.0, biasSigma_);
		bias_ = Eigen::Vector2d(n(random_), n(random_));
	}
}

Eigen::Isometry3d VioSimulator::next(const Eigen::Isometry3d &T_world_camera_true)
{
	const Eigen::Vector3d p = T_world_camera_true.translation();
	if (!started_) {
		started_ = true;
		previousTrue_ = p;
		position_ = p;
	}
	const Eigen::Vector3d step = p - previousTrue_;
	previousTrue_ = p;
	const double distance = step.norm();
	if (distance > 0.0 && yawWalk_ > 0.0)
		yaw_ += std::normal_distribution<double>(0.0, yawWalk_ * std::sqrt(distance))(random_);
	const Eigen::Matrix3d yaw = Eigen::AngleAxisd(yaw_, Eigen::Vector3d::UnitZ()).toRotationMatrix();
	position_ += yaw * step;
	if (distance > 0.0 && biasSigma_ > 0.0) {
		/* The velocity bias decorrelates over kReference metres of walking. */
		const double keep = std::exp(-distance / kReference);
		std::normal_distribution<double> n(0.0, biasSigma_ * std::sqrt(1.0 - keep * keep));
		bias_ = bias_ * keep + Eigen::Vector2d(n(random_), n(random_));
		position_.head<2>() += bias_ * distance;
	}
	Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
	T.linear() = yaw * T_world_camera_true.rotation();
	T.translation() = position_;
	return T;
}

} /* namespace wayword::hal::sim */
