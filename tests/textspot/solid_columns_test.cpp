#include <gtest/gtest.h>

#include <vector>

#include <opencv2/imgproc.hpp>

#include "wayword/textspot/solid_columns.h"

namespace wayword::textspot {
namespace {

/* Ink the test draws is 255: "set". */
bool inkIsSet(const cv::Mat &binary, const SolidColumnRules &rules = {})
{
	std::vector<std::int32_t> counts(static_cast<std::size_t>(binary.cols));
	const BinaryView view{binary.data, binary.cols, binary.rows, static_cast<int>(binary.step)};
	countSetPerColumn(view, counts);
	return setIsInk(view, counts, rules);
}

/* Letter-like bars: `letters` strokes 4 px wide spaced 8 px apart, rows top..bottom, from x0. */
void drawLetters(cv::Mat &image, int x0, int letters, int top, int bottom, int level)
{
	for (int i = 0; i < letters; ++i)
		cv::rectangle(image, cv::Rect(x0 + 8 * i, top, 4, bottom - top), cv::Scalar(level), cv::FILLED);
}

TEST(SolidColumns, CountsSetPixelsPerColumn)
{
	cv::Mat image(30, 10, CV_8UC1, cv::Scalar(0));
	image.col(3).setTo(255);
	image(cv::Rect(7, 0, 1, 12)).setTo(1); /* any non-zero */
	std::vector<std::int32_t> counts(10, -1);
	countSetPerColumn({image.data, image.cols, image.rows, static_cast<int>(image.step)}, counts);
	EXPECT_EQ(counts[3], 30);
	EXPECT_EQ(counts[7], 12);
	EXPECT_EQ(counts[0], 0);
}

TEST(SolidColumns, TextIsTheMinorityOfAPaddedPlate)
{
	cv::Mat light(30, 120, CV_8UC1, cv::Scalar(0));
	drawLetters(light, 10, 12, 6, 24, 255);
	EXPECT_TRUE(inkIsSet(light));
	EXPECT_FALSE(inkIsSet(255 - light));
}

TEST(SolidColumns, AWallAtTheLettersLevelDoesNotMakeThemTheBackground)
{
	/* Light letters on a dark plate, a light wall as wide as the plate on the left: light is most of the crop. */
	cv::Mat crop(30, 240, CV_8UC1, cv::Scalar(0));
	crop(cv::Rect(0, 0, 120, 30)).setTo(255);
	drawLetters(crop, 130, 12, 6, 24, 255);
	ASSERT_GT(cv::countNonZero(crop), static_cast<int>(crop.total() / 2)) << "the premise: light is the majority";
	EXPECT_TRUE(inkIsSet(crop));
	/* Dark letters on a light plate beside a dark door. */
	EXPECT_FALSE(inkIsSet(255 - crop));
	/* A wall no wider than min_run heights is not left out: the majority decides again. */
	SolidColumnRules wide;
	wide.min_run = 4.5f; /* 135 columns at 30 rows: more than the wall and the plate's margin beside it (130) */
	EXPECT_FALSE(inkIsSet(crop, wide));
}

TEST(SolidColumns, TightTextThatFillsItsColumnsKeepsItsPolarity)
{
	/*
	 * Blurred letters filling the crop's height, joined into wide solid strokes, with
	 * wide background margins: outside the margins the letters are the majority, but
	 * the border rows there are mostly background.
	 */
	cv::Mat crop(30, 150, CV_8UC1, cv::Scalar(0));
	for (int x = 30; x < 120; x += 30)
		cv::rectangle(crop, cv::Rect(x, 0, 22, 30), cv::Scalar(255), cv::FILLED);
	crop(cv::Rect(30, 0, 90, 2)).setTo(0);  /* the letters' tops and feet fall short of the border rows */
	crop(cv::Rect(30, 28, 90, 2)).setTo(0);
	ASSERT_LT(cv::countNonZero(crop), static_cast<int>(crop.total() / 2)) << "the premise: light is the minority of the whole";
	EXPECT_TRUE(inkIsSet(crop));
	EXPECT_FALSE(inkIsSet(255 - crop));
}

TEST(SolidColumns, AnImageOfSolidRunsOnlyFallsBackToTheWhole)
{
	cv::Mat crop(30, 100, CV_8UC1, cv::Scalar(0));
	crop(cv::Rect(0, 0, 40, 30)).setTo(255);
	EXPECT_TRUE(inkIsSet(crop));
	EXPECT_FALSE(inkIsSet(255 - crop));
}

} /* namespace */
} /* namespace wayword::textspot */
