#pragma once

// The measurement factors of the smoother. A Factor is a plain value (no heap, no
// virtual call): a kind, up to three variables, the measurement and its noise as an
// upper-triangular square-root information R (Omega = R^T R). Every residual has an
// analytic Jacobian with respect to the tangent of each variable (variables.h);
// tests check each one against central differences.

#include <array>
#include <cstdint>

#include <Eigen/Core>

#include "wayword/core/status.h"
#include "wayword/smoother/variables.h"

namespace wayword::smoother {

enum class FactorKind : std::uint8_t {
	kPrior,          /* one variable of any type; z is a value of that type */
	kBetweenPose2,   /* z = (dx, dy, dtheta) of pose b in pose a */
	kBetweenPose3,   /* z = pose b in pose a, as a Pose3 value; residual (t, 2 vec(q)) */
	kPointInPose2,   /* z = (x, y) of point b in pose a */
	kPointInPose3,   /* z = (x, y, z) of point b in pose a */
	kRangeBearing2,  /* z = (range, bearing) of point b from pose a */
	kRangeBearing3,  /* z = (range, azimuth, elevation) of point b from pose a, x forward */
	kCameraPoint3,   /* a = body Pose3, b = extrinsic Pose3 (camera in body), c = Point3;
			    z = the point in the camera frame (a depth-measured sign centre) */
	kWallLine2,      /* a = Pose2, b = Line2; z = (phi, rho) of the wall in the pose frame */
	/*
	 * a, b = Pose3, c = Point3: the odometry's drift rate (world frame, metres of error
	 * per metre walked). z = pose b in pose a as a drifting odometry measured it: its
	 * translation carries the rate times drift_distance, the metres walked over the
	 * step. The residual is kBetweenPose3's with b moved by that drift.
	 */
	kDriftingBetweenPose3,
	kBetweenPoint3,  /* z = (x, y, z) of point b minus decay * point a (a rate that walks, and reverts to 0 with decay < 1) */
};

enum class RobustKernel : std::uint8_t { kNone, kHuber, kCauchy };

const char *factorKindName(FactorKind kind);

struct Factor {
	FactorKind kind = FactorKind::kPrior;
	std::array<int, 3> variables{-1, -1, -1};
	Value z = Value::Zero();
	Eigen::Matrix<double, 6, 6> sqrt_information = Eigen::Matrix<double, 6, 6>::Zero();
	RobustKernel kernel = RobustKernel::kNone;
	double kernel_width = 1.345; /* in whitened units (sigmas) */
	/* For kPrior only: the type of its variable, which fixes the residual. */
	VariableType prior_type = VariableType::kPose2;
	/* For kDriftingBetweenPose3 only: metres walked over the step (scales the drift rate). */
	double drift_distance = 0.0;
	/* For kBetweenPoint3 only: how much of point a point b keeps, in (0, 1]. */
	double decay = 1.0;
};

/* Number of variables and residual dimension of a factor. */
int factorArity(FactorKind kind);
int residualDim(const Factor &factor);

/* The variable type each slot of a factor kind requires. */
VariableType requiredType(const Factor &factor, int slot);

/*
 * Square-root information from a covariance or an information matrix (the top-left
 * dim x dim block is used). An error when it is not symmetric positive definite.
 */
Expected<Eigen::Matrix<double, 6, 6>> sqrtInformationFromCovariance(const Eigen::MatrixXd &covariance);
Expected<Eigen::Matrix<double, 6, 6>> sqrtInformationFromInformation(const Eigen::MatrixXd &information);
/* Diagonal noise from standard deviations. */
Eigen::Matrix<double, 6, 6> sqrtInformationFromSigmas(std::initializer_list<double> sigmas);

/* Builders for each kind. */
Factor priorFactor(int variable, VariableType type, const Value &z, const Eigen::Matrix<double, 6, 6> &sqrt_information);
Factor betweenFactor(FactorKind kind, int a, int b, const Value &z, const Eigen::Matrix<double, 6, 6> &sqrt_information);
Factor pointFactor(FactorKind kind, int pose, int point, const Value &z, const Eigen::Matrix<double, 6, 6> &sqrt_information);
Factor cameraPointFactor(int body, int extrinsic, int point, const Eigen::Vector3d &in_camera,
			 const Eigen::Matrix<double, 6, 6> &sqrt_information);
Factor wallLineFactor(int pose, int line, double phi, double rho, const Eigen::Matrix<double, 6, 6> &sqrt_information);
Factor driftingBetweenFactor(int a, int b, int drift_rate, const Value &z, double distance,
			     const Eigen::Matrix<double, 6, 6> &sqrt_information);

/* Checks what a factor carries: finite numbers, positive-definite noise, kernel width. */
Status validateFactor(const Factor &factor);

using ResidualVector = Eigen::Matrix<double, 6, 1>;
using JacobianBlock = Eigen::Matrix<double, 6, 6>;

/*
 * The unwhitened residual r(values) (top residualDim entries) and, when `jacobians`
 * is given, dr/d(tangent of variable k) in jacobians[k] (top-left residualDim x
 * tangentDim). `values[k]` is the value of the factor's k-th variable.
 */
void evaluateFactor(const Factor &factor, const std::array<const Value *, 3> &values, ResidualVector &residual,
		    std::array<JacobianBlock, 3> *jacobians);

/* Robust weight w(s) = rho'(s) for the squared whitened residual s (1 without a kernel). */
double robustWeight(const Factor &factor, double squared_error);

/* Predicted measurement of a 3D range-bearing factor, for data association. */
Eigen::Vector3d rangeBearing3(const Eigen::Vector3d &point_in_pose);

} /* namespace wayword::smoother */
