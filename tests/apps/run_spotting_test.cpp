#include <gtest/gtest.h>

#include "run_spotting.h"

using namespace wayword;
using namespace wayword::app;

namespace {

hal::WordTruth trueWord(Timestamp t, const char *text, double x0, double y0, double x1, double y1)
{
	hal::WordTruth w;
	w.timestamp = t;
	w.text = text;
	w.quad = {x0, y0, x1, y0, x1, y1, x0, y1};
	return w;
}

SpottedWord spotted(Timestamp t, const char *text, float x0, float y0, float x1, float y1, bool nearMiss)
{
	return {t, text, {x0, y0, x1, y0, x1, y1, x0, y1}, nearMiss};
}

} /* namespace */

TEST(RunSpotting, CountsRecallWithAndWithoutTheMapsNearMisses)
{
	const std::vector<Timestamp> frames = {100, 200, 300};
	const std::vector<hal::WordTruth> truth = {
		trueWord(100, "FOUR", 100, 100, 260, 140),   /* 40 px tall, 40 px a letter: read by the spotter */
		trueWord(100, "SEVEN", 500, 100, 550, 130),  /* 30 px tall, 10 px a letter: read by a near miss */
		trueWord(200, "FOUR", 100, 100, 260, 140),   /* missed */
		trueWord(200, "AGO", 700, 100, 730, 110),    /* 10 px tall: not counted */
		trueWord(300, "NO_SMOKING", 10, 10, 400, 60), /* a phrase, '_' for its space: read */
		trueWord(400, "FOUR", 100, 100, 260, 140),   /* a frame the run did not map: not counted */
	};
	const std::vector<SpottedWord> published = {
		spotted(100, "FOUR", 105, 100, 262, 141, false),
		spotted(100, "SEVEN", 498, 101, 552, 131, true),
		spotted(200, "SEVEN", 100, 100, 260, 140, false), /* the wrong word where FOUR is */
		spotted(200, "FOUR", 900, 100, 1000, 140, true),  /* FOUR, but nowhere near it */
		spotted(300, "NO SMOKING", 10, 10, 400, 60, false),
		spotted(400, "FOUR", 100, 100, 260, 140, false),  /* unmapped frame: not scored */
	};
	const SpottingEvaluation e = evaluateSpotting(published, truth, frames);
	EXPECT_EQ(e.frames, 3);
	EXPECT_EQ(e.all.words, 4);
	EXPECT_EQ(e.all.by_spotter, 2);
	EXPECT_EQ(e.all.with_map, 3);
	EXPECT_EQ(e.legible.words, 3); /* SEVEN is 10 px a letter */
	EXPECT_EQ(e.legible.by_spotter, 2);
	EXPECT_EQ(e.legible.with_map, 2);
	EXPECT_EQ(e.accepted, 3);
	EXPECT_EQ(e.accepted_right, 2);
	EXPECT_EQ(e.near_misses, 2);
	EXPECT_EQ(e.near_misses_right, 1);
	EXPECT_DOUBLE_EQ(e.all.recallBySpotter(), 0.5);
	EXPECT_DOUBLE_EQ(e.all.recallWithMap(), 0.75);
	EXPECT_DOUBLE_EQ(e.precision(), 3.0 / 5.0);
	EXPECT_EQ(e.published(), 5);
	/* Each counted view, in time order, with how it was read. */
	ASSERT_EQ(e.views.size(), 4u);
	EXPECT_EQ(e.views[0].read, ViewOutcome::Read::kBySpotter);
	EXPECT_EQ(e.views[1].read, ViewOutcome::Read::kByMap);
	EXPECT_EQ(e.views[1].text, "SEVEN");
	EXPECT_EQ(e.views[2].read, ViewOutcome::Read::kNot);
	EXPECT_EQ(e.views[3].text, "NO SMOKING");
	EXPECT_EQ(e.views[3].timestamp, 300);
}

TEST(RunSpotting, NothingToScoreIsZeroes)
{
	const SpottingEvaluation e = evaluateSpotting({}, {}, {});
	EXPECT_EQ(e.all.words, 0);
	EXPECT_EQ(e.accepted + e.near_misses, 0);
	EXPECT_EQ(e.precision(), 0.0) << "nothing published: no division by zero";
}
