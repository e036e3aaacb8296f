#include "wayword/hal/sim/camera_model.h"

#include <cmath>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace wayword::hal::sim {

DistortedCamera::DistortedCamera(const RgbSpec &spec) : spec_(spec)
{
	const cv::Matx33d K(spec.fx, 0, spec.cx, 0, spec.fy, spec.cy, 0, 0, 1);
	const cv::Mat distortion(1, 5, CV_64F, const_cast<double *>(spec.distortion.data()));

	/* Undistorted position of every image pixel, in normalised coordinates. */
	std::vector<cv::Point2f> pixels;
	pixels.reserve(static_cast<std::size_t>(spec.width) * static_cast<std::size_t>(spec.height));
	for (int v = 0; v < spec.height; ++v)
		for (int u = 0; u < spec.width; ++u)
			pixels.emplace_back(static_cast<float>(u), static_cast<float>(v)); /* OpenCV: pixel centres at integers */
	std::vector<cv::Point2f> normalised;
	cv::undistortPoints(pixels, normalised, K, distortion, cv::noArray(), cv::noArray(),
			    cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 40, 1e-9));

	float minX = 1e9f, maxX = -1e9f, minY = 1e9f, maxY = -1e9f;
	for (const cv::Point2f &p : normalised) {
		minX = std::min(minX, p.x);
		maxX = std::max(maxX, p.x);
		minY = std::min(minY, p.y);
		maxY = std::max(maxY, p.y);
	}
	/* Canvas: same focal length, just big enough (plus a 2-pixel rim for bilinear reads). */
	canvas_.fx = spec.fx;
	canvas_.fy = spec.fy;
	canvas_.cx = -static_cast<double>(minX) * spec.fx + 2.0;
	canvas_.cy = -static_cast<double>(minY) * spec.fy + 2.0;
	canvas_.width = static_cast<int>(std::ceil(static_cast<double>(maxX - minX) * spec.fx)) + 5;
	canvas_.height = static_cast<int>(std::ceil(static_cast<double>(maxY - minY) * spec.fy)) + 5;

	mapX_.create(spec.height, spec.width, CV_32FC1);
	mapY_.create(spec.height, spec.width, CV_32FC1);
	for (int v = 0; v < spec.height; ++v)
		for (int u = 0; u < spec.width; ++u) {
			const cv::Point2f &p = normalised[static_cast<std::size_t>(v * spec.width + u)];
			mapX_.at<float>(v, u) = static_cast<float>(static_cast<double>(p.x) * canvas_.fx + canvas_.cx);
			mapY_.at<float>(v, u) = static_cast<float>(static_cast<double>(p.y) * canvas_.fy + canvas_.cy);
		}
	cv::convertMaps(mapX_, mapY_, mapFast_, mapFrac_, CV_16SC2);
}

bool DistortedCamera::project(const Eigen::Vector3d &X, Eigen::Vector2d &pixel) const
{
	if (X.z() <= 1e-6)
		return false;
	const double x = X.x() / X.z(), y = X.y() / X.z();
	const double r2 = x * x + y * y;
	const auto &k = spec_.distortion;
	const double radial = 1 + k[0] * r2 + k[1] * r2 * r2 + k[4] * r2 * r2 * r2;
	const double xd = x * radial + 2 * k[2] * x * y + k[3] * (r2 + 2 * x * x);
	const double yd = y * radial + k[2] * (r2 + 2 * y * y) + 2 * k[3] * x * y;
	/* OpenCV's convention, as everywhere in Wayword: pixel (0, 0)'s centre is at (0, 0). */
	pixel = {spec_.fx * xd + spec_.cx, spec_.fy * yd + spec_.cy};
	return true;
}

void DistortedCamera::warp(const cv::Mat &canvasImage, cv::Mat &image, int interpolation) const
{
	if (interpolation == cv::INTER_LINEAR)
		cv::remap(canvasImage, image, mapFast_, mapFrac_, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
	else
		cv::remap(canvasImage, image, mapX_, mapY_, interpolation, cv::BORDER_REPLICATE);
}

cv::Point2f DistortedCamera::canvasPixel(int u, int v) const
{
	return {mapX_.at<float>(v, u), mapY_.at<float>(v, u)};
}

} /* namespace wayword::hal::sim */
