#include <gtest/gtest.h>

#include <cmath>

#include "sim_test_support.h"

namespace wayword::hal::sim {
namespace {

constexpr double kGravity = 9.80665;

struct Integration {
	double positionError = 0.0;
	double rotationErrorDeg = 0.0;
};

/* Integrates 1 s of IMU samples from the true initial state (strapdown, midpoint). */
Integration integrateOneSecond(bool ideal, double start)
{
	auto source = std::move(*SimSource::open(test::shortSession(start + 2.0, ideal)));
	const ImuSpec &spec = source->world().scene().sensors.imu;
	ImuSimulator imu(source->trajectory(), spec, source->cameraFromImu(), 5, ideal);
	const double dt = 1.0 / spec.rate;
	const double h = 1e-4;
	const Eigen::Isometry3d first = imu.imuPose(start);
	Eigen::Matrix3d R = first.rotation();
	Eigen::Vector3d p = first.translation();
	Eigen::Vector3d v = (imu.imuPose(start + h).translation() - imu.imuPose(start - h).translation()) / (2 * h);
	ImuSample previous = imu.sample(start, 0);
	for (int k = 1; k <= static_cast<int>(spec.rate); ++k) {
		const ImuSample now = imu.sample(start + k * dt, 0);
		const Eigen::Vector3d gyro = 0.5 * (Eigen::Vector3d(previous.gyro.data()) + Eigen::Vector3d(now.gyro.data()));
		const Eigen::Vector3d accelBody = 0.5 * (Eigen::Vector3d(previous.accel.data()) + Eigen::Vector3d(now.accel.data()));
		const Eigen::Matrix3d Rmid = R * Eigen::AngleAxisd(gyro.norm() * dt / 2, gyro.normalized()).toRotationMatrix();
		const Eigen::Vector3d a = Rmid * accelBody - Eigen::Vector3d(0, 0, kGravity);
		p += v * dt + 0.5 * a * dt * dt;
		v += a * dt;
		R = R * Eigen::AngleAxisd(gyro.norm() * dt, gyro.normalized()).toRotationMatrix();
		previous = now;
	}
	const Eigen::Isometry3d last = imu.imuPose(start + 1.0);
	Integration result;
	result.positionError = (p - last.translation()).norm();
	result.rotationErrorDeg = Eigen::AngleAxisd(R.transpose() * last.rotation()).angle() * 180.0 / 3.14159265358979;
	return result;
}

TEST(SimImu, IdealIntegrationOverOneSecondMatchesTheMotion)
{
	for (double start : {1.0, 5.0, 9.0}) {
		const Integration r = integrateOneSecond(true, start);
		EXPECT_LT(r.positionError, 0.005) << "start " << start;
		EXPECT_LT(r.rotationErrorDeg, 0.05) << "start " << start;
	}
}

TEST(SimImu, NoisyIntegrationStaysWithinTheNoiseBudget)
{
	/* Bias 0.05 m/s^2 alone moves 2.5 cm in 1 s; gyro bias 0.002 rad/s tilts gravity by 0.1 deg. */
	for (double start : {2.0, 6.0}) {
		const Integration r = integrateOneSecond(false, start);
		EXPECT_LT(r.positionError, 0.15) << "start " << start;
		EXPECT_LT(r.rotationErrorDeg, 1.0) << "start " << start;
	}
}

TEST(SimImu, AtRestTheAccelerometerReadsGravity)
{
	auto source = std::move(*SimSource::open(test::shortSession(30.0, true)));
	ImuSimulator imu(source->trajectory(), source->world().scene().sensors.imu, source->cameraFromImu(), 1, true);
	Eigen::Vector3d accel, gyro;
	imu.truth(3.0, accel, gyro);
	/* Walking: specific force is about g plus a fraction of it. */
	EXPECT_NEAR(accel.norm(), kGravity, 3.0);
	EXPECT_GT(accel.z(), 7.0) << "IMU z is up";
}

/* Straight walks of 100 m: RMS horizontal error / 100 m must match drift_percent. */
double rmsDriftPercent(double driftPercent, int sessions)
{
	VioSpec spec;
	spec.drift_percent = driftPercent;
	double sum = 0.0;
	for (int s = 0; s < sessions; ++s) {
		VioSimulator vio(spec, static_cast<std::uint64_t>(1000 + s), false);
		Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
		Eigen::Isometry3d estimate = Eigen::Isometry3d::Identity();
		for (int k = 0; k <= 3000; ++k) {
			truth.translation() = Eigen::Vector3d(k * 100.0 / 3000.0, 0.0, 1.4);
			estimate = vio.next(truth);
		}
		const Eigen::Vector2d error = (estimate.translation() - truth.translation()).head<2>();
		sum += error.squaredNorm();
	}
	return std::sqrt(sum / sessions);
}

TEST(SimVio, DriftStatisticsMatchTheConfiguration)
{
	for (double drift : {0.5, 1.0, 3.0}) {
		const double rms = rmsDriftPercent(drift, 200);
		EXPECT_NEAR(rms, drift, 0.2 * drift) << "configured " << drift << "% of distance";
	}
}

TEST(SimVio, StaysGravityAlignedAndIdealDoesNotDrift)
{
	auto source = std::move(*SimSource::open(test::shortSession(20.0, false)));
	VioSimulator vio(source->world().scene().sensors.vio, 3, false);
	VioSimulator ideal(source->world().scene().sensors.vio, 3, true);
	for (double t = 0.2; t < 20.0; t += 1.0 / 30.0) {
		const Eigen::Isometry3d truth = source->trajectory().cameraPose(t);
		const Eigen::Isometry3d drifted = vio.next(truth);
		const Eigen::Isometry3d exact = ideal.next(truth);
		/* Roll and pitch are exact: the camera's view of gravity is unchanged. */
		const Eigen::Vector3d downTrue = truth.rotation().transpose() * Eigen::Vector3d(0, 0, -1);
		const Eigen::Vector3d downVio = drifted.rotation().transpose() * Eigen::Vector3d(0, 0, -1);
		ASSERT_LT((downTrue - downVio).norm(), 1e-9);
		ASSERT_LT((exact.translation() - truth.translation()).norm(), 1e-9);
	}
}

} /* namespace */
} /* namespace wayword::hal::sim */
