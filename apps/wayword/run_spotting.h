#pragma once

// How well a run read the signs, where the true words of each frame are known (a
// simulated session, or a replay with words.txt): precision and recall of the
// words the run published, split into what the spotter accepted and the near
// misses the map verified (the first paper's section F: SLAM supporting text
// spotting). Scored as bench_textspot scores the spotter alone: a published word is
// right when a true word of its text in that frame overlaps its box by half.

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "wayword/core/clock.h"
#include "wayword/hal/replay_dataset.h"

namespace wayword::app {

/* A published word of the run (PipelineSink::onDetection). */
struct SpottedWord {
	Timestamp timestamp = 0;
	std::string text;
	std::array<float, 8> quad{};
	bool near_miss = false; /* refused by the spotter, verified by the map */
	bool tracked = false;   /* read by the tracker where the VIO carried a sign read in another frame */
};

/* Counts over the true lexicon words of the frames the run mapped. */
struct RecallCounts {
	int words = 0;      /* true words */
	int by_spotter = 0; /* read by an accepted word */
	int with_map = 0;   /* read by an accepted word, a verified near miss or the tracker */

	double recallBySpotter() const { return share(by_spotter, words); }
	double recallWithMap() const { return share(with_map, words); }
	/* part / whole; 0 with nothing to divide. */
	static double share(int part, int whole) { return whole > 0 ? static_cast<double>(part) / whole : 0.0; }
};

/* One true word >= min_height of one frame, and how it was read. */
struct ViewOutcome {
	enum class Read : std::uint8_t { kNot, kBySpotter, kByMap, kByTracker } read = Read::kNot;
	Timestamp timestamp = 0;
	std::string text;
	double incidence_deg = -1.0; /* the angle between the ray to its sign and the sign's normal; < 0: not known */
};

/* Recall over the true words whose sign was seen at an incidence in [from_deg, to_deg). */
struct IncidenceRecall {
	double from_deg = 0.0, to_deg = 0.0;
	RecallCounts counts;
};

/* The incidence a true word's sign was seen at (degrees, 0: head-on), < 0 where not known (no true pose, or no sign of its text). */
using IncidenceOf = std::function<double(const hal::WordTruth &)>;

struct SpottingEvaluation {
	RecallCounts all;     /* true words >= min_height px tall (the mean of the quad's side edges) */
	RecallCounts legible; /* of those, >= 12 px a letter wide */
	/*
	 * By the incidence of the sign (0-45, 45-60, 60-70, 70-80, 80-90 degrees), where
	 * an IncidenceOf was given: a word seen further than 70 degrees off its sign's
	 * normal shows a third of its width or less, and how well those are read is a
	 * matter of pixels a letter more than of the spotter. Empty without one.
	 */
	std::vector<IncidenceRecall> by_incidence;
	RecallCounts within_70_deg; /* the words seen within 70 degrees of head-on */
	int accepted = 0, accepted_right = 0;         /* the spotter's accepted words, and those right */
	int near_misses = 0, near_misses_right = 0;   /* the verified near misses, and those right */
	int tracked = 0, tracked_right = 0;           /* the tracker's readings, and those right */
	int frames = 0;                                /* frames scored */
	std::vector<ViewOutcome> views;                /* every true word counted in `all`, in time order */

	double precisionAccepted() const { return RecallCounts::share(accepted_right, accepted); }
	double precisionNearMisses() const { return RecallCounts::share(near_misses_right, near_misses); }
	double precisionTracked() const { return RecallCounts::share(tracked_right, tracked); }
	double precision() const { return RecallCounts::share(accepted_right + near_misses_right + tracked_right, accepted + near_misses + tracked); }
	int published() const { return accepted + near_misses + tracked; }
};

/*
 * Scores `published` against `truth` over the frames at `frames` (the run's mapped
 * frames, in time order). A word counts once however many published words read it;
 * true words of other frames are left out. With `incidenceOf`, recall is also split
 * by the incidence each true word's sign was seen at (by_incidence, within_70_deg).
 */
SpottingEvaluation evaluateSpotting(const std::vector<SpottedWord> &published, const std::vector<hal::WordTruth> &truth,
				    const std::vector<Timestamp> &frames, double minHeight = 24.0, const IncidenceOf &incidenceOf = {});

/* The views of known incidence counted in bins of `width_deg` over 0-90 degrees (the last bin holds 90), for a curve of recall against incidence. */
std::vector<IncidenceRecall> recallByIncidence(const std::vector<ViewOutcome> &views, double width_deg);

} /* namespace wayword::app */
