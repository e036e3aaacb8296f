#pragma once

#include <array>
#include <string>

#include "wayword/core/status.h"

namespace wayword::hal {

/* Pinhole intrinsics in pixels; distortion k1 k2 p1 p2 k3 (OpenCV's model). */
struct CameraIntrinsics {
	int width = 0;
	int height = 0;
	double fx = 0.0;
	double fy = 0.0;
	double cx = 0.0;
	double cy = 0.0;
	std::array<double, 5> distortion{};

	bool operator==(const CameraIntrinsics &) const = default;
};

/* Row-major 4x4 homogeneous transform T_a_b. */
using Transform4 = std::array<double, 16>;

Transform4 identityTransform();

/*
 * The device's calibration, as in REPLAY_FORMAT.md's calibration.yaml.
 * depth_scale is raw depth units per metre.
 */
struct Calibration {
	CameraIntrinsics rgb;
	CameraIntrinsics depth; /* distortion unused (zero) for the depth camera */
	double depth_scale = 1000.0;
	Transform4 T_rgb_depth = identityTransform();  /* depth camera -> RGB camera */
	Transform4 T_camera_imu = identityTransform(); /* IMU -> RGB camera */

	bool operator==(const Calibration &) const = default;
};

/*
 * Reads calibration.yaml with OpenCV's FileStorage. Every missing or out-of-range key
 * is an error naming the file and the key (e.g. "calibration.yaml: key 'rgb.fx' is
 * missing"); transforms must be 4x4 rigid (orthonormal rotation, last row 0 0 0 1).
 */
Expected<Calibration> readCalibration(const std::string &path);

/* Writes calibration.yaml in the same layout; the output is deterministic. */
Status writeCalibration(const std::string &path, const Calibration &calibration);

} /* namespace wayword::hal */
