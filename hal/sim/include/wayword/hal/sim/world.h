#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "wayword/core/status.h"
#include "wayword/hal/sim/scene.h"

namespace wayword::hal::sim {

/*
 * A texture with its mip chain (level 0 full size, each next level half), so that
 * look-ups far away read a pre-filtered level instead of aliasing.
 */
struct Texture {
	std::vector<cv::Mat> levels; /* CV_8UC3 */
	double texels_per_metre = 200.0;
	/* Repeating axes have power-of-two sizes so look-ups wrap with a mask; others clamp. */
	bool repeat_u = true;
	bool repeat_v = true;
};

/*
 * A textured rectangle in the world: walls, floor and ceiling strips, doors, sign
 * plates and clutter. Its front is the side `down x right` points to; the renderer
 * culls the back.
 */
struct Surface {
	Eigen::Vector3d origin;  /* top-left corner seen from the front (m, world) */
	Eigen::Vector3d right;   /* unit vector along the width */
	Eigen::Vector3d down;    /* unit vector along the height */
	double width = 0.0;
	double height = 0.0;
	int texture = 0;
	Eigen::Vector2d texel_origin{0.0, 0.0}; /* texel at `origin` (phase of repeating textures) */
	std::uint16_t id = 0;    /* 1-based; 0 in the id buffer means no surface */
	int sign = -1;           /* index into Scene::signs for sign plates */

	/* Towards the viewer: right x down points away from it, as the optical z does. */
	Eigen::Vector3d normal() const { return down.cross(right); }
};

/* Where a sign's text lies in the world: the tight box of its glyphs. */
struct WordBox {
	int sign = -1;
	std::string text;
	std::array<Eigen::Vector3d, 4> corners; /* TL, TR, BR, BL as read */
	Eigen::Vector3d centre;
	Eigen::Vector3d normal;
	double width = 0.0;
	double height = 0.0;
	std::uint16_t surface = 0; /* id of the plate carrying it */
};

/* The 2D segment of a wall, A (left end seen from the corridor) to B, and its corridor-side normal. */
struct WallSegment {
	Eigen::Vector2d a;
	Eigen::Vector2d b;
	Eigen::Vector2d normal;
	double length = 0.0;
};
WallSegment wallSegment(const Layout &layout, WallId wall);

/*
 * World: the renderable building made from a Scene: surfaces, their textures
 * (generated once: painted walls with seams, brick, tiles, floor and ceiling
 * panels with lights, wood doors, cork boards with notes, fences, and sign plates
 * whose text is drawn with TrueType fonts), and the word boxes of every sign.
 *
 * Thread contract: immutable after build(); safe to render from several threads.
 */
class World
{
public:
	static Expected<World> build(const Scene &scene, std::uint64_t seed);

	const std::vector<Surface> &surfaces() const { return surfaces_; }
	const std::vector<Texture> &textures() const { return textures_; }
	const std::vector<WordBox> &words() const { return words_; }
	const Scene &scene() const { return scene_; }
	const Surface &surface(std::uint16_t id) const { return surfaces_[id - 1u]; }

private:
	Scene scene_;
	std::vector<Surface> surfaces_;
	std::vector<Texture> textures_;
	std::vector<WordBox> words_;
};

/* Directory of the TrueType fonts (Debian's fonts-liberation2 / fonts-dejavu-core). */
Expected<std::string> fontPath(const std::string &font);

} /* namespace wayword::hal::sim */
