#pragma once

// The simulated building, its signs and the walk through it: what `wayword sim`
// renders. A Scene is plain data; it comes from defaultScene() or from a YAML/JSON
// file (OpenCV FileStorage) that users edit, and validateScene() checks it.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "wayword/core/status.h"

namespace wayword::hal::sim {

/*
 * A rectangular corridor loop: an outer rectangle `width` x `depth` (m) with a solid
 * block inside, leaving a corridor of `corridor_width` all round. World frame: x
 * along the width, y along the depth, z up, origin at the outer south-west corner.
 */
struct Layout {
	double width = 20.0;
	double depth = 12.0;
	double corridor_width = 2.4;
	double height = 2.7;
};

/* The eight walls of the loop, as named in scene files. */
enum class WallId : std::uint8_t {
	kOuterSouth, kOuterEast, kOuterNorth, kOuterWest,
	kInnerSouth, kInnerEast, kInnerNorth, kInnerWest,
};
constexpr int kWallCount = 8;
const char *wallName(WallId wall);

enum class WallFinish : std::uint8_t { kPainted, kBrick, kTiles };
const char *wallFinishName(WallFinish finish);

enum class SignStyle : std::uint8_t { kDarkOnLight, kLightOnDark };
enum class SignKind : std::uint8_t { kLexicon, kDoor, kDistractor };

/*
 * A sign: a plate on a wall carrying one line of text. `offset` is the distance (m)
 * of the plate's centre from the wall's left end as seen from the corridor,
 * `height` the centre's height above the floor, `letter_height` the cap height.
 */
struct SignSpec {
	std::string text;
	WallId wall = WallId::kOuterSouth;
	double offset = 0.0;
	double height = 1.5;
	double letter_height = 0.1;
	std::string font = "LiberationSans-Bold";
	SignStyle style = SignStyle::kDarkOnLight;
	SignKind kind = SignKind::kLexicon;
};

struct DoorSpec {
	WallId wall = WallId::kInnerSouth;
	double offset = 0.0; /* centre */
	double width = 0.9;
	double height = 2.1;
};

enum class ClutterKind : std::uint8_t { kBulletinBoard, kExtinguisherBox, kBrickPanel, kFencePanel };

/* A flat object on a wall: hard for text detectors (notes, grids, bricks). */
struct ClutterSpec {
	ClutterKind kind = ClutterKind::kBulletinBoard;
	WallId wall = WallId::kInnerSouth;
	double offset = 0.0;
	double height = 1.5; /* centre */
	double width = 1.0;
	double tall = 0.8;
};

struct MotionSpec {
	int laps = 9;
	double min_speed = 0.5; /* m/s */
	double max_speed = 1.5;
	double lateral_wander = 0.3;  /* m, off the corridor centreline */
	double camera_height = 1.4;   /* m */
	double pause_probability = 0.3; /* per sign passed */
	double head_sweep_deg = 12.0;
	double aim_distance = 4.0;    /* look at signs closer than this (m) */
};

struct RgbSpec {
	int width = 1280;
	int height = 720;
	double fx = 1040.0, fy = 1040.0, cx = 639.5, cy = 359.5;
	std::array<double, 5> distortion{0.04, -0.02, 0.0, 0.0, 0.0};
	double rate = 5.0;          /* Hz */
	double exposure_ms = 12.0;  /* nominal; auto-exposure varies it */
	double noise = 2.0;         /* sensor noise, DN */
	std::string format = "jpg"; /* jpg (quality 95, as a phone camera writes) or png */
};

struct DepthSpec {
	int width = 360;
	int height = 180;
	double fx = 290.0, fy = 290.0, cx = 179.5, cy = 89.5;
	double rate = 5.0;
	double scale = 1000.0;         /* raw units per metre */
	double min_range = 0.4, max_range = 4.0;
	double noise_at_1m = 0.004;    /* sigma (m) at 1 m; grows with range squared */
	double grazing_limit_deg = 75.0;
	double dropout = 0.01;         /* fraction of pixels lost at random */
	std::array<double, 3> offset_from_rgb{0.03, 0.0, 0.0}; /* depth camera origin in the RGB frame (m) */
};

struct ImuSpec {
	double rate = 200.0;
	double accel_noise = 0.02;      /* m/s^2 per sample */
	double gyro_noise = 0.0017;     /* rad/s per sample */
	double accel_bias_walk = 3e-4;  /* m/s^3 / sqrt(Hz) */
	double gyro_bias_walk = 2e-5;   /* rad/s^2 / sqrt(Hz) */
	double accel_bias = 0.05;       /* initial bias scale (m/s^2) */
	double gyro_bias = 0.002;       /* rad/s */
};

struct VioSpec {
	double rate = 30.0;
	double drift_percent = 1.0; /* position error per distance travelled */
};

struct SensorSpec {
	RgbSpec rgb;
	DepthSpec depth;
	ImuSpec imu;
	VioSpec vio;
};

struct Scene {
	Layout layout;
	std::array<WallFinish, kWallCount> walls{};
	std::vector<SignSpec> signs;
	std::vector<DoorSpec> doors;
	std::vector<ClutterSpec> clutter;
	MotionSpec motion;
	SensorSpec sensors;
};

/* The 25 upper-case words of the papers' Gettysburg lexicon, in reading order. */
const std::vector<std::string> &gettysburgLexicon();

/*
 * The built-in office floor: a 20 m x 12 m loop, the 25 lexicon words on the outer
 * walls 1 to 2 m apart, doors with room-number signs, distractor text and clutter on
 * the inner walls. `seed` varies placement, fonts and styles.
 */
Scene defaultScene(std::uint64_t seed = 1);

/* Reads a scene file; unknown keys and bad values are errors naming the key. */
Expected<Scene> loadScene(const std::string &path);
Status writeScene(const std::string &path, const Scene &scene);

/* Geometry and ranges: signs on their walls, walls not overlapping, path clear. */
Status validateScene(const Scene &scene);

/* The words of the scene's lexicon signs, in scene order, without repeats. */
std::vector<std::string> sceneLexicon(const Scene &scene);

} /* namespace wayword::hal::sim */
