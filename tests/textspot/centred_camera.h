#pragma once

// The pinhole camera the textspot tests set up by hand: square pixels, the principal
// point at the image centre, no distortion.

#include "wayword/geometry/pinhole_camera.h"

namespace wayword::test {

inline geometry::PinholeCamera centredCamera(int width, int height, double f)
{
	geometry::PinholeCamera c;
	c.width = width, c.height = height, c.fx = c.fy = f, c.cx = 0.5 * (width - 1), c.cy = 0.5 * (height - 1);
	return c;
}

} /* namespace wayword::test */
