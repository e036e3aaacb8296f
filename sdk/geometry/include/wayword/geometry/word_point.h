#pragma once

// Where a word is in 3D: its quad in the RGB image, looked up in the registered
// depth frame. The first paper measures a text landmark by range (from the depth
// map) and bearing (the pixel at the word's centre); this does the same with the
// depth camera's own calibration, so depth pixels are mapped into the RGB image
// exactly rather than assumed aligned.

#include <cstddef>
#include <cstdint>
#include <memory>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "wayword/geometry/pinhole_camera.h"

namespace wayword::geometry {

/* A depth frame as raw units (metres = raw / scale, 0 = no reading), rows packed. */
struct DepthImageView {
	const std::uint16_t *pixels = nullptr;
	int width = 0;
	int height = 0;
	double scale = 1000.0;
};

struct WordPointConfig {
	int max_samples = 8192;        /* depth pixels gathered per word at most */
	/*
	 * Depth pixels looked at per word at most: a region with more is visited on a grid
	 * just coarse enough (every 2nd, 3rd, ... pixel of every 2nd, 3rd, ... row), so a
	 * plane fitted to a wide region costs what a small one does. 0: every pixel.
	 */
	int max_visits = 0;
	int min_samples = 6;           /* fewer readings inside the word: no depth */
	double inner_fraction = 0.7;   /* only the central part of the quad is sampled (edges bleed) */
	double min_depth = 0.3;        /* m: readings outside are ignored */
	double max_depth = 8.0;        /* m */
	double max_relative_spread = 0.08; /* median absolute deviation over depth: more is a depth edge */
	double min_inlier_fraction = 0.75; /* readings near the median: fewer is a depth edge */
	double pixel_sigma = 3.0;      /* px: uncertainty of the word centre in the image, at least */
	double centre_sigma_fraction = 0.1; /* and this share of the word's width (height) in the image, across (up) */
	double depth_sigma = 0.01;     /* m: constant part of the depth noise */
	double depth_sigma_per_m2 = 0.006; /* m per m^2: the z^2 part (structured light, calibration) */
};

/* A word's centre in the RGB camera frame with its covariance. */
struct WordPoint {
	Eigen::Vector3d point_camera = Eigen::Vector3d::Zero();
	Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero(); /* m^2, camera frame */
	Eigen::Vector3d normal_camera = Eigen::Vector3d::Zero(); /* the surface's normal, towards the camera; zero if not fitted */
	int samples = 0;
};

enum class WordPointOutcome : std::uint8_t {
	kOk,
	kNoDepth,   /* too few readings inside the word (beyond range, dropouts, no frame) */
	kDepthEdge, /* readings spread too much: the quad straddles a depth discontinuity */
	kBadQuad,   /* a quad that is not convex, or a ray that misses the surface */
};

const char *wordPointOutcomeName(WordPointOutcome outcome);

/*
 * WordPointEstimator: the 3D centre of a word quad from one depth frame.
 *
 * Depth pixels whose back-projections land inside the central part of the quad (in
 * the RGB image, through T_rgb_depth and both intrinsics) are gathered; readings
 * far from their median are dropped, a plane is fitted to the rest, and the ray
 * through the quad's perspective centre (the intersection of its diagonals) is cut
 * with that plane. The covariance is first order in the centre pixel's noise through
 * that cut (so at grazing angles it is long along the surface) and in the range noise.
 *
 * Thread contract: thread-bound (scratch buffers). Ownership: owns its scratch,
 * allocated in the constructor; estimate() never allocates.
 */
class WordPointEstimator
{
public:
	WordPointEstimator(const PinholeCamera &rgb, const PinholeCamera &depth, const Eigen::Isometry3d &T_rgb_depth,
			   const WordPointConfig &config = {});

	/* quad: u0 v0 .. u3 v3 (top-left, top-right, bottom-right, bottom-left), RGB pixels. */
	WordPointOutcome estimate(const float *quad, const DepthImageView &depth, WordPoint &out);

	const WordPointConfig &config() const { return config_; }

private:
	PinholeCamera rgb_;
	PinholeCamera depth_;
	Eigen::Isometry3d T_rgb_depth_;
	Eigen::Isometry3d T_depth_rgb_;
	WordPointConfig config_;
	std::unique_ptr<Eigen::Vector3d[]> points_;
	std::unique_ptr<double[]> scratch_;
};

} /* namespace wayword::geometry */
