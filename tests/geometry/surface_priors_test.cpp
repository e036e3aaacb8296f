#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "allocation_counter.h"
#include "test_cameras.h"
#include "wayword/geometry/surface_priors.h"

using namespace wayword::geometry;
using namespace wayword::geometry::test_cameras;

namespace {

/*
 * A depth frame of a room corner seen by a camera pitched by `pitch` (radians, up
 * positive): a wall 4 m ahead (normal along the world's horizontal) above a floor
 * 0.8 m below the camera, with a Tango-like range noise (4 mm at 1 m, growing with
 * the square of the range: 6 cm at 4 m, where neighbouring readings lie 1.4 cm apart).
 * Returns gravity's direction in the camera frame too.
 */
std::vector<std::uint16_t> roomDepth(const PinholeCamera &depth, double pitch, Eigen::Vector3d &down)
{
	/* Camera and world frames: x right, y down, z forward; a positive pitch about x turns the view up (towards -y). */
	const Eigen::Matrix3d R_world_camera = Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX()).toRotationMatrix();
	down = R_world_camera.transpose() * Eigen::Vector3d(0, 1, 0); /* the world here: y down */
	std::vector<std::uint16_t> pixels(static_cast<std::size_t>(depth.width * depth.height), 0);
	std::mt19937 random(7);
	std::normal_distribution<double> noise(0.0, 1.0);
	for (int v = 0; v < depth.height; ++v)
		for (int u = 0; u < depth.width; ++u) {
			const Eigen::Vector3d ray_camera((u - depth.cx) / depth.fx, (v - depth.cy) / depth.fy, 1.0);
			const Eigen::Vector3d ray = R_world_camera * ray_camera;
			double t = ray.z() > 1e-9 ? 4.0 / ray.z() : 1e9; /* the wall z = 4 */
			if (ray.y() > 1e-9)
				t = std::min(t, 0.8 / ray.y()); /* the floor y = 0.8 */
			const double z = t + 0.004 * t * t * noise(random); /* ray_camera has z = 1: t is the depth */
			if (z > 0.3 && z < 8.0)
				pixels[static_cast<std::size_t>(v * depth.width + u)] = static_cast<std::uint16_t>(std::lround(z * 1000));
		}
	return pixels;
}

/* Share of cells with state `s` among those the depth camera sees whose centre's ray meets the wall (or the floor). */
double shareOn(const SurfacePriors &priors, const PinholeCamera &rgb, double pitch, bool wall, SurfaceCell::State s)
{
	const Eigen::Matrix3d R = Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX()).toRotationMatrix();
	int cells = 0, matching = 0;
	for (int row = 1; row + 1 < priors.rows(); ++row)
		for (int col = 1; col + 1 < priors.cols(); ++col) {
			const Eigen::Vector2d n = rgb.undistortPixel({(col + 0.5) * priors.cell(), (row + 0.5) * priors.cell()});
			const Eigen::Vector3d ray = R * Eigen::Vector3d(n.x(), n.y(), 1.0);
			const double tWall = 4.0 / ray.z(), tFloor = ray.y() > 1e-9 ? 0.8 / ray.y() : 1e9;
			/* Clear of the corner line by a quarter (its tiles straddle both). */
			const bool onWall = tWall < 0.75 * tFloor, onFloor = tFloor < 0.75 * tWall;
			if ((wall ? !onWall : !onFloor) || priors.cell(col, row).state == SurfaceCell::State::kUnknown)
				continue;
			++cells;
			matching += priors.cell(col, row).state == s;
		}
	return cells ? static_cast<double>(matching) / cells : -1.0; /* none in view: fails every expectation */
}

} /* namespace */

TEST(SurfacePriors, TellsTheWallFromTheFloorWithGravity)
{
	const PinholeCamera rgb = rgbCamera(), depth = depthCamera();
	SurfacePriors priors(rgb, depth, rgbFromDepth());
	for (const double pitch : {0.0, 0.5, -0.35}) {
		Eigen::Vector3d down;
		const std::vector<std::uint16_t> pixels = roomDepth(depth, pitch, down);
		priors.update({pixels.data(), depth.width, depth.height, 1000.0}, down);
		EXPECT_GT(shareOn(priors, rgb, pitch, true, SurfaceCell::State::kVertical), 0.95) << "pitch " << pitch;
		if (pitch < 0.0) { /* looking down, the floor is in view */
			EXPECT_GT(shareOn(priors, rgb, pitch, false, SurfaceCell::State::kOther), 0.95) << "pitch " << pitch;
		}
		EXPECT_GT(priors.lastStats().cells_vertical, 0);
	}
}

TEST(SurfacePriors, KnowsTheDepthOfEachCell)
{
	const PinholeCamera rgb = rgbCamera(), depth = depthCamera();
	SurfacePriors priors(rgb, depth, rgbFromDepth());
	Eigen::Vector3d down;
	const std::vector<std::uint16_t> pixels = roomDepth(depth, 0.0, down);
	priors.update({pixels.data(), depth.width, depth.height, 1000.0}, down);
	/* The image centre looks at the wall 4 m ahead. */
	EXPECT_NEAR(priors.at(640, 300).depth, 4.0, 0.15); /* the nearest of a few readings, 6 cm noise */
}

TEST(SurfacePriors, PitchedCameraWithoutGravityMistakesTheWall)
{
	/* Why gravity matters: pitched up 40 degrees, the image's down is not the world's. */
	const PinholeCamera rgb = rgbCamera(), depth = depthCamera();
	SurfacePriors priors(rgb, depth, rgbFromDepth());
	Eigen::Vector3d down;
	const std::vector<std::uint16_t> pixels = roomDepth(depth, 0.7, down);
	priors.update({pixels.data(), depth.width, depth.height, 1000.0});
	EXPECT_LT(shareOn(priors, rgb, 0.7, true, SurfaceCell::State::kVertical), 0.05);
	priors.update({pixels.data(), depth.width, depth.height, 1000.0}, down);
	EXPECT_GT(shareOn(priors, rgb, 0.7, true, SurfaceCell::State::kVertical), 0.95);
}

TEST(SurfacePriors, NoDepthFrameLeavesEveryCellUnknown)
{
	const PinholeCamera rgb = rgbCamera(), depth = depthCamera();
	SurfacePriors priors(rgb, depth, rgbFromDepth());
	priors.update({nullptr, 0, 0, 1000.0});
	EXPECT_EQ(priors.at(640, 360).state, SurfaceCell::State::kUnknown);
	std::vector<std::uint16_t> wrongSize(100, 1000);
	priors.update({wrongSize.data(), 10, 10, 1000.0});
	EXPECT_EQ(priors.lastStats().cells_vertical, 0);
}

TEST(SurfacePriors, UpdateAllocatesNothing)
{
	const PinholeCamera rgb = rgbCamera(), depth = depthCamera();
	SurfacePriors priors(rgb, depth, rgbFromDepth());
	Eigen::Vector3d down;
	const std::vector<std::uint16_t> pixels = roomDepth(depth, 0.2, down);
	priors.update({pixels.data(), depth.width, depth.height, 1000.0}, down);
	wayword::test::AllocationScope counter;
	priors.update({pixels.data(), depth.width, depth.height, 1000.0}, down);
	EXPECT_EQ(counter.allocations(), 0u);
}
