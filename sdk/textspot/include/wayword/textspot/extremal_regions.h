#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "wayword/textspot/image_pyramid.h"

namespace wayword::textspot {

/* An extremal region in the pixels of the image it was extracted from. */
struct ExtremalRegion {
	int x0 = 0, y0 = 0, x1 = 0, y1 = 0; /* bounding box, inclusive */
	int area = 0;
	int holes = 0;
	std::uint8_t level = 0; /* threshold: the region's pixels are all at or below it (above it when bright) */
	bool bright = false;    /* lighter than its surround (light text on a dark plate) */
	float growth = 0.0f;    /* relative area growth per grey level where it was taken: lower is more stable */
	int width() const { return x1 - x0 + 1; }
	int height() const { return y1 - y0 + 1; }
};

/* The shape of a region that can be a letter; others are never reported. */
struct ExtremalRegionConfig {
	int min_area = 12;           /* px */
	int min_height = 6, max_height = 90; /* px */
	float min_aspect = 0.08f, max_aspect = 2.0f; /* width / height */
	float min_fill = 0.12f, max_fill = 1.0f;      /* area / box area (an I fills its box) */
	int max_holes = 2;           /* the paper's criterion: fewer than three ('B' has two) */
	int min_contrast = 40;       /* grey levels between its darkest pixel and its threshold: wall texture has a few */
	float max_growth = 0.25f;    /* per grey level: a region still growing this fast is not yet a letter */
	int max_regions = 2048;      /* per extraction: more are counted, not kept */
};

struct ExtremalRegionStats {
	int pixels = 0;   /* pixels sorted and joined */
	int regions = 0;  /* reported */
	int dropped = 0;  /* over max_regions */
};

/*
 * ExtremalRegionExtractor: the extremal regions of an 8-bit image (connected sets
 * whose pixels are all darker, or all lighter, than every pixel around them) by
 * joining pixels in order of intensity with a union-find forest, one grey level at a
 * time. Each region keeps its box, area and Euler number as pixels join (the Euler
 * number from the 2 x 2 quads each new pixel completes, so holes cost nothing extra);
 * at the end of each level, a region shaped like a letter is remembered at its most
 * stable level (least relative growth), and reported when it merges with another
 * region of letter size or the image ends. A mask restricts the pixels that take
 * part: the scene priors (vertical surfaces at a plausible range) come in there, so
 * a floor's texture is never sorted.
 *
 * Memory: forest, order and region lists are sized in the constructor from the
 * largest image; extract() allocates nothing. Thread contract: thread-bound.
 * Ownership: owns its buffers; regions() is valid until the next extract().
 */
class ExtremalRegionExtractor
{
public:
	ExtremalRegionExtractor(int max_width, int max_height, const ExtremalRegionConfig &config = {});

	/*
	 * Appends the regions of `image` of one polarity; `mask` (same size, row stride
	 * mask_stride; null: every pixel) marks with non-zero the pixels that may join.
	 * False when the image exceeds the capacity. clear() starts a new list.
	 */
	bool extract(const GrayView &image, const std::uint8_t *mask, int mask_stride, bool bright);
	void clear();

	std::span<const ExtremalRegion> regions() const { return {regions_.data(), count_}; }
	const ExtremalRegionStats &stats() const { return stats_; }
	const ExtremalRegionConfig &config() const { return config_; }

private:
	/* A region's state, kept at its root pixel. */
	struct Node {
		std::int32_t area;
		std::int16_t x0, y0, x1, y1;
		std::int32_t euler4;    /* 4 x the Euler number (quad counts Q1 - Q3 - 2 QD, 8-connected) */
		std::int32_t lastArea;  /* area when last evaluated, at lastLevel (-1: never) */
		std::int16_t lastLevel;
		std::int16_t darkest;   /* level of its first pixel */
		std::int16_t evaluated; /* the level it was last evaluated at: once per level */
		std::int16_t touched;   /* the level a pixel last joined it at */
		/* its most stable letter-shaped state so far (growth < 0: none) */
		std::int16_t bx0, by0, bx1, by1;
		std::int32_t barea;
		std::int16_t bholes, blevel;
		float bgrowth;
	};
	std::int32_t find(std::int32_t i);
	void join(std::int32_t a, std::int32_t b);
	/* At the end of `level`: its growth since last evaluated; remembered if the most stable letter shape yet. */
	void evaluate(std::int32_t root, int level);
	/* When first touched at `level` (or the image ends): its state since last evaluated, if unchanged. */
	void consider(Node &n, int level);
	void remember(Node &n, float growth, int level);
	void report(const Node &n);

	ExtremalRegionConfig config_;
	int maxWidth_, maxHeight_;
	bool bright_ = false;
	std::vector<std::int32_t> parent_; /* one per padded pixel; < 0: not joined yet */
	std::vector<Node> nodes_;          /* one per padded pixel, valid at roots */
	std::vector<std::int32_t> order_; /* padded pixel indices sorted by level */
	std::vector<std::int32_t> touched_;
	std::vector<ExtremalRegion> regions_;
	std::size_t count_ = 0;
	ExtremalRegionStats stats_;
};

} /* namespace wayword::textspot */
