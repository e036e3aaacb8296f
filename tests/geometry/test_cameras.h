// The Tango-like camera pair the geometry tests share: a 720p RGB camera with mild
// radial distortion and a 360 x 180 depth camera 3 cm to its left.
#pragma once

#include <Eigen/Geometry>

#include "wayword/geometry/pinhole_camera.h"

namespace wayword::geometry::test_cameras {

inline PinholeCamera rgbCamera()
{
	PinholeCamera c;
	c.width = 1280, c.height = 720, c.fx = c.fy = 1040, c.cx = 639.5, c.cy = 359.5;
	c.distortion = {0.04, -0.02, 0, 0, 0};
	return c;
}

inline PinholeCamera depthCamera()
{
	PinholeCamera c;
	c.width = 360, c.height = 180, c.fx = c.fy = 290, c.cx = 179.5, c.cy = 89.5;
	return c;
}

/* The depth camera 3 cm to the left of the RGB camera. */
inline Eigen::Isometry3d rgbFromDepth()
{
	Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
	T.translation() = Eigen::Vector3d(0.03, 0.0, 0.0);
	return T;
}

} /* namespace wayword::geometry::test_cameras */
