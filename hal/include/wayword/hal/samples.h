#pragma once

// Timestamped samples a HAL source delivers. Frames carry a FrameRef into their
// source's pool instead of owning pixels, so passing a frame between threads copies
// a few words and never allocates.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <variant>

#include "wayword/core/clock.h"
#include "wayword/hal/frame_pool.h"

namespace wayword::hal {

/*
 * A rigid transform T_a_b (maps points in frame b into frame a): translation in
 * metres and a unit Hamilton quaternion (x, y, z, w), as in a TUM pose line.
 */
struct Pose {
	std::array<double, 3> translation{0.0, 0.0, 0.0};
	std::array<double, 4> rotation{0.0, 0.0, 0.0, 1.0}; /* qx qy qz qw */

	bool operator==(const Pose &) const = default;
};

enum class PixelFormat : std::uint8_t {
	kBgr8,   /* 3 bytes a pixel, blue first (OpenCV's order) */
	kGray8,  /* 1 byte a pixel */
	kDepth16 /* 2 bytes a pixel, native-endian raw depth units */
};

std::size_t bytesPerPixel(PixelFormat format);
const char *pixelFormatName(PixelFormat format);

/* A colour frame of the RGB camera. Rows are packed (stride = width * bpp). */
struct RgbFrame {
	Timestamp timestamp = 0;
	std::uint64_t sequence = 0; /* 0, 1, 2, ... per stream */
	int width = 0;
	int height = 0;
	PixelFormat format = PixelFormat::kBgr8;
	FrameRef buffer;

	std::size_t strideBytes() const
	{
		return static_cast<std::size_t>(width) * bytesPerPixel(format);
	}
};

/*
 * A depth frame: raw units, metres = raw / scale, 0 = no reading. Kept raw (not
 * converted to float) so that a replay records back byte-identically.
 */
struct DepthFrame {
	Timestamp timestamp = 0;
	std::uint64_t sequence = 0;
	int width = 0;
	int height = 0;
	double scale = 1000.0; /* raw units per metre */
	FrameRef buffer;

	const std::uint16_t *pixels() const
	{
		return reinterpret_cast<const std::uint16_t *>(buffer.data());
	}
	std::uint16_t raw(int u, int v) const
	{
		return pixels()[static_cast<std::size_t>(v) * static_cast<std::size_t>(width) +
				static_cast<std::size_t>(u)];
	}
	/* Metres at pixel (u, v); 0 where the sensor had no reading. */
	double metres(int u, int v) const { return raw(u, v) / scale; }
};

/* One IMU reading in the IMU frame: m/s^2 and rad/s. */
struct ImuSample {
	Timestamp timestamp = 0;
	std::array<double, 3> accel{};
	std::array<double, 3> gyro{};

	bool operator==(const ImuSample &) const = default;
};

/* The device VIO's estimate of T_world_camera (gravity-aligned world, drifting). */
struct VioPose {
	Timestamp timestamp = 0;
	Pose T_world_camera;

	bool operator==(const VioPose &) const = default;
};

/* One element of a source's merged, time-ordered stream. */
using Sample = std::variant<ImuSample, VioPose, DepthFrame, RgbFrame>;

Timestamp sampleTimestamp(const Sample &sample);

/* Seconds as replay and result files write them (REPLAY_FORMAT.md): 6 decimals, 9 when needed. */
std::string formatTimestamp(Timestamp t);

} /* namespace wayword::hal */
