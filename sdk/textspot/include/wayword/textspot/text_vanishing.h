#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <opencv2/core.hpp>

namespace wayword::textspot {

/* A vanishing point in homogeneous pixel coordinates (z = 0: at infinity, in the direction x, y). */
struct VanishingPoint {
	double x = 1.0, y = 0.0, z = 0.0;
};

/*
 * TextVanishingFinder: which of several candidate vanishing points the lines of a
 * word converge to, read from the image alone. A word on a wall seen at a grazing
 * angle, where the depth camera returns nothing, is a trapezoid: its top and bottom
 * edges meet at the vanishing point of the wall's horizontal direction. The region
 * is Otsu-binarised (as TextLineFinder does) and each ink transition along a row is
 * carried along the line through it and the candidate to the region's middle
 * column. The region is cut into strips a letter or two wide; each strip's band of
 * text (its transitions' 10th to 90th percentile) lands on the middle column. For
 * the text's own vanishing point every strip's band lands in the same place; the
 * candidate whose bands stray least from each other, against the band's height,
 * wins. (Gathering all transitions into the tightest profile instead favours a
 * candidate that squeezes the far letters together: it was off by up to 20 degrees.)
 *
 * The caller builds the candidates from geometry (gravity-vertical walls turned
 * about the vertical, WallRectifier); this class knows nothing of cameras.
 *
 * Memory: buffers for regions of up to max_width x max_height, allocated in the
 * constructor; find() allocates nothing. Thread contract: thread-bound.
 * Ownership: owns its buffers; borrows the image and candidates for the call.
 */
class TextVanishingFinder
{
public:
	TextVanishingFinder(int max_width, int max_height);

	/*
	 * The index of the best candidate for the text in `region` of `gray`, with
	 * `position` its interpolated place between neighbouring candidates (the index
	 * plus -0.5..0.5, from a parabola through the spread of its neighbours: the
	 * candidates are expected in order). -1 when the image is not 8-bit grey, the
	 * region is not wholly inside it or exceeds the buffers, it holds too little ink,
	 * or no candidate lies off it (a text line never crosses its own vanishing
	 * point): candidates whose vanishing point lies between the region's left and
	 * right edges are skipped, and so are any past the first kMaxCandidates.
	 */
	int find(const cv::Mat &gray, const cv::Rect &region, std::span<const VanishingPoint> candidates, float &position);

	/* How far each candidate's strips stray at the last find() (-1: skipped); as many as it was given, at most kMaxCandidates. */
	std::span<const float> spread() const { return {spread_.data(), lastCount_}; }

	static constexpr std::size_t kMaxCandidates = 64;
	static constexpr std::size_t kMaxStrips = 8;

private:
	int maxWidth_, maxHeight_;
	cv::Mat binary_;
	std::vector<std::int16_t> xs_, ys_; /* the transitions of the current region, relative to it */
	std::vector<float> profile_; /* a profile of the middle column per strip */
	std::vector<float> spread_;
	std::vector<float> offset_, scale_; /* per column of the region: where its rows land on the middle column */
	std::size_t lastCount_ = 0;
};

} /* namespace wayword::textspot */
