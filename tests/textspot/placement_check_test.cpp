#include <gtest/gtest.h>

#include "wayword/textspot/placement_check.h"

namespace wayword::textspot {
namespace {

/* An axis-aligned quad, top-left first, clockwise. */
std::array<double, 8> box(double u0, double v0, double u1, double v1) { return {u0, v0, u1, v0, u1, v1, u0, v1}; }

TEST(PlacementCheck, APlaceOverTheWholeWordCoversIt)
{
	const auto word = box(100, 50, 300, 90);
	EXPECT_TRUE(placementCoversWord(word, word));
	/* A little loose or tight, as the framing leaves it. */
	EXPECT_TRUE(placementCoversWord(box(95, 45, 310, 95), word));
	EXPECT_TRUE(placementCoversWord(box(105, 55, 295, 85), word));
}

TEST(PlacementCheck, APlaceALetterShortDoesNotThoughItsBoxOverlapsByHalf)
{
	/* FOUR, 200 px: the place over FOU alone (150 px) overlaps its box by 0.75. */
	const auto four = box(100, 50, 300, 90);
	const auto fou = box(100, 50, 250, 90);
	EXPECT_FALSE(placementCoversWord(fou, four));
	EXPECT_FALSE(placementCoversWord(box(150, 50, 300, 90), four)) << "the F cut off";
	EXPECT_TRUE(placementCoversWord(box(100, 50, 275, 90), four)) << "half a letter short still covers";
}

TEST(PlacementCheck, FarOrDisjointPlacesDoNot)
{
	const auto word = box(100, 50, 300, 90);
	EXPECT_FALSE(placementCoversWord(box(400, 50, 600, 90), word));
	EXPECT_FALSE(placementCoversWord(box(100, 100, 300, 140), word)) << "the line below";
	EXPECT_FALSE(placementCoversWord(box(100, 30, 300, 130), word)) << "three times the height";
}

TEST(PlacementCheck, TakesPerspectiveQuadsInAnyCornerOrder)
{
	/* A foreshortened word: taller at its near (left) end. */
	const std::array<double, 8> word = {100, 40, 300, 55, 300, 85, 100, 100};
	const std::array<double, 8> reversed = {300, 85, 100, 100, 100, 40, 300, 55};
	EXPECT_TRUE(placementCoversWord(reversed, word));
}

TEST(PlacementCheck, BoxOverlapIsIntersectionOverUnion)
{
	EXPECT_DOUBLE_EQ(boxOverlap(box(0, 0, 10, 10), box(0, 0, 10, 10)), 1.0);
	EXPECT_DOUBLE_EQ(boxOverlap(box(0, 0, 10, 10), box(5, 0, 15, 10)), 50.0 / 150.0);
	EXPECT_DOUBLE_EQ(boxOverlap(box(0, 0, 10, 10), box(10, 0, 20, 10)), 0.0) << "touching";
	EXPECT_DOUBLE_EQ(boxOverlap(box(0, 0, 10, 10), box(30, 30, 40, 40)), 0.0);
}

} /* namespace */
} /* namespace wayword::textspot */
