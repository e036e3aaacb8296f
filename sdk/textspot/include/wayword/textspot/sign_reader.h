#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include <opencv2/core.hpp>

#include "wayword/core/status.h"
#include "wayword/textspot/placement_verifier.h"

namespace wayword::textspot {

/* How far SignReader looks around a predicted quad, and what it takes as read. */
struct SignReaderConfig {
	/* Fractions of the quad's height: the predicted quad is tried moved up to this far across (at most half its width), and up and down. */
	float search_across = 0.3f;
	float search_up = 0.15f;
	/* Placements each side of the prediction across (up and down: one), before one finer step around the best. */
	int steps_across = 2;
	/* The word's reader must score its best placement at least this (a logit). */
	float min_logit = 2.0f;
	/* Quads shorter than this (px, the mean of the side edges), or narrower than min_width_px, are not read. */
	float min_height_px = 16.0f;
	/* px: a view this narrow is placed to a pixel or two at best, a fifth of its width. */
	float min_width_px = 10.0f;
	/*
	 * A placement with a corner nearer the frame's edge than frame_margin px and
	 * edge_margin_heights of its height is not tried: a prediction frames its word only
	 * to a few pixels, so a word near the edge may be cut by it.
	 */
	int frame_margin = 8;
	float edge_margin_heights = 0.5f;
};

/* What SignReader::read found. */
struct SignReading {
	bool read = false;
	float logit = 0.0f;            /* the best placement's */
	std::array<float, 8> quad{};   /* the best placement: the predicted quad moved */
	int placements = 0;            /* placements described */
};

/*
 * SignReader: reads one known word at a quad predicted for it, e.g. a sign read in
 * another frame and carried into this one by the VIO and its wall's plane. Word
 * windows find no grazing view of a few pixels a letter (their junctions are gone),
 * but the grey levels still hold the letters' strokes: a logistic regression of the
 * word on the placement's gradient histograms (PlacementVerifier::describeQuad, the
 * models `wayword train` learns as sign readers from labelled quads) tells the word
 * from the wall, another sign or part of one. The prediction is off by the VIO's
 * error and the plane's, a few pixels: the quad is tried on a grid of small moves and
 * the best placement is refined by half a step.
 *
 * Memory: a PlacementVerifier's buffers and the models, set before use; read()
 * allocates nothing. Thread contract: thread-bound. Ownership: owns its models (a
 * copy); read() borrows the frame for the call.
 */
class SignReader
{
public:
	SignReader(std::size_t words, const SignReaderConfig &config = {});

	/* Copies the models of `readers` (one a word, PlacementVerifier's layout); an error for another lexicon's size. */
	Status setModels(const PlacementVerifier &readers);
	bool hasModel(int word) const { return verifier_.hasModel(word); }
	std::size_t models() const { return verifier_.models(); }
	const SignReaderConfig &config() const { return config_; }

	/* Reads `word` at `predicted` (u0 v0 .. u3 v3) in an 8-bit grey frame. */
	SignReading read(const cv::Mat &gray, const std::array<float, 8> &predicted, int word);

private:
	/* The logit of `word` at the predicted quad moved by (dx, dy) px; false where that placement is not tried. */
	bool score(const cv::Mat &gray, const std::array<float, 8> &predicted, int word, float dx, float dy, float &logit);

	SignReaderConfig config_;
	PlacementVerifier verifier_;
};

/* The mean length of a quad's side edges (its height, px). */
float quadHeight(const std::array<float, 8> &quad);
/* The mean length of its top and bottom edges (its width, px). */
float quadWidth(const std::array<float, 8> &quad);
/* The quad moved by (dx, dy) px. */
std::array<float, 8> movedQuad(const std::array<float, 8> &quad, float dx, float dy);

} /* namespace wayword::textspot */
