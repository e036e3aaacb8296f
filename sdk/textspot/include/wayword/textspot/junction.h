#pragma once

// The junction binary pattern (JBP) of the first paper (Sec. III): for a nucleus
// pixel, N directions are sampled at M radii; a sample whose intensity is within a
// threshold of the nucleus lies on the nucleus' stroke (labelled 1). A direction is
// set in the pattern when all its radii are 1: a line segment leaves the nucleus
// that way. Uniform or partly uniform patches are rejected early, FAST-like, from
// the outer ring alone (a run of too many consecutive 1s is an area, not a stroke).
// Each junction is then classified as the paper's descriptor needs it: its number of
// segments (1 terminal, 2 corner, 3 or more T/X) and where its segments point,
// vertically (none, up, down, both) and horizontally (none, left, right, both).

#include <array>
#include <cstdint>
#include <vector>

namespace wayword::textspot {

struct JunctionParams {
	int directions = 16;  /* N, at most 32 */
	int radii = 3;        /* M, at most 4, evenly spaced up to outer_radius */
	int outer_radius = 7; /* r0 of the paper, in pixels of the pyramid level */
	int threshold = 32;   /* |I(sample) - I(nucleus)| below this: on the same stroke */
	int max_segment_directions = 4; /* a longer run of 1s on the outer ring is an area */
	bool reject_straight = true;    /* two opposite segments: inside a stroke, not a junction */
	bool lookup_tables = true;      /* speed only (N <= 16): the same codes with or without (tested) */
};

/* Pointing classes, as bit sets: vertical 1 = up, 2 = down; horizontal 1 = left, 2 = right. */
enum PointingBits : std::uint8_t { kPointsNone = 0, kPointsUp = 1, kPointsDown = 2, kPointsLeft = 1, kPointsRight = 2 };

struct JunctionCode {
	std::uint32_t pattern = 0;  /* bit d: a segment leaves in direction d (d0 up, clockwise) */
	std::uint8_t segments = 0;  /* 1, 2 or 3 (3 or more) */
	std::uint8_t vertical = 0;  /* PointingBits: up, down */
	std::uint8_t horizontal = 0; /* PointingBits: left, right */

	/* The 3 x 4 x 4 = 48 classes of the paper's descriptor. */
	int descriptorClass() const { return (segments - 1) * 16 + vertical * 4 + horizontal; }
	/* A junction whose strokes go down (the top of a letter) and up (its bottom). */
	bool pointsDownOnly() const { return vertical == kPointsDown; }
	bool pointsUpOnly() const { return vertical == kPointsUp; }
};

/*
 * JunctionEncoder: computes the JBP of a nucleus from precomputed sample offsets.
 * With at most 16 directions, the early rejection of an outer ring and the
 * classification of a final pattern are looked up in two tables of 2^N bytes built
 * at construction by the same code that computes them otherwise (most of encode()'s
 * time went to the segments' circular runs and their pointing, per junction).
 *
 * Thread contract: immutable after setStride(); encode() may run on any thread.
 * Ownership: offsets in fixed arrays; the two tables (64 KiB each at N = 16)
 * allocated in the constructor, never after.
 */
class JunctionEncoder
{
public:
	explicit JunctionEncoder(const JunctionParams &params = {});

	/* Linear offsets for images of this row stride (bytes). */
	void setStride(int stride);
	/* Pixels a nucleus must keep from every image border. */
	int margin() const { return params_.outer_radius; }
	const JunctionParams &params() const { return params_; }

	/* The JBP of the nucleus at `p` (inside the margin); false when it is no junction. */
	bool encode(const std::uint8_t *p, JunctionCode &out) const;

private:
	/* The outer ring's pattern shows an area or nothing: no junction (uniform, or a run of too many 1s). */
	bool outerRejects(std::uint32_t bits) const;
	/* Segments and pointing of a final pattern; false when it is no junction (none, or a straight stroke). */
	bool classify(std::uint32_t bits, JunctionCode &out) const;

	JunctionParams params_;
	std::array<int, 32 * 4> dx_{}, dy_{}, offset_{};
	std::vector<std::uint8_t> outerRejected_; /* per outer pattern: 1 when outerRejects() (N <= 16), else empty */
	std::vector<std::uint8_t> classOf_;       /* per final pattern: 0 no junction, else 0x80 | segments | vertical << 2 | horizontal << 4 */
};

} /* namespace wayword::textspot */
