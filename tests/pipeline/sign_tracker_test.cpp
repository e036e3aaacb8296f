#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "allocation_counter.h"
#include "rendered_sign.h"
#include "wayword/pipeline/sign_tracker.h"
#include "wayword/textspot/placement_check.h"

namespace wayword::pipeline {
namespace {

constexpr int kWidth = 640, kHeight = 360, kDepthWidth = 160, kDepthHeight = 90;
constexpr double kWall = 3.0; /* m: the wall faces the camera at z = 3 in the world */

geometry::PinholeCamera camera(int width, int height)
{
	geometry::PinholeCamera c;
	c.width = width, c.height = height;
	c.fx = c.fy = 500.0 * width / kWidth;
	c.cx = (width - 1) / 2.0, c.cy = (height - 1) / 2.0;
	return c;
}

/*
 * A camera walking sideways along a wall that faces it, one frame every 5 cm; the sign
 * EXIT on the wall at a fixed place in the world. Each frame is drawn where the camera
 * sees the sign, and its depth frame reads the wall (a nearer surface where asked).
 */
struct Walk {
	geometry::PinholeCamera rgb = camera(kWidth, kHeight), depthCamera = camera(kDepthWidth, kDepthHeight);
	std::mt19937 random{9};
	std::vector<std::uint16_t> depth = std::vector<std::uint16_t>(kDepthWidth * kDepthHeight, 3000);
	double signX = 0.4, signY = -0.1; /* m: the text box's top-left on the wall */

	Eigen::Isometry3d pose(int frame) const
	{
		Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
		T.translation() = Eigen::Vector3d(0.05 * frame, 0.0, 0.0);
		return T;
	}
	/* The frame, and the sign's true quad in it. */
	cv::Mat frame(int k, std::array<float, 8> &quad)
	{
		const double u = rgb.fx * (signX - pose(k).translation().x()) / kWall + rgb.cx, v = rgb.fy * signY / kWall + rgb.cy;
		return test::wallWithSign("EXIT", static_cast<int>(std::lround(u)), static_cast<int>(std::lround(v)), cv::Size(kWidth, kHeight), random, quad);
	}
	geometry::DepthImageView depthView() const { return {depth.data(), kDepthWidth, kDepthHeight, 1000.0}; }
	/* The sign's centre in frame k's camera, on the wall. */
	Eigen::Vector3d centre(const std::array<float, 8> &quad) const
	{
		const double u = 0.25 * static_cast<double>(quad[0] + quad[2] + quad[4] + quad[6]), v = 0.25 * static_cast<double>(quad[1] + quad[3] + quad[5] + quad[7]);
		return Eigen::Vector3d((u - rgb.cx) / rgb.fx * kWall, (v - rgb.cy) / rgb.fy * kWall, kWall);
	}
};

SignTracker makeTracker(const Walk &walk, TrackerConfig config = {})
{
	SignTracker tracker(walk.rgb, walk.depthCamera, Eigen::Isometry3d::Identity(), 2, kWidth, kHeight, config);
	EXPECT_TRUE(tracker.setModels(test::trainedSignReaders({"EXIT", "LAB"}, cv::Size(kWidth, kHeight))));
	return tracker;
}

const Eigen::Vector3d kFacing(0.0, 0.0, -1.0);

TEST(SignTracker, ReadsASignBackInTheFramesBeforeItsReadingAndOnInTheNext)
{
	Walk walk;
	SignTracker tracker = makeTracker(walk);
	ASSERT_TRUE(tracker.active());
	std::array<std::array<float, 8>, 6> truth{};
	for (int k = 0; k < 4; ++k) {
		const cv::Mat gray = walk.frame(k, truth[static_cast<std::size_t>(k)]);
		tracker.beginFrame(gray, k, walk.pose(k), walk.depthView());
		tracker.finishFrame();
		EXPECT_TRUE(tracker.readings().empty());
	}
	/* Frame 4: the spotter reads EXIT, with the wall's plane under it. */
	const cv::Mat now = walk.frame(4, truth[4]);
	tracker.beginFrame(now, 4, walk.pose(4), walk.depthView());
	const Eigen::Vector3d centre = walk.centre(truth[4]);
	tracker.accepted(0, truth[4], &centre, &kFacing);
	tracker.finishFrame();
	ASSERT_EQ(tracker.readings().size(), 4u);
	for (std::size_t i = 0; i < 4; ++i) {
		const TrackedReading &r = tracker.readings()[i];
		EXPECT_EQ(r.timestamp, static_cast<Timestamp>(3 - i)) << "newest first";
		EXPECT_EQ(r.word, 0);
		EXPECT_GT(textspot::boxOverlap(r.quad, truth[static_cast<std::size_t>(r.timestamp)]), 0.7f) << "frame " << r.timestamp;
	}
	EXPECT_EQ(tracker.stats().read_back, 4u);
	/* Frame 5: not read by the spotter; the track is, where the VIO puts it. */
	const cv::Mat next = walk.frame(5, truth[5]);
	tracker.beginFrame(next, 5, walk.pose(5), walk.depthView());
	tracker.finishFrame();
	ASSERT_EQ(tracker.readings().size(), 1u);
	EXPECT_EQ(tracker.readings()[0].timestamp, 5);
	EXPECT_GT(textspot::boxOverlap(tracker.readings()[0].quad, truth[5]), 0.7f);
	EXPECT_EQ(tracker.stats().read_forward, 1u);
	EXPECT_EQ(tracker.tracks(), 1u);
	/* Frame 6: a bare wall (the sign gone from it): missed, and the track ends. */
	cv::Mat bare(kHeight, kWidth, CV_8UC1, cv::Scalar(150));
	tracker.beginFrame(bare, 6, walk.pose(6), walk.depthView());
	tracker.finishFrame();
	EXPECT_TRUE(tracker.readings().empty());
	EXPECT_EQ(tracker.tracks(), 0u);
}

TEST(SignTracker, ANearerSurfaceOverTheSignStopsTheReadingBack)
{
	Walk walk;
	SignTracker tracker = makeTracker(walk);
	std::array<float, 8> quad{};
	for (int k = 0; k < 3; ++k) {
		if (k == 2) /* a pillar 1.5 m away stands before the sign's left half in frame 2 */
			for (int y = 0; y < kDepthHeight; ++y)
				for (int x = 0; x < kDepthWidth; ++x)
					walk.depth[static_cast<std::size_t>(y * kDepthWidth + x)] = std::abs(x * 4.0 - (static_cast<double>(quad[0]) + 8.0)) < 12.0 ? 1500 : 3000;
		const cv::Mat gray = walk.frame(k, quad);
		tracker.beginFrame(gray, k, walk.pose(k), walk.depthView());
		tracker.finishFrame();
		std::fill(walk.depth.begin(), walk.depth.end(), 3000);
	}
	const cv::Mat now = walk.frame(3, quad);
	tracker.beginFrame(now, 3, walk.pose(3), walk.depthView());
	const Eigen::Vector3d centre = walk.centre(quad);
	tracker.accepted(0, quad, &centre, &kFacing);
	tracker.finishFrame();
	/* Frame 2 holds the occluder: nothing read there, nor before it. */
	EXPECT_TRUE(tracker.readings().empty());
	EXPECT_EQ(tracker.stats().occluded, 1u);
}

TEST(SignTracker, AWordWithoutDepthIsTrackedOnItsSignsRememberedWall)
{
	Walk walk;
	SignTracker tracker = makeTracker(walk);
	std::array<float, 8> quad{};
	/* Frame 0: read with depth; the wall is remembered. Frames 1-2: the sign hidden (a bare wall), the track ends. */
	cv::Mat gray = walk.frame(0, quad);
	tracker.beginFrame(gray, 0, walk.pose(0), walk.depthView());
	Eigen::Vector3d centre = walk.centre(quad);
	tracker.accepted(0, quad, &centre, &kFacing);
	tracker.finishFrame();
	cv::Mat bare(kHeight, kWidth, CV_8UC1, cv::Scalar(150));
	for (int k = 1; k < 3; ++k) {
		tracker.beginFrame(bare, k, walk.pose(k), walk.depthView());
		tracker.finishFrame();
	}
	EXPECT_EQ(tracker.tracks(), 0u);
	/* Frames 3-4: seen again; frame 4's reading has no depth, and the wall remembered places its corners. */
	gray = walk.frame(3, quad);
	tracker.beginFrame(gray, 3, walk.pose(3), walk.depthView());
	tracker.finishFrame();
	gray = walk.frame(4, quad);
	tracker.beginFrame(gray, 4, walk.pose(4), {});
	tracker.accepted(0, quad, nullptr, nullptr);
	tracker.finishFrame();
	EXPECT_EQ(tracker.stats().seeds_on_remembered, 1u);
	ASSERT_EQ(tracker.readings().size(), 1u);
	EXPECT_EQ(tracker.readings()[0].timestamp, 3);
	/* A word its reader does not read where the spotter did (a misreading) starts nothing. */
	tracker.accepted(1, textspot::movedQuad(quad, 0.0f, 60.0f), nullptr, nullptr);
	EXPECT_EQ(tracker.stats().seeds_refused, 1u);
	/* Nor does a sign never seen with depth. */
	SignTracker fresh = makeTracker(walk);
	fresh.beginFrame(gray, 4, walk.pose(4), {});
	fresh.accepted(0, quad, nullptr, nullptr);
	fresh.finishFrame();
	EXPECT_EQ(fresh.stats().seeds_without_plane, 1u);
	EXPECT_EQ(fresh.tracks(), 0u);
}

TEST(SignTracker, APlaceReadAlreadyIsNotReadAgainAndFramesAllocateNothing)
{
	Walk walk;
	SignTracker tracker = makeTracker(walk);
	std::array<float, 8> quad{};
	std::vector<cv::Mat> frames;
	std::vector<std::array<float, 8>> quads;
	for (int k = 0; k < 12; ++k) {
		frames.push_back(walk.frame(k % 6, quad));
		quads.push_back(quad);
	}
	const auto step = [&](int k, bool read) {
		tracker.beginFrame(frames[static_cast<std::size_t>(k)], k, walk.pose(k % 6), walk.depthView());
		const Eigen::Vector3d centre = walk.centre(quads[static_cast<std::size_t>(k)]);
		if (read)
			tracker.accepted(0, quads[static_cast<std::size_t>(k)], &centre, &kFacing);
		tracker.finishFrame();
	};
	/* Read by the spotter in frames 0 and 1: reading back from 1 stops at 0, which holds it. */
	step(0, true);
	step(1, true);
	EXPECT_TRUE(tracker.readings().empty());
	for (int k = 2; k < 6; ++k)
		step(k, k % 2 == 0);
	test::AllocationScope scope;
	for (int k = 6; k < 12; ++k)
		step(k, k % 3 == 0);
	EXPECT_EQ(scope.allocations(), 0u);
}

} /* namespace */
} /* namespace wayword::pipeline */
