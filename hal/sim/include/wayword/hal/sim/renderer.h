#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "wayword/hal/sim/world.h"

namespace wayword::hal::sim {

/* An ideal pinhole camera (no distortion): what the rasterizer draws. */
struct PinholeCamera {
	int width = 0;
	int height = 0;
	double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;
};

/*
 * Render output, allocated once by the caller at the camera's size: colour
 * (CV_8UC3, may be left empty for depth-only renders), inverse z-depth (CV_32FC1,
 * 1/m; 0 where nothing was hit) and the id of the surface seen (CV_16UC1; 0 none).
 */
struct RenderTarget {
	cv::Mat colour;
	cv::Mat inverse_depth;
	cv::Mat surface_id;

	static RenderTarget allocate(const PinholeCamera &camera, bool with_colour);
};

/*
 * Renderer: draws a World into a pinhole camera by rasterizing its rectangles with
 * a z-buffer. Each rectangle maps image pixels to its own texture coordinates by a
 * homography whose third coordinate is 1/z, so the per-pixel work is three adds, a
 * reciprocal, a depth test and, for visible pixels only, one bilinear look-up in the
 * mip level that matches the pixel's footprint. Surfaces are drawn near to far, so
 * hidden pixels mostly stop at the depth test.
 *
 * Thread contract: render() is const and keeps per-call state on the stack: one
 * Renderer may serve several threads, each with its own target.
 */
class Renderer
{
public:
	explicit Renderer(const World &world) : world_(world) {}

	/* T_world_camera: the optical frame (x right, y down, z forward) in the world. */
	void render(const Eigen::Isometry3d &T_world_camera, const PinholeCamera &camera, RenderTarget &target) const;

private:
	const World &world_;
};

} /* namespace wayword::hal::sim */
