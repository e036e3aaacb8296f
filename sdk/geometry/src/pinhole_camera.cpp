#include "wayword/geometry/pinhole_camera.h"

namespace wayword::geometry {

Eigen::Vector2d PinholeCamera::distortNormalized(const Eigen::Vector2d &n) const
{
	const double k1 = distortion[0], k2 = distortion[1], p1 = distortion[2], p2 = distortion[3], k3 = distortion[4];
	const double x = n.x(), y = n.y();
	const double r2 = x * x + y * y;
	const double radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
	const double xd = x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x);
	const double yd = y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y;
	return {fx * xd + cx, fy * yd + cy};
}

Eigen::Vector2d PinholeCamera::project(const Eigen::Vector3d &p) const
{
	return distortNormalized({p.x() / p.z(), p.y() / p.z()});
}

Eigen::Vector2d PinholeCamera::undistortPixel(const Eigen::Vector2d &pixel) const
{
	const double k1 = distortion[0], k2 = distortion[1], p1 = distortion[2], p2 = distortion[3], k3 = distortion[4];
	const double xd = (pixel.x() - cx) / fx, yd = (pixel.y() - cy) / fy;
	double x = xd, y = yd;
	/* The distortion of a phone lens is mild: twenty iterations reach 1e-10 px. */
	for (int i = 0; i < 20; ++i) {
		const double r2 = x * x + y * y;
		const double radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
		const double dx = 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x);
		const double dy = p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y;
		x = (xd - dx) / radial;
		y = (yd - dy) / radial;
	}
	return {x, y};
}

} /* namespace wayword::geometry */
