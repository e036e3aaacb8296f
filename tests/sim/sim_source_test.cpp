#include <gtest/gtest.h>

#include <cstring>

#include "sim_test_support.h"

namespace wayword::hal::sim {
namespace {

TEST(SimSource, DeliversTheTangoRatesInTimeOrder)
{
	auto source = std::move(*SimSource::open(test::shortSession(4.0, false)));
	EXPECT_EQ(source->info().calibration.rgb.width, 1280);
	EXPECT_EQ(source->info().calibration.depth.width, 360);
	EXPECT_EQ(source->info().lexicon.size(), 25u);
	int rgb = 0, depth = 0, imu = 0, vio = 0;
	Timestamp last = 0;
	Sample sample;
	while (source->next(sample).isOk()) {
		const Timestamp t = sampleTimestamp(sample);
		ASSERT_GE(t, last);
		last = t;
		rgb += std::holds_alternative<RgbFrame>(sample);
		depth += std::holds_alternative<DepthFrame>(sample);
		imu += std::holds_alternative<ImuSample>(sample);
		vio += std::holds_alternative<VioPose>(sample);
	}
	EXPECT_EQ(rgb, 21);
	EXPECT_EQ(depth, 20);
	EXPECT_EQ(imu, 801);
	EXPECT_EQ(vio, 121);
	EXPECT_EQ(source->groundTruth().size(), 121u);
	EXPECT_FALSE(source->landmarks().empty());
}

TEST(SimSource, SameSeedSameBytesOtherSeedOtherWalk)
{
	auto a = std::move(*SimSource::open(test::shortSession(1.5, false, 4)));
	auto b = std::move(*SimSource::open(test::shortSession(1.5, false, 4)));
	auto c = std::move(*SimSource::open(test::shortSession(1.5, false, 5)));
	Sample sa, sb, sc;
	bool differs = false;
	while (a->next(sa).isOk()) {
		ASSERT_TRUE(b->next(sb).isOk());
		ASSERT_TRUE(c->next(sc).isOk());
		ASSERT_EQ(sa.index(), sb.index());
		if (const auto *fa = std::get_if<RgbFrame>(&sa)) {
			const auto &fb = std::get<RgbFrame>(sb);
			ASSERT_EQ(0, std::memcmp(fa->buffer.data(), fb.buffer.data(), fa->buffer.size()));
			differs |= std::memcmp(fa->buffer.data(), std::get<RgbFrame>(sc).buffer.data(), fa->buffer.size()) != 0;
		} else if (const auto *ia = std::get_if<ImuSample>(&sa)) {
			ASSERT_EQ(*ia, std::get<ImuSample>(sb));
		} else if (const auto *va = std::get_if<VioPose>(&sa)) {
			ASSERT_EQ(*va, std::get<VioPose>(sb));
		}
	}
	EXPECT_TRUE(differs);
}

TEST(SimSource, WalkIsSmoothAndStaysInTheCorridor)
{
	auto source = std::move(*SimSource::open(test::shortSession(60.0, true)));
	const WalkTrajectory &walk = source->trajectory();
	const Layout &layout = source->world().scene().layout;
	const double h = 0.01;
	double maxJerkJump = 0.0, maxSpeed = 0.0;
	Eigen::Vector3d previousAccel = Eigen::Vector3d::Zero();
	for (double t = 0.2; t < walk.duration() - 0.2; t += h) {
		const Eigen::Vector3d p0 = walk.cameraPose(t - h).translation();
		const Eigen::Vector3d p1 = walk.cameraPose(t).translation();
		const Eigen::Vector3d p2 = walk.cameraPose(t + h).translation();
		const Eigen::Vector3d accel = (p2 - 2 * p1 + p0) / (h * h);
		if (t > 0.25)
			maxJerkJump = std::max(maxJerkJump, (accel - previousAccel).norm());
		previousAccel = accel;
		maxSpeed = std::max(maxSpeed, (p2 - p0).norm() / (2 * h));
		/* Never within 0.25 m of a wall. */
		const double c = layout.corridor_width;
		const bool inOuter = p1.x() > 0.25 && p1.y() > 0.25 && p1.x() < layout.width - 0.25 && p1.y() < layout.depth - 0.25;
		const bool inBlock = p1.x() > c - 0.25 && p1.y() > c - 0.25 && p1.x() < layout.width - c + 0.25 &&
				     p1.y() < layout.depth - c + 0.25;
		ASSERT_TRUE(inOuter && !inBlock) << "at t = " << t << " the camera is at " << p1.transpose();
	}
	EXPECT_LT(maxSpeed, 1.6) << "walking pace";
	/* Continuous acceleration: over 10 ms it changes by little. */
	EXPECT_LT(maxJerkJump, 0.6) << "m/s^2 per 10 ms";
}

TEST(SimSource, RejectsBadOptions)
{
	SimOptions options;
	options.duration = -1;
	EXPECT_FALSE(SimSource::open(options));
	options = SimOptions();
	options.scene.motion.lateral_wander = 5.0;
	Expected<std::unique_ptr<SimSource>> bad = SimSource::open(options);
	ASSERT_FALSE(bad);
	EXPECT_NE(bad.status().message().find("motion.lateral_wander"), std::string::npos);
}

} /* namespace */
} /* namespace wayword::hal::sim */
