#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "wayword/hal/sim/renderer.h"
#include "wayword/hal/sim/scene.h"

namespace wayword::hal::sim {

/*
 * DistortedCamera: the RGB camera's pinhole + radial/tangential distortion model
 * (OpenCV's k1 k2 p1 p2 k3), and how the simulator produces its images: the world
 * is rendered into an undistorted canvas large enough to hold every ray the
 * distorted image sees, then warped with a map computed once.
 *
 * project() applies the same model, so ground-truth quads land exactly where the
 * rendered pixels are.
 *
 * Thread contract: immutable after construction.
 */
class DistortedCamera
{
public:
	explicit DistortedCamera(const RgbSpec &spec);

	/* Camera-frame point to distorted pixel; false behind the camera. */
	bool project(const Eigen::Vector3d &X_camera, Eigen::Vector2d &pixel) const;

	/* The undistorted canvas the renderer draws into. */
	const PinholeCamera &canvas() const { return canvas_; }

	/* Distorted image (width x height) from a rendered canvas. */
	void warp(const cv::Mat &canvasImage, cv::Mat &image, int interpolation) const;

	/* Canvas pixel seen at a distorted image pixel. */
	cv::Point2f canvasPixel(int u, int v) const;

	int width() const { return spec_.width; }
	int height() const { return spec_.height; }

private:
	RgbSpec spec_;
	PinholeCamera canvas_;
	cv::Mat mapX_, mapY_;   /* float maps, exact */
	cv::Mat mapFast_, mapFrac_; /* fixed-point maps for remap */
};

} /* namespace wayword::hal::sim */
