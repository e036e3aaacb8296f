#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "allocation_counter.h"
#include "centred_camera.h"
#include "wayword/textspot/region_proposals.h"

using namespace wayword;
using namespace wayword::textspot;

namespace {

GrayView viewOf(const cv::Mat &m) { return {m.data, m.cols, m.rows, static_cast<int>(m.step)}; }

/* Level 1 of a 1280 x 720 frame: a light wall. */
cv::Mat wall()
{
	cv::Mat page(360, 640, CV_8UC1);
	cv::RNG rng(11);
	rng.fill(page, cv::RNG::NORMAL, 200, 4);
	return page;
}

/* Draws `text` with its baseline's left end at `at` and returns its box (level-1 pixels). */
cv::Rect write(cv::Mat &page, const char *text, cv::Point at, double scale = 1.0)
{
	int baseline = 0;
	const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_DUPLEX, scale, 2, &baseline);
	cv::putText(page, text, at, cv::FONT_HERSHEY_DUPLEX, scale, cv::Scalar(35), 2, cv::LINE_AA);
	return {at.x, at.y - size.height, size.width, size.height};
}

float iou(const Proposal &p, const cv::Rect2f &t)
{
	const float w = std::min(p.x + p.width, t.x + t.width) - std::max(p.x, t.x);
	const float h = std::min(p.y + p.height, t.y + t.height) - std::max(p.y, t.y);
	if (w <= 0 || h <= 0)
		return 0.0f;
	return w * h / (p.width * p.height + t.width * t.height - w * h);
}

/* The frame-pixel box of a level-1 box. */
cv::Rect2f inFrame(const cv::Rect &r) { return cv::Rect2f(static_cast<float>(2 * r.x), static_cast<float>(2 * r.y), static_cast<float>(2 * r.width), static_cast<float>(2 * r.height)); }

float bestIou(const RegionProposer &proposer, const cv::Rect2f &truth)
{
	float best = 0.0f;
	for (const Proposal &p : proposer.proposals())
		best = std::max(best, iou(p, truth));
	return best;
}

} /* namespace */

TEST(RegionProposals, FusesLettersIntoOneProposalPerWord)
{
	cv::Mat page = wall();
	const cv::Rect four = write(page, "FOUR", {60, 100});
	const cv::Rect seven = write(page, "SEVEN", {300, 250}, 1.4);
	RegionProposer proposer({}, 1280, 720);
	proposer.propose(viewOf(page), nullptr);
	EXPECT_GT(bestIou(proposer, inFrame(four)), 0.6f);
	EXPECT_GT(bestIou(proposer, inFrame(seven)), 0.6f);
	EXPECT_LE(proposer.proposals().size(), 4u); /* a plain wall gives nothing else */
	EXPECT_GE(proposer.lastStats().regions, 9);
}

TEST(RegionProposals, TakesTheCameraRollOut)
{
	/* SCORE written level, then the page rotated by 14 degrees (counter-clockwise as seen). */
	cv::Mat level = wall();
	const cv::Rect score = write(level, "SCORE", {220, 190}, 1.3);
	const cv::Point2f centre(320.0f, 180.0f);
	cv::Mat rotated;
	cv::warpAffine(level, rotated, cv::getRotationMatrix2D(centre, 14.0, 1.0), level.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
	/* The rotated word's bounds. */
	const cv::Matx23d M = cv::getRotationMatrix2D(centre, 14.0, 1.0);
	float x0 = 1e9f, y0 = 1e9f, x1 = -1e9f, y1 = -1e9f;
	for (const cv::Point p : {score.tl(), score.br(), cv::Point(score.x, score.y + score.height), cv::Point(score.x + score.width, score.y)}) {
		const float u = static_cast<float>(M(0, 0) * p.x + M(0, 1) * p.y + M(0, 2)), v = static_cast<float>(M(1, 0) * p.x + M(1, 1) * p.y + M(1, 2));
		x0 = std::min(x0, u), y0 = std::min(y0, v), x1 = std::max(x1, u), y1 = std::max(y1, v);
	}
	const cv::Rect2f truth(2 * x0, 2 * y0, 2 * (x1 - x0), 2 * (y1 - y0));
	RegionProposer proposer({}, 1280, 720);
	/* The baseline now runs along (cos a, -sin a) in the image (y down): roll -a. */
	proposer.propose(viewOf(rotated), nullptr, static_cast<float>(-14.0 * M_PI / 180.0));
	EXPECT_GT(bestIou(proposer, truth), 0.6f);
}

TEST(RegionProposals, SearchesWallsOnlyAndLettersOfALettersSize)
{
	/* One fronto-parallel plane at 2 m: a wall when gravity is the image's down, a floor seen from above when it is the optical axis. */
	const geometry::PinholeCamera rgb = test::centredCamera(1280, 720, 1040), depth = test::centredCamera(360, 180, 290);
	geometry::SurfacePriors priors(rgb, depth, Eigen::Isometry3d::Identity());
	std::vector<std::uint16_t> at2m(360 * 180, 2000), at35cm(360 * 180, 350);
	cv::Mat page = wall();
	const cv::Rect word = write(page, "SEVEN", {200, 200}, 1.2); /* about 30 px tall at level 0: 6 cm at 2 m */
	RegionProposer proposer({}, 1280, 720);

	priors.update({at2m.data(), 360, 180, 1000.0}, Eigen::Vector3d(0, 1, 0));
	proposer.propose(viewOf(page), &priors);
	EXPECT_GT(bestIou(proposer, inFrame(word)), 0.6f) << "on a wall";

	priors.update({at2m.data(), 360, 180, 1000.0}, Eigen::Vector3d(0, 0, 1));
	proposer.propose(viewOf(page), &priors);
	EXPECT_EQ(proposer.proposals().size(), 0u) << "on the floor";
	EXPECT_EQ(proposer.lastStats().pixels, 0);

	priors.update({at35cm.data(), 360, 180, 1000.0}, Eigen::Vector3d(0, 1, 0));
	proposer.propose(viewOf(page), &priors);
	EXPECT_EQ(proposer.proposals().size(), 0u) << "letters 1 cm tall at 35 cm: print, not a sign";
	EXPECT_GT(proposer.lastStats().regions, 0);
	EXPECT_EQ(proposer.lastStats().on_surface, 0);
}

TEST(RegionProposals, ProposeAllocatesNothing)
{
	cv::Mat page = wall();
	write(page, "FOUR", {60, 100});
	write(page, "SCORE", {300, 250}, 1.4);
	RegionProposer proposer({}, 1280, 720);
	proposer.propose(viewOf(page), nullptr);
	test::AllocationScope scope;
	proposer.propose(viewOf(page), nullptr, 0.05f);
	EXPECT_EQ(scope.allocations(), 0u);
	EXPECT_GT(proposer.proposals().size(), 0u);
}

TEST(RegionProposals, ATallerRegionFusedInDoesNotStretchTheWord)
{
	/* A post 1.6x the letters' height just after the word (a plate's edge, a door frame) fuses with it. */
	cv::Mat page = wall();
	const cv::Rect word = write(page, "SEVEN", {200, 200}, 1.2);
	const int postHeight = word.height * 16 / 10;
	cv::rectangle(page, cv::Rect(word.x + word.width + 4, word.y + word.height / 2 - postHeight / 2, 4, postHeight), cv::Scalar(35), cv::FILLED);
	for (const bool median : {false, true}) {
		RegionProposalConfig config;
		config.median_line = median;
		RegionProposer proposer(config, 1280, 720);
		proposer.propose(viewOf(page), nullptr);
		ASSERT_FALSE(proposer.proposals().empty());
		const Proposal &p = proposer.proposals()[0];
		const float height = 2.0f * static_cast<float>(word.height);
		if (median)
			EXPECT_NEAR(p.height, height, 0.2f * height) << "the letters' median line";
		else
			EXPECT_GT(p.height, 1.4f * height) << "the union takes the post in";
	}
}

TEST(RegionProposals, RefusesImagesBeyondTheFrameItWasSizedFor)
{
	cv::Mat tall(400, 640, CV_8UC1, cv::Scalar(200)); /* level 1 of a 720p frame is 360 rows */
	write(tall, "FOUR", {60, 380});
	RegionProposer proposer({}, 1280, 720);
	proposer.propose(viewOf(tall), nullptr);
	EXPECT_TRUE(proposer.proposals().empty());
	EXPECT_EQ(proposer.lastStats().pixels, 0);
	proposer.propose(GrayView{}, nullptr);
	EXPECT_TRUE(proposer.proposals().empty());
}
