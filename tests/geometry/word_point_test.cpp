#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <Eigen/Eigenvalues>

#include "allocation_counter.h"
#include "test_cameras.h"
#include "wayword/geometry/word_point.h"

using namespace wayword::geometry;
using namespace wayword::geometry::test_cameras;

namespace {

/* A depth frame of the plane n.p = d (depth frame coordinates), 1 mm units. */
std::vector<std::uint16_t> planeDepth(const Eigen::Vector3d &n, double d, const PinholeCamera &depth)
{
	std::vector<std::uint16_t> pixels(static_cast<std::size_t>(depth.width * depth.height), 0);
	for (int v = 0; v < depth.height; ++v)
		for (int u = 0; u < depth.width; ++u) {
			const Eigen::Vector3d ray((u - depth.cx) / depth.fx, (v - depth.cy) / depth.fy, 1.0);
			const double z = d / n.dot(ray);
			if (z > 0 && z < 10)
				pixels[static_cast<std::size_t>(v * depth.width + u)] = static_cast<std::uint16_t>(std::lround(z * 1000));
		}
	return pixels;
}

/* The quad of a 0.4 m x 0.1 m word centred at `centre` on a wall facing -z (RGB frame). */
std::array<float, 8> quadOf(const Eigen::Vector3d &centre, const Eigen::Vector3d &along, const PinholeCamera &rgb)
{
	const Eigen::Vector3d up(0, -1, 0);
	const Eigen::Vector3d corners[4] = {centre - 0.2 * along + 0.05 * up, centre + 0.2 * along + 0.05 * up,
					    centre + 0.2 * along - 0.05 * up, centre - 0.2 * along - 0.05 * up};
	std::array<float, 8> quad{};
	for (int i = 0; i < 4; ++i) {
		const Eigen::Vector2d p = rgb.project(corners[i]);
		quad[static_cast<std::size_t>(2 * i)] = static_cast<float>(p.x());
		quad[static_cast<std::size_t>(2 * i + 1)] = static_cast<float>(p.y());
	}
	return quad;
}

} /* namespace */

TEST(PinholeCamera, UndistortInvertsDistort)
{
	const PinholeCamera c = rgbCamera();
	for (const Eigen::Vector2d &n : {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.5, -0.3), Eigen::Vector2d(-0.6, 0.34)}) {
		const Eigen::Vector2d back = c.undistortPixel(c.distortNormalized(n));
		EXPECT_NEAR((back - n).norm(), 0.0, 1e-9);
	}
}

TEST(WordPoint, FrontalAndSlantedWalls)
{
	const PinholeCamera rgb = rgbCamera(), depth = depthCamera();
	WordPointEstimator estimator(rgb, depth, rgbFromDepth());
	/* A wall 2.5 m ahead, and one turned by 40 degrees. */
	for (const double angle : {0.0, 0.7}) {
		const Eigen::Vector3d normalRgb(std::sin(angle), 0.0, -std::cos(angle)); /* towards the camera */
		const Eigen::Vector3d centre(0.3, -0.1, 2.5);
		const double dRgb = normalRgb.dot(centre);
		/* The same plane in depth-camera coordinates: n.(R p + t) = d. */
		const Eigen::Isometry3d T = rgbFromDepth();
		const Eigen::Vector3d nDepth = T.rotation().transpose() * normalRgb;
		const std::vector<std::uint16_t> pixels = planeDepth(nDepth, dRgb - normalRgb.dot(T.translation()), depth);
		const Eigen::Vector3d along = Eigen::Vector3d(0, 1, 0).cross(normalRgb).normalized();
		const std::array<float, 8> quad = quadOf(centre, along, rgb);
		WordPoint point;
		wayword::test::AllocationScope scope;
		ASSERT_EQ(estimator.estimate(quad.data(), {pixels.data(), depth.width, depth.height, 1000.0}, point), WordPointOutcome::kOk);
		EXPECT_EQ(scope.allocations(), 0u);
		EXPECT_LT((point.point_camera - centre).norm(), 0.015) << "angle " << angle;
		EXPECT_GT(point.samples, 20);
		EXPECT_NEAR(std::abs(point.normal_camera.dot(normalRgb)), 1.0, 0.02);
		/* The covariance is longest along the ray (depth noise), a few cm at 2.5 m. */
		const double along_ray = centre.normalized().dot(point.covariance * centre.normalized());
		EXPECT_GT(along_ray, point.covariance(0, 0));
		EXPECT_LT(std::sqrt(along_ray), 0.1);
	}
}

/*
 * A near word's region holds a thousand depth pixels and more; with a visit budget
 * they are looked at on a coarser grid, and the wall found is the same.
 */
TEST(WordPoint, AVisitBudgetFindsTheSameWallFromFewerReadings)
{
	const PinholeCamera rgb = rgbCamera(), depth = depthCamera();
	WordPointConfig budget;
	budget.max_visits = 200;
	WordPointEstimator every(rgb, depth, rgbFromDepth()), coarse(rgb, depth, rgbFromDepth(), budget);
	const double angle = 0.9; /* 52 degrees of incidence */
	const Eigen::Vector3d normalRgb(std::sin(angle), 0.0, -std::cos(angle));
	const Eigen::Vector3d centre(0.1, 0.0, 1.0); /* near: a large region */
	const Eigen::Isometry3d T = rgbFromDepth();
	const std::vector<std::uint16_t> pixels =
		planeDepth(T.rotation().transpose() * normalRgb, normalRgb.dot(centre) - normalRgb.dot(T.translation()), depth);
	const std::array<float, 8> quad = quadOf(centre, Eigen::Vector3d(0, 1, 0).cross(normalRgb).normalized(), rgb);
	WordPoint all, some;
	ASSERT_EQ(every.estimate(quad.data(), {pixels.data(), depth.width, depth.height, 1000.0}, all), WordPointOutcome::kOk);
	ASSERT_EQ(coarse.estimate(quad.data(), {pixels.data(), depth.width, depth.height, 1000.0}, some), WordPointOutcome::kOk);
	EXPECT_GT(all.samples, 600) << "the region is large";
	EXPECT_LE(some.samples, 200);
	EXPECT_GT(some.samples, 30) << "the grid still covers the region";
	EXPECT_LT((some.point_camera - all.point_camera).norm(), 0.005);
	EXPECT_GT(some.normal_camera.dot(all.normal_camera), std::cos(1.0 * M_PI / 180.0));
}

/*
 * At a grazing angle a centre-pixel error slides the point along the wall: the
 * covariance must hold the displacement a shifted quad really causes (a model with
 * pixel noise across the ray only puts it at many sigmas, and gates re-readings out).
 */
TEST(WordPoint, CovarianceFollowsTheWallAtGrazingAngles)
{
	const PinholeCamera rgb = rgbCamera(), depth = depthCamera();
	WordPointEstimator estimator(rgb, depth, rgbFromDepth());
	const double angle = 1.2; /* 69 degrees of incidence */
	const Eigen::Vector3d normalRgb(std::sin(angle), 0.0, -std::cos(angle));
	const Eigen::Vector3d centre(0.2, -0.1, 2.5);
	const Eigen::Isometry3d T = rgbFromDepth();
	const std::vector<std::uint16_t> pixels =
		planeDepth(T.rotation().transpose() * normalRgb, normalRgb.dot(centre) - normalRgb.dot(T.translation()), depth);
	const Eigen::Vector3d along = Eigen::Vector3d(0, 1, 0).cross(normalRgb).normalized();
	std::array<float, 8> quad = quadOf(centre, along, rgb);
	WordPoint point, shifted;
	ASSERT_EQ(estimator.estimate(quad.data(), {pixels.data(), depth.width, depth.height, 1000.0}, point), WordPointOutcome::kOk);
	/* One sigma to the right: the centre's noise is the larger of pixel_sigma and a share of the word's width. */
	const double width = 0.5 * static_cast<double>(std::hypot(quad[2] - quad[0], quad[3] - quad[1]) + std::hypot(quad[4] - quad[6], quad[5] - quad[7]));
	const double shift = std::max(estimator.config().pixel_sigma, estimator.config().centre_sigma_fraction * width);
	for (int i = 0; i < 4; ++i)
		quad[static_cast<std::size_t>(2 * i)] += static_cast<float>(shift);
	ASSERT_EQ(estimator.estimate(quad.data(), {pixels.data(), depth.width, depth.height, 1000.0}, shifted), WordPointOutcome::kOk);
	const Eigen::Vector3d moved = shifted.point_camera - point.point_camera;
	EXPECT_LT(std::abs(moved.dot(normalRgb)), 0.2 * moved.norm()) << "the point slides along the wall";
	const double mahalanobis2 = moved.dot(point.covariance.ldlt().solve(moved));
	EXPECT_GT(mahalanobis2, 0.3);
	EXPECT_LT(mahalanobis2, 1.5) << "a one-sigma pixel shift is about one sigma of the point";
	/* And the long axis lies along the wall, not along the ray. */
	const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(point.covariance);
	EXPECT_GT(std::abs(eigen.eigenvectors().col(2).dot(along)), 0.9);
}

TEST(WordPoint, MissingDepthEdgesAndBadQuads)
{
	const PinholeCamera rgb = rgbCamera(), depth = depthCamera();
	WordPointEstimator estimator(rgb, depth, rgbFromDepth());
	const std::array<float, 8> quad = quadOf({0.0, 0.0, 2.0}, {1, 0, 0}, rgb);
	WordPoint point;
	std::vector<std::uint16_t> none(static_cast<std::size_t>(depth.width * depth.height), 0);
	EXPECT_EQ(estimator.estimate(quad.data(), {none.data(), depth.width, depth.height, 1000.0}, point), WordPointOutcome::kNoDepth);
	EXPECT_EQ(estimator.estimate(quad.data(), {nullptr, 0, 0, 1000.0}, point), WordPointOutcome::kNoDepth);
	/* Half the word at 2 m, half at 4 m: a depth edge. */
	std::vector<std::uint16_t> edge(none.size());
	for (int v = 0; v < depth.height; ++v)
		for (int u = 0; u < depth.width; ++u)
			edge[static_cast<std::size_t>(v * depth.width + u)] = u < depth.width / 2 + 5 ? 2000 : 4000;
	EXPECT_EQ(estimator.estimate(quad.data(), {edge.data(), depth.width, depth.height, 1000.0}, point), WordPointOutcome::kDepthEdge);
	/* A quad folded onto a line. */
	const std::array<float, 8> flat = {100, 100, 200, 100, 300, 100, 400, 100};
	EXPECT_EQ(estimator.estimate(flat.data(), {edge.data(), depth.width, depth.height, 1000.0}, point), WordPointOutcome::kBadQuad);
}
