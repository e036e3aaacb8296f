#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "allocation_counter.h"
#include "wayword/textspot/text_line.h"

using namespace wayword::textspot;

namespace {

/*
 * A frontal crop as a loose word window gives it: a sign plate with its border
 * rows, the word smaller than the crop, turned by `degrees` (a rolled phone).
 */
cv::Mat looseCrop(const std::string &text, double degrees, int &textTop, int &textHeight)
{
	cv::Mat crop(48, 260, CV_8UC1, cv::Scalar(200));
	cv::rectangle(crop, cv::Rect(2, 3, 256, 42), cv::Scalar(40), 2); /* the plate's border */
	int base = 0;
	const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_DUPLEX, 0.8, 2, &base);
	textTop = (crop.rows - size.height) / 2;
	textHeight = size.height;
	cv::putText(crop, text, cv::Point((crop.cols - size.width) / 2, textTop + size.height), cv::FONT_HERSHEY_DUPLEX, 0.8, cv::Scalar(30), 2,
		    cv::LINE_AA);
	cv::Mat turned;
	const cv::Mat R = cv::getRotationMatrix2D(cv::Point2f(0.5f * static_cast<float>(crop.cols - 1), 0.5f * static_cast<float>(crop.rows - 1)), -degrees, 1.0);
	cv::warpAffine(crop, turned, R, crop.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
	return turned;
}

} /* namespace */

TEST(TextLineFinder, FindsTheWordsBandInsideASignsBorder)
{
	int top = 0, height = 0;
	const cv::Mat crop = looseCrop("FATHERS", 0.0, top, height);
	TextLineFinder finder(480, 64);
	TextLine line;
	ASSERT_TRUE(finder.find(crop, line));
	EXPECT_NEAR(line.slope, 0.0f, 0.02f);
	EXPECT_NEAR(line.centre, static_cast<float>(top) + 0.5f * static_cast<float>(height), 2.0f);
	/* The band is the letters, not the plate: the border rows are 42 px apart. */
	EXPECT_NEAR(line.height, static_cast<float>(height), 0.35f * static_cast<float>(height));
}

/* The line's first and last ink: the word's ends on a bare wall, the plate's border where one frames it. */
TEST(TextLineFinder, TellsWhereTheLinesInkBeginsAndEnds)
{
	cv::Mat bare(48, 400, CV_8UC1, cv::Scalar(200));
	int base = 0;
	const cv::Size size = cv::getTextSize("FATHERS", cv::FONT_HERSHEY_DUPLEX, 0.8, 2, &base);
	cv::putText(bare, "FATHERS", cv::Point(120, (bare.rows + size.height) / 2), cv::FONT_HERSHEY_DUPLEX, 0.8, cv::Scalar(30), 2, cv::LINE_AA);
	TextLineFinder finder(480, 64);
	TextLine line;
	ASSERT_TRUE(finder.find(bare, line));
	EXPECT_NEAR(line.left, 120.0f, 4.0f);
	EXPECT_NEAR(line.right, 120.0f + static_cast<float>(size.width), 4.0f);
	int top = 0, height = 0;
	ASSERT_TRUE(finder.find(looseCrop("FATHERS", 0.0, top, height), line));
	EXPECT_NEAR(line.left, 2.0f, 2.0f) << "the border's left side";
	EXPECT_NEAR(line.right, 258.0f, 2.0f);
}

TEST(TextLineFinder, MeasuresTheSlopeOfARolledLine)
{
	for (const double degrees : {-6.0, 4.0, 7.0}) {
		int top = 0, height = 0;
		const cv::Mat crop = looseCrop("SEVEN YEARS", degrees, top, height);
		TextLineFinder finder(480, 64);
		TextLine line;
		ASSERT_TRUE(finder.find(crop, line)) << degrees;
		/* Image rows grow downwards: a line turned clockwise on screen descends to the right. */
		EXPECT_NEAR(line.slope, std::tan(degrees * M_PI / 180.0), 0.04) << degrees;
		EXPECT_NEAR(line.centre, 0.5f * static_cast<float>(crop.rows - 1), 3.0f) << degrees;
	}
}

TEST(TextLineFinder, FindsNoLineInBlankOrTexturedCrops)
{
	TextLineFinder finder(480, 64);
	TextLine line;
	const cv::Mat blank(36, 200, CV_8UC1, cv::Scalar(180));
	EXPECT_FALSE(finder.find(blank, line));
	/* Tiles: vertical joints in every row, as busy at the top as in the middle. */
	cv::Mat tiles(36, 200, CV_8UC1, cv::Scalar(190));
	for (int x = 5; x < tiles.cols; x += 12)
		cv::line(tiles, {x, 0}, {x, tiles.rows - 1}, cv::Scalar(90), 2);
	EXPECT_FALSE(finder.find(tiles, line));
	const cv::Mat wide(36, 600, CV_8UC1, cv::Scalar(180));
	EXPECT_FALSE(finder.find(wide, line)) << "wider than the finder was sized for";
	EXPECT_FALSE(finder.find(cv::Mat(), line));
}

TEST(TextLineFinder, AllocatesNothingPerCrop)
{
	int top = 0, height = 0;
	const cv::Mat crop = looseCrop("CONCEIVED", 3.0, top, height);
	TextLineFinder finder(480, 64);
	TextLine line;
	ASSERT_TRUE(finder.find(crop, line));
	wayword::test::AllocationScope scope;
	for (int i = 0; i < 5; ++i)
		ASSERT_TRUE(finder.find(crop, line));
	EXPECT_EQ(scope.allocations(), 0u);
}
