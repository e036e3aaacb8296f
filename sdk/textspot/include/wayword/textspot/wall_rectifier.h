#pragma once

#include <array>
#include <cstdint>
#include <numeric>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "wayword/core/status.h"
#include "wayword/geometry/surface_priors.h"
#include "wayword/geometry/word_point.h"
#include "wayword/textspot/text_line.h"
#include "wayword/textspot/text_vanishing.h"
#include "wayword/textspot/word_proposals.h"

namespace wayword::textspot {

struct RectifierConfig {
	int height = 36;       /* px: the first frontal crop's height, where the text line is found */
	int max_width = 480;   /* px */
	float max_aspect = 16; /* wider footprints (a window spilling far along a grazing wall) are not rectified */
	/*
	 * The window is widened by grow x its height on each side (and by grow_vertical x
	 * its height above and below) before it is cast onto the wall: windows often frame
	 * part of a word, and the decoder's search finds the word inside the frontal crop.
	 */
	float grow = 0.6f;
	float grow_vertical = 0.15f;
	/*
	 * The wall's plane is fitted to the depth readings of the widened window grown by
	 * plane_support x its height above and below, with readings spread over at most
	 * plane_max_relative_spread of their depth (a grazing wall's depth varies a lot).
	 */
	float plane_support = 1.0f;
	float plane_max_relative_spread = 0.25f;
	/*
	 * Depth pixels looked at per plane fit at most (WordPointConfig::max_visits): a
	 * near word's support region holds up to ten thousand, and a grid of 4096 fits the
	 * same plane (the main job's landmark error unchanged; 1024 made it 0.044 m
	 * against 0.035: the plane's tilt moves the word's quad).
	 */
	int plane_max_visits = 4096;
	/*
	 * The text line found in the frontal crop (TextLineFinder) is brought level and to
	 * text_fraction of the crop's height, as the decoder's models are rendered: windows
	 * often frame a sign's border or the wall around its word.
	 */
	bool frame_text_line = true;
	float text_fraction = 0.75f;
	/*
	 * px: the framed crop's height, the junction decoder's own 30 px (0: `height`; at
	 * most `height`, the crop buffer's). The first crop stays `height` tall: its rows
	 * are where the line is found, and a rolled
	 * phone's loose window holds its text in few of them. The framed crop is what the
	 * decoder reads; sampled from the image at the decoder's height it is not resampled
	 * a second time, which read 1.6 % more words on four walks at the same precision,
	 * with 2.5 % fewer instructions (docs/RESULTS.md).
	 */
	int framed_height = 30;
	/*
	 * The framed crop keeps text_margin x the line's height beyond its first and last
	 * ink (the decoder's search needs the columns beside a word: ink there means a
	 * longer word), not the whole widened window: the wall the widening took in is
	 * neither resampled nor searched. On five walks 1.5 read as many words as the
	 * whole width (643 against 642 with a head-on wall; 663 against 666 with walls
	 * turned 77 degrees) at precision 0.994 against 0.991, with about a tenth less
	 * decoding; 1.0 lost 26 words. Negative: the whole width.
	 */
	float text_margin = 1.5f;
	geometry::SurfacePriorConfig priors; /* the scene priors kept for region proposals */
	/*
	 * Walls assumed where the depth frame shows none (beyond its range, past its angle
	 * of incidence, outside its field of view): vertical against gravity, turned this
	 * many degrees from facing the camera (0: head-on; positive: the wall's right end
	 * further away). Each is tried and the best-read kept. Empty: such windows are
	 * decoded as they are.
	 */
	std::vector<float> assumed_walls;
	/*
	 * Turned walls are tried only on the side the text's own taper shows (its far end
	 * smaller: TextVanishingFinder): where a word's rows meet at least
	 * text_side_min_deg off head-on, the walls turned that way (and head-on); where
	 * they meet nearer head-on, or the window holds too little ink to tell, head-on
	 * walls only. The taper tells the side reliably but not how far the wall is
	 * turned (between 65 and 80 degrees a word's ends differ by a pixel or two), so
	 * the list's angles are kept. Off: every wall is tried on every window.
	 */
	bool assumed_walls_on_text_side = true;
	float text_side_min_deg = 15.0f;
};

/* The side a window's text shows its wall turned to (WallRectifier::textSide): the turns of the assumed walls worth trying. */
enum class WallSide : std::uint8_t {
	kAny,      /* every assumed wall */
	kHeadOn,   /* those within text_side_min_deg of head-on */
	kPositive, /* those turned positive (the wall's right end further away), and head-on */
	kNegative, /* those turned negative, and head-on */
};

/* Why a window found no wall under it (WallRectifier::rectify), most hopeless first. */
enum class RectifyMiss : std::uint8_t {
	kNoDepthFrame, /* none registered with this frame */
	kNoDepth,      /* too few readings under the window: beyond range, past the grazing limit, outside the depth camera's view */
	kDepthEdge,    /* readings spread too much (a depth discontinuity, or a wall too grazing for the spread allowed) */
	kBadQuad,      /* the window's ray misses the surface fitted */
	kNoPlane,      /* readings that span no plane (a strip or a blob), or a plane past 80 degrees of incidence */
	kNoFit,        /* a plane, but the window's footprint on it is too wide or not upright (a floor, a ceiling) */
	kCount
};
constexpr int kRectifyMisses = static_cast<int>(RectifyMiss::kCount);
const char *rectifyMissName(RectifyMiss miss);

/* "0" or "0,60,-60" (degrees, each within -80..80) into `turns`; "" or "none" clears them. Errors name the item. */
Status parseAssumedWalls(const std::string &list, std::vector<float> &turns);

/*
 * WallRectifier: warps a word window to a frontal view of the wall it lies on, as the
 * first paper's scene priors suggest. The wall under the window comes from the
 * registered depth frame (geometry::WordPointEstimator's plane fit); the window's
 * corners are cast onto it, and the footprint's bounding rectangle in the wall's own
 * axes (vertical: gravity's up, setDown, projected onto the wall; horizontal: the
 * way that runs right in the image) is resampled by one
 * homography. A sign seen at 60 degrees then reads like one seen head-on: no
 * foreshortening, no perspective taper. The frontal crop is then framed on the line
 * of text in it (TextLineFinder): a second homography from the image makes the line
 * level and three quarters of the crop's height, whatever border or wall the window
 * took in and however the phone was rolled. Where no wall is found (no depth, an
 * edge, a strip of readings) the window is used as it is.
 *
 * It also keeps the frame's scene priors (geometry::SurfacePriors: where the depth
 * camera sees vertical surfaces) for the region proposals.
 *
 * Memory: the estimator's and line finder's scratch, the priors' grid and one crop
 * buffer, allocated in the constructor; rectify() and surfaces() allocate nothing. Thread contract: thread-bound (the spotter thread).
 * Ownership: owns its estimator, line finder and buffer; the depth frame is borrowed per frame
 * (setDepth) and must outlive the spot() that uses it.
 */
class WallRectifier
{
public:
	WallRectifier(const geometry::PinholeCamera &rgb, const geometry::PinholeCamera &depth, const Eigen::Isometry3d &T_rgb_depth,
		      const geometry::WordPointConfig &points = {}, const RectifierConfig &config = {});

	/* The depth frame registered with the next frame spotted (pixels null: none). */
	void setDepth(const geometry::DepthImageView &depth)
	{
		depth_ = depth;
		surfacesStale_ = true;
	}
	/* Gravity's direction in the RGB camera frame for the next frame (from the VIO); default: the image's down. */
	void setDown(const Eigen::Vector3d &down_rgb)
	{
		down_ = down_rgb;
		surfacesStale_ = true;
	}
	/* The scene priors of the depth frame set (vertical surfaces, depth), computed on first use. */
	const geometry::SurfacePriors &surfaces();
	/* How far the horizon is rotated in the image (radians, clockwise positive), from the down direction. */
	float roll() const;
	/* `out` becomes a view of the frontal crop; false when the window has no wall under it. */
	bool rectify(const cv::Mat &gray, const Proposal &window, cv::Mat &out);
	/* How many walls are assumed where the depth frame shows none (RectifierConfig::assumed_walls). */
	int assumedWalls() const { return static_cast<int>(config_.assumed_walls.size()); }
	/* The frontal crop of the window on assumed wall k (gravity-vertical); false when the window does not fit on it. */
	bool rectifyAssumed(const cv::Mat &gray, const Proposal &window, int k, cv::Mat &out);
	/*
	 * The turn (radians, as RectifierConfig::assumed_walls) of the gravity-vertical
	 * wall whose vanishing point the rows of the window's text meet at, searched
	 * every 10 degrees up to 80 either way and interpolated; false when the window
	 * holds too little ink to tell. Its sign is reliable past 15 degrees; its size is
	 * coarse (within about 15 degrees at grazing angles).
	 */
	bool turnFromText(const cv::Mat &gray, const Proposal &window, double &turn);
	/*
	 * Which way the window's text shows its wall turned, for assumedWallOnSide():
	 * kAny where the choice is off or the assumed walls do not turn both ways;
	 * kHeadOn where the text shows no side (too little ink, or its rows meet within
	 * text_side_min_deg of head-on).
	 */
	WallSide textSide(const cv::Mat &gray, const Proposal &window);
	/* Whether assumed wall k is to be tried for a window whose text shows `side`; counts the walls passed over. */
	bool assumedWallOnSide(int k, WallSide side);
	/*
	 * perCrop(crop) for the window's frontal crop on each assumed wall on the side its
	 * text shows (textSide, assumedWallOnSide) that it fits on (rectifyAssumed), as the
	 * spotter and the trainer read a window the depth frame shows no wall under. Each
	 * crop is valid until the next; returns how many there were.
	 */
	template <typename PerCrop>
	int forEachAssumedCrop(const cv::Mat &gray, const Proposal &window, PerCrop perCrop)
	{
		return forEachAssumedCrop(gray, window, textSide(gray, window), perCrop);
	}
	/* The same, for a window whose textSide() the caller has asked already. */
	template <typename PerCrop>
	int forEachAssumedCrop(const cv::Mat &gray, const Proposal &window, WallSide side, PerCrop perCrop)
	{
		int crops = 0;
		for (int k = 0; k < assumedWalls(); ++k) {
			cv::Mat crop;
			if (assumedWallOnSide(k, side) && rectifyAssumed(gray, window, k, crop)) {
				++crops;
				perCrop(crop);
			}
		}
		return crops;
	}

	/* A point of the last frontal crop (pixels) in the image it came from. */
	void toImage(float x, float y, float &u, float &v) const;
	/*
	 * Columns [from, to) of the last frontal crop (fractions of its width), over the
	 * text's three quarters of its height (as the framing leaves it and the models
	 * are rendered), as a quad in the image: u0 v0 .. u3 v3, top-left first, clockwise.
	 */
	std::array<float, 8> textQuadInImage(const cv::Mat &crop, float from, float to) const;

	std::uint64_t rectified() const { return rectified_; }
	std::uint64_t unrectified() const { return std::accumulate(misses_.begin(), misses_.end(), std::uint64_t{0}); }
	/* Windows without a wall, by reason (their sum is unrectified()); and the last window's reason. */
	std::uint64_t unrectified(RectifyMiss why) const { return misses_[static_cast<std::size_t>(why)]; }
	RectifyMiss lastMiss() const { return lastMiss_; }
	std::uint64_t assumed() const { return assumed_; } /* crops made on assumed walls */
	std::uint64_t sided() const { return sided_; }         /* windows whose text showed the side its wall turns to */
	std::uint64_t offSide() const { return offSide_; }     /* assumed walls passed over as not on the side the text showed */
	std::uint64_t framed() const { return framed_; } /* rectified crops whose text line was framed */
	/* The last rectified crop was looked at for a text line and held none (framing on). */
	bool lastWithoutLine() const { return lastWithoutLine_; }

private:
	/* The window's widened corners cast onto the plane n.x = n.point (camera frame), warped to a frontal crop and framed. */
	bool warpOnto(const cv::Mat &gray, const Proposal &window, const Eigen::Vector3d &n, const Eigen::Vector3d &point, cv::Mat &out);
	/* Resamples `gray` through `map` (out pixel -> image pixel) into `out`. */
	void sample(const cv::Mat &gray, const cv::Matx33d &map, cv::Mat &out) const;

	geometry::PinholeCamera rgb_;
	geometry::WordPointEstimator points_;
	RectifierConfig config_;
	TextLineFinder lines_;
	geometry::DepthImageView depth_;
	geometry::SurfacePriors surfaces_;
	Eigen::Vector3d down_ = Eigen::Vector3d(0, 1, 0);
	bool surfacesStale_ = true;
	cv::Mat buffer_;
	cv::Matx33d toImage_ = cv::Matx33d::eye(); /* the last crop's homography, crop -> image */
	std::uint64_t rectified_ = 0, framed_ = 0, assumed_ = 0, sided_ = 0, offSide_ = 0;
	bool turnedBothWays_ = false; /* the assumed walls include turns of both signs */
	TextVanishingFinder vanishing_;
	std::vector<VanishingPoint> candidates_; /* the walls searched for the text's taper, sized in the constructor */
	/* The ray through the window's centre, and the horizontal direction from it back to the camera; false: looking straight up or down. */
	bool facingOf(const Proposal &window, Eigen::Vector3d &ray, Eigen::Vector3d &facing) const;
	std::array<std::uint64_t, kRectifyMisses> misses_{};
	RectifyMiss lastMiss_ = RectifyMiss::kNoDepthFrame;
	/* Counts a window without a wall; returns false for rectify() to return. */
	bool miss(RectifyMiss why);
	bool lastWithoutLine_ = false;
};

} /* namespace wayword::textspot */
