#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "wayword/core/status.h"

namespace wayword::smoother {

/* How a file writes measurement noise. */
enum class NoiseConvention : std::uint8_t {
	kAuto,             /* iSAM keywords: square-root information; g2o keywords: information */
	kSqrtInformation,  /* upper-triangular R with Omega = R^T R (iSAM) */
	kInformation,      /* upper triangle of Omega (g2o, TORO) */
	kCovariance,       /* upper triangle of Sigma (GTSAM's victoria_park.txt) */
};

/* Measurement kinds the readers produce. */
enum class MeasurementKind : std::uint8_t {
	kPose2Between,   /* z = (dx, dy, dtheta) of pose j in pose i */
	kPoint2InPose,   /* z = (x, y) of landmark j in pose i */
	kPose3Between,   /* z = (x, y, z, qx, qy, qz, qw) of pose j in pose i */
	kPoint3InPose,   /* z = (x, y, z) of landmark j in pose i */
};

/*
 * One measurement of a dataset, in file order. `sqrt_information` is the upper-
 * triangular R (dimension x dimension, top-left block used) with Omega = R^T R,
 * whatever convention the file used.
 */
struct Measurement {
	MeasurementKind kind = MeasurementKind::kPose2Between;
	int from = 0;  /* pose id */
	int to = 0;    /* pose id, or landmark id for the point kinds */
	Eigen::Matrix<double, 7, 1> z = Eigen::Matrix<double, 7, 1>::Zero();
	Eigen::Matrix<double, 6, 6> sqrt_information = Eigen::Matrix<double, 6, 6>::Zero();
	int line = 0;
};

/*
 * A SLAM dataset: measurements in time order, plus initial values where the file
 * gives them (g2o vertices). Pose and landmark ids are separate namespaces.
 */
struct Dataset {
	std::string path;
	bool three_d = false;
	std::vector<Measurement> measurements;
	std::vector<std::pair<int, Eigen::Matrix<double, 7, 1>>> initial_poses; /* g2o VERTEX lines */
	int pose_count = 0;     /* highest pose id + 1 (ids may have gaps) */
	int used_poses = 0;     /* distinct pose ids */
	int landmark_count = 0; /* highest landmark id + 1 */
};

/*
 * Reads the iSAM text format (ODOMETRY, EDGE2, LANDMARK, EDGE3, POINT3) or g2o
 * (VERTEX_SE2, EDGE_SE2, VERTEX_SE3:QUAT, EDGE_SE3:QUAT), chosen by the keywords.
 * Every malformed line, non-finite number, noise that is not positive definite, or
 * measurement of a pose that is not yet reachable is an error naming file and line.
 */
Expected<Dataset> readDataset(const std::string &path, NoiseConvention noise = NoiseConvention::kAuto);

/*
 * How a robot would receive the dataset: one step per new pose, with its
 * measurements. Returns, per step, the index one past its last measurement; the
 * last entry is measurements.size().
 */
std::vector<std::size_t> poseSteps(const Dataset &dataset);

} /* namespace wayword::smoother */
