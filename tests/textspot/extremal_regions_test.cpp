#include <gtest/gtest.h>

#include <vector>

#include <opencv2/imgproc.hpp>

#include "allocation_counter.h"
#include "wayword/textspot/extremal_regions.h"

using namespace wayword::textspot;

namespace {

GrayView viewOf(const cv::Mat &m) { return {m.data, m.cols, m.rows, static_cast<int>(m.step)}; }

/* A dark 20 x 30 block at (x, 20) with `holes` light 4 x 4 holes stacked in it, on a light page. */
void drawBlock(cv::Mat &page, int x, int holes)
{
	cv::rectangle(page, cv::Rect(x, 20, 20, 30), cv::Scalar(30), cv::FILLED);
	for (int h = 0; h < holes; ++h)
		cv::rectangle(page, cv::Rect(x + 8, 23 + 8 * h, 4, 4), cv::Scalar(220), cv::FILLED);
}

const ExtremalRegion *regionAt(const ExtremalRegionExtractor &e, int x, bool bright)
{
	for (const ExtremalRegion &r : e.regions())
		if (r.bright == bright && r.x0 <= x + 1 && r.x0 >= x - 1 && r.width() >= 18 && r.width() <= 22)
			return &r;
	return nullptr;
}

} /* namespace */

TEST(ExtremalRegions, CountsHolesAndDropsThreeOrMore)
{
	cv::Mat page(80, 200, CV_8UC1, cv::Scalar(220));
	for (int holes = 0; holes < 4; ++holes)
		drawBlock(page, 20 + 40 * holes, holes);
	ExtremalRegionExtractor extractor(200, 80);
	ASSERT_TRUE(extractor.extract(viewOf(page), nullptr, 0, false));
	for (int holes = 0; holes < 3; ++holes) {
		const ExtremalRegion *r = regionAt(extractor, 20 + 40 * holes, false);
		ASSERT_NE(r, nullptr) << holes << " holes";
		EXPECT_EQ(r->holes, holes);
		EXPECT_EQ(r->height(), 30);
		EXPECT_EQ(r->area, 600 - 16 * holes);
	}
	EXPECT_EQ(regionAt(extractor, 140, false), nullptr) << "three holes are no letter (the paper's criterion)";
}

TEST(ExtremalRegions, FindsLightTextOnlyAsBrightRegions)
{
	cv::Mat page(80, 120, CV_8UC1, cv::Scalar(40));
	cv::rectangle(page, cv::Rect(30, 20, 20, 30), cv::Scalar(230), cv::FILLED);
	ExtremalRegionExtractor extractor(120, 80);
	ASSERT_TRUE(extractor.extract(viewOf(page), nullptr, 0, false));
	EXPECT_EQ(regionAt(extractor, 30, false), nullptr);
	extractor.clear();
	ASSERT_TRUE(extractor.extract(viewOf(page), nullptr, 0, true));
	const ExtremalRegion *r = regionAt(extractor, 30, true);
	ASSERT_NE(r, nullptr);
	EXPECT_EQ(r->holes, 0);
	EXPECT_GE(r->level, 40);
}

TEST(ExtremalRegions, KeepsToTheMaskAndNeedsContrast)
{
	cv::Mat page(80, 200, CV_8UC1, cv::Scalar(220));
	drawBlock(page, 20, 0);
	drawBlock(page, 120, 1);
	cv::rectangle(page, cv::Rect(70, 20, 20, 30), cv::Scalar(205), cv::FILLED); /* 15 grey levels: wall texture */
	std::vector<std::uint8_t> mask(200 * 80, 1);
	for (int y = 0; y < 80; ++y)
		for (int x = 100; x < 200; ++x)
			mask[static_cast<std::size_t>(y * 200 + x)] = 0;
	ExtremalRegionExtractor extractor(200, 80);
	ASSERT_TRUE(extractor.extract(viewOf(page), mask.data(), 200, false));
	EXPECT_NE(regionAt(extractor, 20, false), nullptr);
	EXPECT_EQ(regionAt(extractor, 70, false), nullptr) << "too faint";
	EXPECT_EQ(regionAt(extractor, 120, false), nullptr) << "masked out";
	EXPECT_EQ(extractor.stats().pixels, 100 * 80);
}

TEST(ExtremalRegions, TwoLettersMeetingAreReportedApart)
{
	/* Two letters joined by a grey bridge lighter than both: each is reported before they merge. */
	cv::Mat page(80, 120, CV_8UC1, cv::Scalar(220));
	cv::rectangle(page, cv::Rect(20, 20, 20, 30), cv::Scalar(30), cv::FILLED);
	cv::rectangle(page, cv::Rect(44, 20, 20, 30), cv::Scalar(30), cv::FILLED);
	cv::rectangle(page, cv::Rect(40, 30, 4, 4), cv::Scalar(120), cv::FILLED);
	ExtremalRegionExtractor extractor(120, 80);
	ASSERT_TRUE(extractor.extract(viewOf(page), nullptr, 0, false));
	EXPECT_NE(regionAt(extractor, 20, false), nullptr);
	EXPECT_NE(regionAt(extractor, 44, false), nullptr);
}

TEST(ExtremalRegions, RefusesImagesBeyondItsCapacity)
{
	ExtremalRegionExtractor extractor(64, 64);
	cv::Mat big(65, 64, CV_8UC1, cv::Scalar(0));
	EXPECT_FALSE(extractor.extract(viewOf(big), nullptr, 0, false));
	EXPECT_FALSE(extractor.extract(GrayView{}, nullptr, 0, false));
}

TEST(ExtremalRegions, CountsRegionsOverItsCapacity)
{
	cv::Mat page(80, 200, CV_8UC1, cv::Scalar(220));
	for (int i = 0; i < 4; ++i)
		drawBlock(page, 20 + 40 * i, 0);
	ExtremalRegionConfig config;
	config.max_regions = 2;
	ExtremalRegionExtractor extractor(200, 80, config);
	ASSERT_TRUE(extractor.extract(viewOf(page), nullptr, 0, false));
	EXPECT_EQ(extractor.regions().size(), 2u);
	EXPECT_EQ(extractor.stats().dropped, 2);
}

TEST(ExtremalRegions, ExtractAllocatesNothing)
{
	cv::Mat page(360, 640, CV_8UC1);
	cv::RNG rng(5);
	rng.fill(page, cv::RNG::NORMAL, 150, 20);
	cv::putText(page, "FOUR SCORE", cv::Point(40, 200), cv::FONT_HERSHEY_DUPLEX, 2.0, cv::Scalar(20), 4, cv::LINE_AA);
	ExtremalRegionExtractor extractor(640, 360);
	ASSERT_TRUE(extractor.extract(viewOf(page), nullptr, 0, false));
	wayword::test::AllocationScope scope;
	extractor.clear();
	ASSERT_TRUE(extractor.extract(viewOf(page), nullptr, 0, false));
	ASSERT_TRUE(extractor.extract(viewOf(page), nullptr, 0, true));
	EXPECT_EQ(scope.allocations(), 0u);
	EXPECT_GT(extractor.regions().size(), 0u);
}
