#pragma once

// A pinhole camera with OpenCV's radial-tangential distortion (k1 k2 p1 p2 k3), the
// model of calibration.yaml. Pixels are (u, v) with the origin at the centre of the
// top-left pixel; normalised coordinates are (x, y) = (X / Z, Y / Z) in the
// camera's optical frame (x right, y down, z forward).

#include <array>

#include <Eigen/Core>

namespace wayword::geometry {

/*
 * PinholeCamera: projection and its inverse for one calibrated camera.
 *
 * Thread contract: a value type; const calls are safe from any thread.
 */
struct PinholeCamera {
	int width = 0;
	int height = 0;
	double fx = 0.0;
	double fy = 0.0;
	double cx = 0.0;
	double cy = 0.0;
	std::array<double, 5> distortion{}; /* k1 k2 p1 p2 k3 */

	/* Distorted pixel of normalised coordinates. */
	Eigen::Vector2d distortNormalized(const Eigen::Vector2d &normalized) const;
	/* Pixel of a point in the camera frame; the point must lie in front (z > 0). */
	Eigen::Vector2d project(const Eigen::Vector3d &point_camera) const;
	/* Normalised coordinates of a distorted pixel (fixed-point iteration, no allocation). */
	Eigen::Vector2d undistortPixel(const Eigen::Vector2d &pixel) const;
	bool inside(const Eigen::Vector2d &pixel) const
	{
		return pixel.x() >= -0.5 && pixel.y() >= -0.5 && pixel.x() < width - 0.5 && pixel.y() < height - 0.5;
	}
	bool valid() const { return width > 0 && height > 0 && fx > 0.0 && fy > 0.0; }
};

} /* namespace wayword::geometry */
