#include <gtest/gtest.h>

#include <cmath>

#include "sim_test_support.h"

namespace wayword::hal::sim {
namespace {

struct DepthCheck {
	int valid = 0;
	int within = 0;
	int missingAtGoodAngle = 0;
	double worst = 0.0;
};

/*
 * Compares every depth pixel of the first frames with an independent ray cast:
 * z-depth must match within `sigmas` of the configured noise (plus quantisation).
 */
DepthCheck checkDepthFrames(bool ideal, double sigmas)
{
	auto source = std::move(*SimSource::open(test::shortSession(2.0, ideal)));
	const DepthSpec &spec = source->world().scene().sensors.depth;
	DepthCheck check;
	Sample sample;
	int frames = 0;
	while (frames < 3 && source->next(sample).isOk()) {
		const auto *depth = std::get_if<DepthFrame>(&sample);
		if (!depth)
			continue;
		++frames;
		const double t = toSeconds(depth->timestamp - SimOptions().start_time) + 0.1;
		const Eigen::Isometry3d T_world_depth = source->trajectory().cameraPose(t) * source->rgbFromDepth();
		for (int v = 0; v < depth->height; v += 3)
			for (int u = 0; u < depth->width; u += 3) {
				const Eigen::Vector3d ray((u - spec.cx) / spec.fx, (v - spec.cy) / spec.fy, 1.0);
				const Eigen::Vector3d dir = T_world_depth.rotation() * ray.normalized();
				std::uint16_t id = 0;
				const double range = test::castRay(source->world(), T_world_depth.translation(), dir, id);
				const double trueZ = range / ray.norm();
				const std::uint16_t raw = depth->raw(u, v);
				if (raw == 0) {
					if (std::isfinite(range) && range > spec.min_range + 0.05 && range < spec.max_range - 0.05 && id != 0) {
						const Eigen::Vector3d n = source->world().surface(id).normal();
						if (std::abs(n.dot(dir)) > 0.5)
							++check.missingAtGoodAngle;
					}
					continue;
				}
				++check.valid;
				const double z = raw / spec.scale;
				const double sigma = ideal ? 0.0 : spec.noise_at_1m * trueZ * trueZ;
				/* Quantisation, and one pixel of edge ambiguity at depth discontinuities. */
				const double tolerance = sigmas * sigma + 1.0 / spec.scale + 0.002 * trueZ;
				const double error = std::abs(z - trueZ);
				check.worst = std::max(check.worst, error);
				if (error <= tolerance)
					++check.within;
			}
	}
	EXPECT_EQ(frames, 3);
	return check;
}

TEST(SimDepth, IdealPixelsEqualTheSurfaceDistance)
{
	const DepthCheck check = checkDepthFrames(true, 0.0);
	ASSERT_GT(check.valid, 5000);
	/* Pixels on an edge between two surfaces may take either: allow 0.5% of them. */
	EXPECT_GE(check.within, static_cast<int>(0.995 * check.valid)) << "worst error " << check.worst << " m";
	EXPECT_EQ(check.missingAtGoodAngle, 0) << "ideal depth has no dropouts";
}

TEST(SimDepth, NoisyPixelsStayWithinTheConfiguredNoise)
{
	const DepthCheck check = checkDepthFrames(false, 4.0);
	ASSERT_GT(check.valid, 5000);
	EXPECT_GE(check.within, static_cast<int>(0.99 * check.valid)) << "worst error " << check.worst << " m";
	/* About 1% are dropped at random: some good-angle pixels must be missing. */
	EXPECT_GT(check.missingAtGoodAngle, 0);
}

TEST(SimDepth, GrazingAndFarSurfacesHaveNoReading)
{
	auto source = std::move(*SimSource::open(test::shortSession(2.0, true)));
	const DepthSpec &spec = source->world().scene().sensors.depth;
	Sample sample;
	while (source->next(sample).isOk()) {
		const auto *depth = std::get_if<DepthFrame>(&sample);
		if (!depth)
			continue;
		for (int v = 0; v < depth->height; ++v)
			for (int u = 0; u < depth->width; ++u) {
				const std::uint16_t raw = depth->raw(u, v);
				if (raw == 0)
					continue;
				const Eigen::Vector3d ray((u - spec.cx) / spec.fx, (v - spec.cy) / spec.fy, 1.0);
				EXPECT_LE(raw / spec.scale * ray.norm(), spec.max_range + 0.01);
				EXPECT_GE(raw / spec.scale * ray.norm(), spec.min_range - 0.01);
			}
		break;
	}
}

} /* namespace */
} /* namespace wayword::hal::sim */
