#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "centred_camera.h"
#include "wayword/textspot/occlusion.h"

namespace wayword::textspot {
namespace {

/* Depth columns before `edge` at `near` metres, from it on at `far` (0: no reading, beyond the camera's range). */
std::vector<std::uint16_t> twoSurfaces(int edge, double near, double far)
{
	std::vector<std::uint16_t> pixels(320 * 180);
	for (int v = 0; v < 180; ++v)
		for (int u = 0; u < 320; ++u)
			pixels[static_cast<std::size_t>(v * 320 + u)] = static_cast<std::uint16_t>(1000.0 * (u < edge ? near : far));
	return pixels;
}

/* A word's quad (top-left, top-right, bottom-right, bottom-left) from u0 to u1, rows 300 to 330. */
std::array<float, 8> word(float u0, float u1) { return {u0, 300.0f, u1, 300.0f, u1, 330.0f, u0, 330.0f}; }

/* A 720p RGB camera and a depth camera of the same field of view at a quarter of its resolution, at one place. */
struct Scene {
	geometry::PinholeCamera rgb = test::centredCamera(1280, 720, 1000.0), depth = test::centredCamera(320, 180, 250.0);
	geometry::SurfacePriors priors{rgb, depth, Eigen::Isometry3d::Identity()};
	void show(const std::vector<std::uint16_t> &pixels) { priors.update({pixels.data(), 320, 180, 1000.0}); }
};

TEST(Occlusion, ANearWallBesideAFarWordHidesWhatWouldGoOnThere)
{
	Scene scene;
	/* A near wall (2 m) ends at image column 400; the word's wall is beyond the depth camera's range. */
	scene.show(twoSurfaces(100, 2.0, 0.0));
	const float letter = 20.0f;
	EXPECT_TRUE(nearerSurfaceBeyond(scene.priors, word(410, 470), WordEnd::kLeft, letter)) << "the wall's edge a half letter before the word";
	EXPECT_FALSE(nearerSurfaceBeyond(scene.priors, word(410, 470), WordEnd::kRight, letter)) << "nothing beyond its other end";
	EXPECT_TRUE(nearerSurfaceBeyond(scene.priors, word(445, 505), WordEnd::kLeft, letter)) << "the edge 2.25 letters before the word: a hidden letter, its space, slack";
	EXPECT_FALSE(nearerSurfaceBeyond(scene.priors, word(480, 540), WordEnd::kLeft, letter)) << "the edge four letters away";
}

TEST(Occlusion, ANearerWallBesideAWordOnAWallHidesWhatWouldGoOnThere)
{
	Scene scene;
	/* The word's wall at 3 m from column 400 on, a nearer one at 1.5 m before it. */
	scene.show(twoSurfaces(100, 1.5, 3.0));
	EXPECT_TRUE(nearerSurfaceBeyond(scene.priors, word(410, 470), WordEnd::kLeft, 20.0f));
	EXPECT_FALSE(nearerSurfaceBeyond(scene.priors, word(410, 470), WordEnd::kLeft, 20.0f, 2.0f)) << "nearer by less than the gap asked for";
	/* A step of 10 cm (a door frame, the plate's edge) is not an occluder. */
	scene.show(twoSurfaces(100, 2.9, 3.0));
	EXPECT_FALSE(nearerSurfaceBeyond(scene.priors, word(410, 470), WordEnd::kLeft, 20.0f));
	/* One wall behind the word and beyond it. */
	scene.show(twoSurfaces(0, 3.0, 3.0));
	EXPECT_FALSE(nearerSurfaceBeyond(scene.priors, word(410, 470), WordEnd::kLeft, 20.0f));
	EXPECT_FALSE(nearerSurfaceBeyond(scene.priors, word(410, 470), WordEnd::kRight, 20.0f));
	/* Nothing seen at all. */
	scene.show(twoSurfaces(0, 0.0, 0.0));
	EXPECT_FALSE(nearerSurfaceBeyond(scene.priors, word(410, 470), WordEnd::kLeft, 20.0f));
}

} /* namespace */
} /* namespace wayword::textspot */
