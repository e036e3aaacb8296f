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
#include <cstddef>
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
 * A binary image packed a bit a pixel, inside a border of `margin` zero pixels that
 * the samples may read: pixel (x, y) is bit (x + margin) of row (y + margin), bit b of
 * a row being bit b % 64 of its word b / 64.
 */
struct InkBits {
	const std::uint64_t *words = nullptr;
	int words_per_row = 0; /* at least (width + 2 margin + 63) / 64 + 1 */
	int width = 0, height = 0;
	int margin = 0; /* at least the encoder's margin() */

	static int wordsPerRow(int width, int margin) { return (width + 2 * margin + 63) / 64 + 1; }
};

/*
 * JunctionEncoder: computes the JBP of a nucleus from precomputed sample offsets.
 * With at most 16 directions, the early rejection of an outer ring and the
 * classification of a final pattern are looked up in two tables of 2^N bytes built
 * at construction by the same code that computes them otherwise (most of encode()'s
 * time went to the segments' circular runs and their pointing, per junction).
 *
 * Thread contract: immutable after setStride(); encode() and encodeInk() may run on any thread.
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
	/*
	 * encode() in two steps, for 16 nuclei in a row: the outer-ring patterns of p .. p + 15
	 * (all inside the margin) in one pass of vector loads and compares, then each
	 * nucleus from its ring. Only where ringsInVectors() (N <= 16, 1 <= threshold <= 255,
	 * GCC or Clang); the same codes as encode() (tested).
	 */
	bool ringsInVectors() const;
	void outerRings16(const std::uint8_t *p, std::uint16_t rings[16]) const;
	bool encodeWithRing(const std::uint8_t *p, std::uint32_t ring, JunctionCode &out) const;
	/*
	 * The codes of every pixel of a packed binary image into out (row y from
	 * out + y * out_stride): JunctionCode{} where the pixel is no ink or no junction.
	 * For a 0/255 image and 1 <= threshold <= 255 these are encode()'s codes at the 255
	 * pixels (tested), but each of the N x M samples is one shift for 64 pixels, and
	 * the early rejection is a handful of word operations: only the survivors'
	 * patterns are gathered bit by bit. (The decoder encodes every ink pixel of a
	 * crop, several times a crop: per pixel, that was 18 % of the spotter.) False when
	 * the layout is too small for the encoder's samples.
	 */
	bool encodeInk(const InkBits &ink, JunctionCode *out, std::size_t out_stride) const;

private:
	/* The outer ring's pattern shows an area or nothing: no junction (uniform, or a run of too many 1s). */
	bool outerRejects(std::uint32_t bits) const;
	/* Segments and pointing of a final pattern; false when it is no junction (none, or a straight stroke). */
	bool classify(std::uint32_t bits, JunctionCode &out) const;
	/* classify() through the table where there is one; `out` untouched when it is no junction. */
	bool classifyFinal(std::uint32_t bits, JunctionCode &out) const;

	JunctionParams params_;
	std::array<int, 32 * 4> dx_{}, dy_{}, offset_{};
	std::vector<std::uint8_t> outerRejected_; /* per outer pattern: 1 when outerRejects() (N <= 16), else empty */
	std::vector<std::uint8_t> classOf_;       /* per final pattern: 0 no junction, else 0x80 | segments | vertical << 2 | horizontal << 4 */
};

} /* namespace wayword::textspot */
