#include <gtest/gtest.h>

#include <vector>

#include <opencv2/imgproc.hpp>

#include "allocation_counter.h"
#include "wayword/textspot/text_vanishing.h"

using namespace wayword::textspot;

namespace {

/*
 * Capital-like letters (a box with a bar) whose tops and bottoms lie on two lines
 * meeting at (vx, vy): a word's rows seen at an angle, the far end to the right.
 */
cv::Mat taperedWord(double vx, double vy)
{
	cv::Mat image(200, 400, CV_8UC1, cv::Scalar(210));
	const double topAt100 = 60.0, bottomAt100 = 140.0; /* at column 100 */
	for (int x = 100; x < 300; x += 24) {
		const double k0 = (vx - x) / (vx - 100.0), k1 = (vx - (x + 14)) / (vx - 100.0);
		const cv::Point a(x, static_cast<int>(vy + (topAt100 - vy) * k0)), b(x, static_cast<int>(vy + (bottomAt100 - vy) * k0));
		const cv::Point c(x + 14, static_cast<int>(vy + (topAt100 - vy) * k1)), d(x + 14, static_cast<int>(vy + (bottomAt100 - vy) * k1));
		cv::line(image, a, b, cv::Scalar(30), 3);
		cv::line(image, c, d, cv::Scalar(30), 3);
		cv::line(image, (a + b) / 2, (c + d) / 2, cv::Scalar(30), 3);
	}
	return image;
}

} /* namespace */

/* Of candidates along the row, the one the rows meet at wins, interpolated towards the truth; finding it allocates nothing. */
TEST(TextVanishingFinder, FindsWhereTheRowsOfATaperedWordMeet)
{
	const cv::Mat image = taperedWord(700.0, 100.0);
	std::vector<VanishingPoint> candidates;
	for (const double x : {400.0, 550.0, 700.0, 850.0, 1000.0})
		candidates.push_back({x, 100.0, 1.0});
	candidates.push_back({1.0, 0.0, 0.0}); /* at infinity: a level, untapered word */
	TextVanishingFinder finder(400, 200);
	float position = 0.0f;
	const cv::Rect region(90, 30, 220, 140);
	EXPECT_EQ(finder.find(image, region, candidates, position), 2);
	EXPECT_NEAR(position, 2.0f, 0.5f);
	ASSERT_EQ(finder.spread().size(), candidates.size());
	EXPECT_GT(finder.spread()[5], finder.spread()[2]) << "a level word fits worse than the true taper";
	wayword::test::AllocationScope scope;
	EXPECT_EQ(finder.find(image, region, candidates, position), 2);
	EXPECT_EQ(scope.allocations(), 0u);
}

/* An untapered word picks the candidate at infinity. */
TEST(TextVanishingFinder, PicksTheLevelCandidateForALevelWord)
{
	const cv::Mat image = taperedWord(1e7, 100.0);
	const std::vector<VanishingPoint> candidates = {{500.0, 100.0, 1.0}, {1.0, 0.0, 0.0}, {-100.0, 100.0, 1.0}};
	TextVanishingFinder finder(400, 200);
	float position = 0.0f;
	EXPECT_EQ(finder.find(image, cv::Rect(90, 30, 220, 140), candidates, position), 1);
}

/* Bad input is refused, never read: no image, colour, a region beyond the image or the buffers, no ink, candidates inside the region. */
TEST(TextVanishingFinder, RefusesWhatItCannotRead)
{
	const cv::Mat image = taperedWord(700.0, 100.0);
	const std::vector<VanishingPoint> candidates = {{700.0, 100.0, 1.0}};
	TextVanishingFinder finder(300, 150);
	float position = 0.0f;
	const cv::Rect region(90, 30, 220, 140);
	EXPECT_EQ(finder.find(cv::Mat(), region, candidates, position), -1);
	cv::Mat colour;
	cv::cvtColor(image, colour, cv::COLOR_GRAY2BGR);
	EXPECT_EQ(finder.find(colour, region, candidates, position), -1);
	EXPECT_EQ(finder.find(image, cv::Rect(300, 30, 220, 140), candidates, position), -1) << "beyond the image";
	EXPECT_EQ(finder.find(image, cv::Rect(0, 0, 400, 200), candidates, position), -1) << "beyond the buffers";
	EXPECT_EQ(finder.find(image, cv::Rect(10, 150, 60, 40), candidates, position), -1) << "no ink";
	const std::vector<VanishingPoint> inside = {{200.0, 100.0, 1.0}, {0.0, 1.0, 0.0}};
	EXPECT_EQ(finder.find(image, region, inside, position), -1) << "inside the region, or vertical";
	EXPECT_EQ(finder.find(image, region, candidates, position), 0);
}
