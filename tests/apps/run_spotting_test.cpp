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

/* The tracker's readings count apart from the spotter's and the map's, in precision and as views read. */
TEST(RunSpotting, CountsTheTrackersReadingsApart)
{
	const std::vector<Timestamp> frames = {100, 200};
	const std::vector<hal::WordTruth> truth = {
		trueWord(100, "FOUR", 100, 100, 260, 140),
		trueWord(200, "FOUR", 120, 100, 280, 140),
	};
	SpottedWord tracked = spotted(100, "FOUR", 104, 101, 258, 139, false);
	tracked.tracked = true;
	SpottedWord wrong = spotted(200, "FOUR", 600, 100, 760, 140, false);
	wrong.tracked = true;
	const SpottingEvaluation e = evaluateSpotting({tracked, wrong, spotted(200, "FOUR", 121, 100, 279, 141, false)}, truth, frames);
	EXPECT_EQ(e.tracked, 2);
	EXPECT_EQ(e.tracked_right, 1);
	EXPECT_EQ(e.accepted, 1);
	EXPECT_EQ(e.all.by_spotter, 1);
	EXPECT_EQ(e.all.with_map, 2);
	EXPECT_DOUBLE_EQ(e.precisionTracked(), 0.5);
	EXPECT_DOUBLE_EQ(e.precision(), 2.0 / 3.0);
	EXPECT_EQ(e.published(), 3);
	ASSERT_EQ(e.views.size(), 2u);
	EXPECT_EQ(e.views[0].read, ViewOutcome::Read::kByTracker);
	EXPECT_EQ(e.views[1].read, ViewOutcome::Read::kBySpotter);
}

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

TEST(RunSpotting, SplitsRecallByTheIncidenceOfTheSign)
{
	const std::vector<Timestamp> frames = {100, 200};
	const std::vector<hal::WordTruth> truth = {
		trueWord(100, "FOUR", 100, 100, 260, 140), /* head-on: read */
		trueWord(100, "AND", 400, 100, 520, 140),  /* 65 degrees: missed */
		trueWord(200, "FOUR", 100, 100, 260, 140), /* 85 degrees: missed */
		trueWord(200, "SEVEN", 600, 100, 800, 140), /* no sign known: in no band */
		trueWord(200, "AND", 400, 100, 520, 140),  /* exactly 90: the last band holds it */
	};
	const std::vector<SpottedWord> published = {
		spotted(100, "FOUR", 100, 100, 260, 140, false),
		spotted(200, "AND", 400, 100, 520, 140, true),
	};
	const IncidenceOf incidence = [](const hal::WordTruth &w) {
		if (w.text == "SEVEN")
			return -1.0;
		if (w.timestamp == 100)
			return w.text == "FOUR" ? 10.0 : 65.0;
		return w.text == "FOUR" ? 85.0 : 90.0;
	};
	const SpottingEvaluation e = evaluateSpotting(published, truth, frames, 24.0, incidence);
	ASSERT_EQ(e.by_incidence.size(), 5u);
	EXPECT_EQ(e.by_incidence[0].from_deg, 0.0);
	EXPECT_EQ(e.by_incidence[4].to_deg, 90.0);
	EXPECT_EQ(e.by_incidence[0].counts.words, 1);
	EXPECT_EQ(e.by_incidence[0].counts.by_spotter, 1);
	EXPECT_EQ(e.by_incidence[1].counts.words, 0);
	EXPECT_EQ(e.by_incidence[2].counts.words, 1); /* 60-70 */
	EXPECT_EQ(e.by_incidence[2].counts.with_map, 0);
	EXPECT_EQ(e.by_incidence[3].counts.words, 0);
	EXPECT_EQ(e.by_incidence[4].counts.words, 2); /* 85 and 90 */
	EXPECT_EQ(e.by_incidence[4].counts.by_spotter, 0);
	EXPECT_EQ(e.by_incidence[4].counts.with_map, 1);
	EXPECT_EQ(e.all.words, 5) << "a word of no known sign still counts in all";
	EXPECT_EQ(e.within_70_deg.words, 2);
	EXPECT_DOUBLE_EQ(e.within_70_deg.recallBySpotter(), 0.5);
	ASSERT_EQ(e.views.size(), 5u);
	EXPECT_DOUBLE_EQ(e.views[1].incidence_deg, 65.0);
	EXPECT_LT(e.views[3].incidence_deg, 0.0);
}

TEST(RunSpotting, NoIncidenceNoBands)
{
	const SpottingEvaluation e = evaluateSpotting({}, {trueWord(100, "FOUR", 100, 100, 260, 140)}, {100});
	EXPECT_TRUE(e.by_incidence.empty());
	EXPECT_EQ(e.within_70_deg.words, 0);
	ASSERT_EQ(e.views.size(), 1u);
	EXPECT_LT(e.views[0].incidence_deg, 0.0);
}

TEST(RunSpotting, RecallByIncidenceInEvenBins)
{
	std::vector<ViewOutcome> views;
	const auto view = [&](double deg, ViewOutcome::Read read) { views.push_back({read, 0, "FOUR", deg}); };
	view(2.0, ViewOutcome::Read::kBySpotter);
	view(9.9, ViewOutcome::Read::kNot);
	view(10.0, ViewOutcome::Read::kByMap);
	view(90.0, ViewOutcome::Read::kNot); /* the last bin holds 90 */
	view(-1.0, ViewOutcome::Read::kBySpotter); /* not known: in no bin */
	const std::vector<IncidenceRecall> bins = recallByIncidence(views, 10.0);
	ASSERT_EQ(bins.size(), 9u);
	EXPECT_EQ(bins[0].counts.words, 2);
	EXPECT_EQ(bins[0].counts.by_spotter, 1);
	EXPECT_EQ(bins[1].counts.words, 1);
	EXPECT_EQ(bins[1].counts.by_spotter, 0);
	EXPECT_EQ(bins[1].counts.with_map, 1);
	EXPECT_EQ(bins[8].counts.words, 1);
	EXPECT_DOUBLE_EQ(bins[8].to_deg, 90.0);
	EXPECT_TRUE(recallByIncidence(views, 0.0).empty());
	EXPECT_EQ(recallByIncidence(views, 7.0).size(), 13u) << "the last bin is cut at 90";
	EXPECT_DOUBLE_EQ(recallByIncidence(views, 7.0).back().to_deg, 90.0);
}
