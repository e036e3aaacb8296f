#pragma once

// Where in the RGB image the scene is a vertical surface, and how far: the first
// paper's scene priors for text (signs hang on walls, at a plausible physical size),
// from one registered depth frame. Text search uses it to look only where text can be
// and to turn a region's height in pixels into metres.

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "wayword/geometry/pinhole_camera.h"
#include "wayword/geometry/word_point.h"

namespace wayword::geometry {

struct SurfacePriorConfig {
	int cell = 8;             /* RGB pixels per side of a prior cell */
	/*
	 * Depth pixels per side of the tiles a plane is fitted to. Range noise grows with
	 * the square of the range (3-4 cm at 3 m on a Tango-like sensor) while neighbouring
	 * readings there lie 1 cm apart: a normal from neighbours alone is noise.
	 */
	int tile = 12;
	int min_readings = 40;    /* per tile, else no plane */
	double max_residual = 0.04; /* RMS of the fit in inverse depth, per inverse depth: more is an edge or clutter */
	double max_tilt_deg = 20; /* a surface whose normal is within this of horizontal is vertical */
	double min_depth = 0.3, max_depth = 8.0; /* m */
};

/* One cell of the prior map. */
struct SurfaceCell {
	enum class State : std::uint8_t { kUnknown, kVertical, kOther };
	State state = State::kUnknown;
	float depth = 0.0f; /* m: the nearest reading that landed in the cell (0: none) */
};

struct SurfacePriorStats {
	int normals = 0;        /* tiles with a plane */
	int cells_vertical = 0; /* cells on a vertical surface */
	int cells_other = 0;    /* cells on a floor, ceiling or slanted surface */
};

/*
 * SurfacePriors: a coarse map over the RGB image (cells of `cell` px) of what the
 * depth camera sees there: a vertical surface, another surface, or nothing, and the
 * nearest depth. The depth frame is cut into tiles and a plane fitted to each by
 * least squares on inverse depth (a plane is linear in it: 1/z = a x + b y + c in
 * normalised coordinates, so the range noise stays in the dependent variable and
 * the normal (a, b, c) is not pulled along the rays); a tile that fits badly is an
 * edge or clutter and has none. The normal is compared with the direction of gravity
 * in the RGB camera frame (from the VIO, or the image's down when none is given) and
 * each reading of the tile is projected into the RGB image, voting for its cell.
 *
 * Memory: the cell grid is allocated in the constructor; update() allocates nothing.
 * Thread contract: thread-bound. Ownership: owns its grid; the depth frame is only
 * read during update().
 */
class SurfacePriors
{
public:
	SurfacePriors(const PinholeCamera &rgb, const PinholeCamera &depth, const Eigen::Isometry3d &T_rgb_depth,
		      const SurfacePriorConfig &config = {});

	/* down_rgb: gravity's direction in the RGB camera frame (need not be unit length). */
	void update(const DepthImageView &depth, const Eigen::Vector3d &down_rgb = Eigen::Vector3d(0, 1, 0));

	/* The cell under an RGB pixel (clamped to the image). */
	const SurfaceCell &at(float u, float v) const;
	int cols() const { return cols_; }
	int rows() const { return rows_; }
	int cell() const { return config_.cell; }
	const SurfaceCell &cell(int col, int row) const { return cells_[static_cast<std::size_t>(row * cols_ + col)]; }
	const SurfacePriorStats &lastStats() const { return stats_; }
	const PinholeCamera &rgb() const { return rgb_; }

private:
	PinholeCamera rgb_;
	PinholeCamera depth_;
	Eigen::Isometry3d T_rgb_depth_;
	SurfacePriorConfig config_;
	int cols_ = 0, rows_ = 0;
	std::vector<SurfaceCell> cells_;
	std::vector<std::int16_t> votes_; /* per cell: vertical minus other votes */
	SurfacePriorStats stats_;
};

} /* namespace wayword::geometry */
