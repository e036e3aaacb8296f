#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "wayword/geometry/surface_priors.h"
#include "wayword/textspot/extremal_regions.h"
#include "wayword/textspot/word_proposals.h"

namespace wayword::textspot {

struct RegionProposalConfig {
	int level = 1; /* pyramid level the regions are extracted at (1: 640 x 360 for a 720p frame) */
	bool dark = true, bright = true; /* polarities: dark text on a light plate, light on dark */
	/* letter shapes, in pixels of `level` (9 px there: 18 px letters in the frame) */
	ExtremalRegionConfig regions{.min_area = 10, .min_height = 9, .max_height = 90};
	/* scene priors: a letter lies on a vertical surface and is this tall (m) */
	bool require_vertical = true;
	bool keep_without_depth = false; /* pixels no depth reading reached: searched too (then no size test) */
	/*
	 * Text has contrast: blocks of block x block pixels whose grey levels span less
	 * than min_block_contrast, and none of whose eight neighbours span more, are not
	 * sorted (plain wall, most of a frame).
	 */
	int block = 4;
	int min_block_contrast = 40;
	double min_letter_height = 0.03, max_letter_height = 0.30;
	/* words: each region widened by `expand` x its height on each side; touching ones of one polarity fuse */
	float expand = 0.5f;
	float max_height_ratio = 1.8f;  /* taller / shorter letter of one word */
	float max_centre_offset = 0.35f; /* vertical offset of two letters' centres, per the taller's height */
	int min_regions = 2;             /* letters a proposal holds at least */
	float min_aspect = 0.8f, max_aspect = 24.0f; /* a proposal's width / height */
	bool median_line = true; /* a proposal's height: its letters' median line and height, not their union */
	float nms_overlap = 0.6f;
	int max_proposals = 24;
};

struct RegionProposalStats {
	int pixels = 0;       /* pixels sorted (after the surface mask), both polarities */
	int regions = 0;      /* letter-shaped extremal regions */
	int on_surface = 0;   /* of them, on a vertical surface at a letter's physical height */
	int groups = 0;       /* fused groups of min_regions or more */
	int proposals = 0;
	int dropped = 0;      /* regions over capacity, counted */
};

/*
 * RegionProposer: Algorithm 2 of the first paper, word proposals from extremal
 * regions and scene priors. Pixels are masked to the vertical surfaces the depth
 * camera sees (geometry::SurfacePriors) before anything is sorted, so walls are
 * searched and floors, ceilings and the far field are not; extremal regions of both
 * polarities with fewer than three holes are kept where their height, at the depth
 * under them, is a letter's; the camera's roll (from gravity) is taken out, each
 * region is widened by half its height and touching regions of similar height on one
 * line fuse into a word proposal. Proposals carry no word: the decoder reads each
 * against the whole lexicon.
 *
 * Memory: extractor, mask, region and proposal lists are sized in the constructor;
 * propose() allocates nothing. Thread contract: thread-bound. Ownership: owns its
 * buffers; the priors are borrowed for the call; proposals() is valid until the next
 * propose().
 */
class RegionProposer
{
public:
	/* max_width / max_height: the largest frame (level 0). */
	RegionProposer(const RegionProposalConfig &config, int max_width, int max_height);

	/*
	 * `image` is the frame's pyramid level config.level; priors null: every pixel and
	 * no size test. roll: the image's rotation of the horizon (radians, from gravity).
	 */
	void propose(const GrayView &image, const geometry::SurfacePriors *priors, float roll = 0.0f);

	std::span<const Proposal> proposals() const { return {proposals_.data(), proposalCount_}; }
	/* The regions kept (on a surface, letter-sized), in frame pixels: for debug pictures. */
	std::span<const ExtremalRegion> letters() const { return {letters_.data(), letterCount_}; }
	const RegionProposalStats &lastStats() const { return stats_; }
	const RegionProposalConfig &config() const { return config_; }
	/* The last frame's search mask at config.level (non-zero: searched), for debug pictures. */
	GrayView mask() const { return {mask_.data(), maskWidth_, maskHeight_, maskStride_}; }

private:
	struct Letter {
		float x0, x1, y0, y1; /* box in the roll-free frame, frame pixels */
		float cy, height;
		bool bright;
	};
	void buildMask(const GrayView &image, const geometry::SurfacePriors *priors);
	void keepLetters(const geometry::SurfacePriors *priors, float roll, float cx, float cy);
	void fuse(float roll, float cx, float cy, int width, int height);
	int find(int i);

	RegionProposalConfig config_;
	int scale_ = 2;
	ExtremalRegionExtractor extractor_;
	std::vector<std::uint8_t> mask_;
	int maskStride_ = 0, maskWidth_ = 0, maskHeight_ = 0;
	std::vector<std::uint8_t> busy_; /* per block: its grey levels span min_block_contrast */
	std::vector<ExtremalRegion> letters_;
	std::vector<Letter> boxes_;
	std::vector<int> byLeft_, parent_;
	std::vector<Proposal> groups_, proposals_;
	std::size_t letterCount_ = 0, proposalCount_ = 0;
	RegionProposalStats stats_;
};

} /* namespace wayword::textspot */
