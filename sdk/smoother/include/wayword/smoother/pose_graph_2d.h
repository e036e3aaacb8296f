#pragma once

#include <vector>

#include <Eigen/Core>

#include "wayword/core/status.h"
#include "wayword/smoother/dataset.h"
#include "wayword/smoother/variables.h"

namespace wayword::smoother {

/* An estimate of a 2D problem: poses (x, y, theta) and landmarks (x, y), by id. */
struct Estimate2D {
	std::vector<Eigen::Vector3d> poses;
	std::vector<Eigen::Vector2d> landmarks;
	std::vector<bool> landmark_known; /* observed at least once so far */
};

/* Residual of a between measurement: (R_i^T (t_j - t_i) - z_t, wrap(theta_j - theta_i - z_theta)). */
Eigen::Vector3d betweenResidual(const Eigen::Vector3d &pose_i, const Eigen::Vector3d &pose_j, const Eigen::Vector3d &z,
				Eigen::Matrix3d *d_r_d_i = nullptr, Eigen::Matrix3d *d_r_d_j = nullptr);

/* Residual of a landmark measured in a pose's frame: R_i^T (l - t_i) - z. */
Eigen::Vector2d pointResidual(const Eigen::Vector3d &pose_i, const Eigen::Vector2d &landmark, const Eigen::Vector2d &z,
			      Eigen::Matrix<double, 2, 3> *d_r_d_i = nullptr, Eigen::Matrix2d *d_r_d_l = nullptr);

/* Initial values by composing odometry (or the file's vertices) and first sightings. */
Estimate2D initialEstimate2D(const Dataset &dataset, std::size_t measurement_count);

/*
 * Gives a variable its first value when a measurement introduces it: a new pose by
 * composing the measurement onto the current estimate of the known pose, a new
 * landmark from its first sighting. Incremental solvers call it as measurements
 * arrive, so new variables start next to the current (not the odometry-only) map.
 */
void extendEstimate2D(const Measurement &measurement, std::vector<bool> &pose_known, Estimate2D &estimate);

/* Sum over measurements of r^T Omega r (the datasets' chi2). */
double chi2(const Dataset &dataset, const Estimate2D &estimate, std::size_t measurement_count);

struct BatchOptions {
	int max_iterations = 100;
	double relative_tolerance = 1e-9; /* stop when chi2 improves by less */
};

struct BatchReport {
	int iterations = 0;
	double initial_chi2 = 0.0;
	double final_chi2 = 0.0;
};

/*
 * Levenberg-Marquardt over the first `measurement_count` measurements, with sparse
 * Cholesky (Eigen's SimplicialLDLT, AMD ordering) and the first pose held fixed.
 * This is the reference optimum the incremental smoother is judged against.
 */
Expected<BatchReport> solveBatch2D(const Dataset &dataset, std::size_t measurement_count, Estimate2D &estimate,
				   const BatchOptions &options = {});

} /* namespace wayword::smoother */
