#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "allocation_counter.h"
#include "wayword/textspot/motion_deblur.h"

using namespace wayword;

namespace {

/* Letters' strokes as they cross a row: dark columns 2-4 px wide, 3-6 px apart, on a light wall. */
cv::Mat strokes(int width, int height)
{
	cv::Mat image(height, width, CV_8UC1, cv::Scalar(200));
	cv::RNG rng(11);
	for (int x = 10; x < width - 10;) {
		const int stroke = rng.uniform(2, 5);
		image.colRange(x, x + stroke).setTo(cv::Scalar(40));
		x += stroke + rng.uniform(3, 7);
	}
	return image;
}

/* The blur of a walker's head turn: each pixel the mean of `length` (odd) along its row. */
cv::Mat blurredAlongRows(const cv::Mat &image, int length)
{
	cv::Mat blurred;
	cv::blur(image, blurred, cv::Size(length, 1), cv::Point(-1, -1), cv::BORDER_REFLECT_101);
	return blurred;
}

/* RMS difference over the columns away from the sides (where the mirrored border differs from the scene). */
double rmsInside(const cv::Mat &a, const cv::Mat &b, int margin)
{
	const cv::Rect inside(margin, 0, a.cols - 2 * margin, a.rows);
	cv::Mat difference;
	cv::absdiff(a(inside), b(inside), difference);
	difference.convertTo(difference, CV_64F);
	return std::sqrt(cv::mean(difference.mul(difference))[0]);
}

} /* namespace */

/* A blur of 7 px along the rows, undone: the strokes come back much nearer their own levels (RMS 34 against 71 here). */
TEST(MotionDeblur, UndoesABlurAlongTheRows)
{
	const cv::Mat sharp = strokes(320, 8), blurred = blurredAlongRows(sharp, 7);
	textspot::MotionDeblur deblur(640);
	deblur.setStreak(7.0f, 0.4f);
	ASSERT_TRUE(deblur.active());
	EXPECT_EQ(deblur.radius(), 2 * 7 + 8);
	cv::Mat restored(sharp.size(), CV_8UC1);
	ASSERT_TRUE(deblur.apply(blurred, restored));
	const double before = rmsInside(blurred, sharp, 30), after = rmsInside(restored, sharp, 30);
	EXPECT_GT(before, 40.0); /* strokes 2-4 px wide under a 7 px blur: most of their contrast gone */
	EXPECT_LT(after, 0.6 * before) << "blurred " << before << ", deblurred " << after;
	EXPECT_EQ(deblur.framesDeblurred(), 1u);
	/* The wrong direction of blur (across the rows) is not what the rows undo: a streak is its x part. */
	deblur.setStreak(0.5f, 7.0f);
	EXPECT_FALSE(deblur.active());
}

/* Regions of a frame deconvolve as the whole frame does there, reading past their sides, and leave the rest as it was. */
TEST(MotionDeblur, DeconvolvesRegionsAsTheWholeFrameDoesThere)
{
	cv::Mat sharp = strokes(300, 40);
	sharp.rowRange(20, 40) = cv::Scalar(90) + 0.5 * sharp.rowRange(20, 40);
	const cv::Mat blurred = blurredAlongRows(sharp, 9);
	textspot::MotionDeblur deblur(300);
	deblur.setStreak(9.0f, 0.0f);
	cv::Mat whole(blurred.size(), CV_8UC1), parts = blurred.clone();
	ASSERT_TRUE(deblur.apply(blurred, whole));
	/* One region inside, one across the left side, one across the bottom right corner. */
	const cv::Rect regions[] = {{100, 5, 37, 10}, {-20, 18, 50, 6}, {280, 30, 60, 30}};
	ASSERT_TRUE(deblur.apply(blurred, parts, regions));
	cv::Mat inside(blurred.size(), CV_8UC1, cv::Scalar(0));
	for (const cv::Rect &region : regions)
		inside(region & cv::Rect(0, 0, blurred.cols, blurred.rows)) = cv::Scalar(255);
	for (int y = 0; y < blurred.rows; ++y)
		for (int x = 0; x < blurred.cols; ++x)
			ASSERT_EQ(parts.at<std::uint8_t>(y, x), (inside.at<std::uint8_t>(y, x) ? whole : blurred).at<std::uint8_t>(y, x)) << x << ", " << y;
	/* The regions' form needs the frame's size already. */
	cv::Mat unsized;
	EXPECT_FALSE(deblur.apply(blurred, unsized, regions));
	EXPECT_EQ(deblur.framesDeblurred(), 2u);
}

/* Flat walls keep their level (the taps sum to one); short or non-finite streaks leave frames alone. */
TEST(MotionDeblur, KeepsFlatWallsAndLeavesShortStreaksAlone)
{
	textspot::MotionDeblur deblur(64);
	const cv::Mat flat(4, 64, CV_8UC1, cv::Scalar(128));
	cv::Mat out(flat.size(), CV_8UC1, cv::Scalar(0));
	deblur.setStreak(-9.0f, 0.0f); /* a turn the other way blurs the same */
	ASSERT_TRUE(deblur.apply(flat, out));
	double low = 0.0, high = 0.0;
	cv::minMaxLoc(out, &low, &high);
	EXPECT_GE(low, 127.0);
	EXPECT_LE(high, 129.0);
	float sum = deblur.taps()[0];
	for (int t = 1; t <= deblur.radius(); ++t)
		sum += 2.0f * deblur.taps()[t];
	EXPECT_NEAR(sum, 1.0f, 1e-4f);

	for (const float streak : {0.0f, 1.2f, std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
		deblur.setStreak(streak, 0.0f);
		EXPECT_FALSE(deblur.active()) << streak;
		EXPECT_FALSE(deblur.apply(flat, out)) << streak;
	}
	deblur.setStreak(6.0f, std::numeric_limits<float>::quiet_NaN());
	EXPECT_FALSE(deblur.active());
	/* Wider than it was built for, or not 8-bit grey, or in place: refused, `out` untouched. */
	deblur.setStreak(6.0f, 0.0f);
	const cv::Mat wide(4, 65, CV_8UC1, cv::Scalar(128)), colour(4, 64, CV_8UC3, cv::Scalar(128, 128, 128));
	EXPECT_FALSE(deblur.apply(wide, out));
	EXPECT_FALSE(deblur.apply(colour, out));
	cv::Mat same = flat.clone();
	EXPECT_FALSE(deblur.apply(same, same));
	EXPECT_EQ(deblur.framesDeblurred(), 1u);
}

/* A streak longer than the filter can follow is undone in part, and counted. */
TEST(MotionDeblur, CapsTheFilterAndCountsStreaksBeyondIt)
{
	textspot::MotionDeblurConfig config;
	config.max_radius = 32;
	textspot::MotionDeblur deblur(128, config);
	deblur.setStreak(10.0f, 0.0f);
	EXPECT_EQ(deblur.radius(), 28);
	EXPECT_EQ(deblur.streaksClipped(), 0u);
	deblur.setStreak(40.0f, 0.0f);
	EXPECT_EQ(deblur.radius(), 32);
	EXPECT_EQ(deblur.streaksClipped(), 1u);
}

/* Taps built and frames deconvolved with no heap: both run each frame. */
TEST(MotionDeblur, AllocatesNothingPerFrame)
{
	const cv::Mat sharp = strokes(1280, 16), blurred = blurredAlongRows(sharp, 9);
	cv::Mat out(blurred.size(), CV_8UC1);
	textspot::MotionDeblur deblur(1280);
	test::AllocationScope scope;
	for (const float streak : {9.0f, 3.0f, 25.0f, 60.0f}) {
		deblur.setStreak(streak, 1.0f);
		EXPECT_TRUE(deblur.apply(blurred, out));
	}
	EXPECT_EQ(scope.allocations(), 0u);
}
