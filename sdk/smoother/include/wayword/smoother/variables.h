#pragma once

// The variable types of the factor graph and their on-manifold updates. Values are
// stored as a fixed 7-vector so that graphs of mixed types need no allocation:
//   Pose2  (x, y, theta)                       tangent (dx, dy, dtheta), additive
//   Point2 (x, y)                              tangent additive
//   Pose3  (tx, ty, tz, qx, qy, qz, qw)        tangent (dt, dtheta) in the body frame:
//                                              t + R dt, R Exp(dtheta)
//   Point3 (x, y, z)                           tangent additive
//   Line2  (phi, rho): the line n.p = rho with n = (cos phi, sin phi), a wall seen
//                      from above (the second paper's M-space walls)

#include <cstdint>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace wayword::smoother {

enum class VariableType : std::uint8_t { kPose2, kPoint2, kPose3, kPoint3, kLine2 };

using Value = Eigen::Matrix<double, 7, 1>;
using Tangent = Eigen::Matrix<double, 6, 1>;

constexpr int kMaxTangentDim = 6;

constexpr int tangentDim(VariableType type)
{
	switch (type) {
	case VariableType::kPose2: return 3;
	case VariableType::kPoint2: return 2;
	case VariableType::kPose3: return 6;
	case VariableType::kPoint3: return 3;
	case VariableType::kLine2: return 2;
	}
	return 0;
}

const char *variableTypeName(VariableType type);

/* Values of each type from their parts. */
Value pose2Value(double x, double y, double theta);
Value pose3Value(const Eigen::Vector3d &translation, const Eigen::Quaterniond &rotation);
Value point2Value(const Eigen::Vector2d &point);
Value point3Value(const Eigen::Vector3d &point);
Value line2Value(double phi, double rho);

/* Pose3 parts of a value. */
inline Eigen::Vector3d translationOf(const Value &v) { return v.head<3>(); }
inline Eigen::Quaterniond rotationOf(const Value &v) { return Eigen::Quaterniond(v[6], v[3], v[4], v[5]); }

/* value (+) delta for the type, with angles wrapped and quaternions normalised. */
Value retract(VariableType type, const Value &value, const double *delta);

/* True when every stored number is finite (and a quaternion has unit norm). */
bool isValidValue(VariableType type, const Value &value);

double wrapAngle(double angle);

/* Rotation vector to quaternion (exact, also for small angles). */
Eigen::Quaterniond expRotation(const Eigen::Vector3d &omega);

/* [v]x, the matrix of v x (.). */
Eigen::Matrix3d skew(const Eigen::Vector3d &v);

} /* namespace wayword::smoother */
