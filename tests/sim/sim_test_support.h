#pragma once

// Helpers shared by the simulator tests: an independent ray caster (brute force over
// every surface, no rasterization) to check rendered geometry against.

#include <limits>

#include <Eigen/Geometry>

#include "wayword/hal/sim/sim_source.h"

namespace wayword::hal::sim::test {

/* Distance along `direction` (unit, world) to the nearest surface hit, or +inf; `id` its surface. */
inline double castRay(const World &world, const Eigen::Vector3d &origin, const Eigen::Vector3d &direction,
		      std::uint16_t &id)
{
	double best = std::numeric_limits<double>::infinity();
	id = 0;
	for (const Surface &s : world.surfaces()) {
		const Eigen::Vector3d n = s.normal();
		const double denom = n.dot(direction);
		if (denom >= -1e-12)
			continue; /* parallel or seen from behind */
		const double t = n.dot(s.origin - origin) / denom;
		if (t <= 0.0 || t >= best)
			continue;
		const Eigen::Vector3d hit = origin + t * direction - s.origin;
		const double a = hit.dot(s.right), b = hit.dot(s.down);
		if (a < 0.0 || a > s.width || b < 0.0 || b > s.height)
			continue;
		best = t;
		id = s.id;
	}
	return best;
}

inline SimOptions shortSession(double duration, bool ideal, std::uint64_t seed = 1)
{
	SimOptions options;
	options.duration = duration;
	options.ideal = ideal;
	options.seed = seed;
	return options;
}

} /* namespace wayword::hal::sim::test */
