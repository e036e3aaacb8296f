#include "wayword/smoother/variables.h"

#include <cmath>

namespace wayword::smoother {

const char *variableTypeName(VariableType type)
{
	switch (type) {
	case VariableType::kPose2: return "Pose2";
	case VariableType::kPoint2: return "Point2";
	case VariableType::kPose3: return "Pose3";
	case VariableType::kPoint3: return "Point3";
	case VariableType::kLine2: return "Line2";
	}
	return "?";
}

double wrapAngle(double angle)
{
	return std::remainder(angle, 2.0 * M_PI);
}

Value pose2Value(double x, double y, double theta)
{
	Value v = Value::Zero();
	v << x, y, wrapAngle(theta), 0, 0, 0, 0;
	return v;
}

Value pose3Value(const Eigen::Vector3d &translation, const Eigen::Quaterniond &rotation)
{
	Eigen::Quaterniond q = rotation.normalized();
	if (q.w() < 0.0)
		q.coeffs() = -q.coeffs();
	Value v;
	v << translation, q.x(), q.y(), q.z(), q.w();
	return v;
}

Value point2Value(const Eigen::Vector2d &point)
{
	Value v = Value::Zero();
	v.head<2>() = point;
	return v;
}

Value point3Value(const Eigen::Vector3d &point)
{
	Value v = Value::Zero();
	v.head<3>() = point;
	return v;
}

Value line2Value(double phi, double rho)
{
	/* One representation per line: rho >= 0. */
	if (rho < 0.0) {
		rho = -rho;
		phi += M_PI;
	}
	Value v = Value::Zero();
	v.head<2>() << wrapAngle(phi), rho;
	return v;
}

Eigen::Matrix3d skew(const Eigen::Vector3d &v)
{
	Eigen::Matrix3d S;
	S << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
	return S;
}

Eigen::Quaterniond expRotation(const Eigen::Vector3d &omega)
{
	const double theta = omega.norm();
	const double half = 0.5 * theta;
	/* sin(half)/theta, by its series below 1e-4 rad where the quotient loses digits. */
	const double k = theta < 1e-4 ? 0.5 - theta * theta / 48.0 : std::sin(half) / theta;
	return Eigen::Quaterniond(std::cos(half), k * omega.x(), k * omega.y(), k * omega.z());
}

Value retract(VariableType type, const Value &value, const double *delta)
{
	Value out = value;
	switch (type) {
	case VariableType::kPose2:
		out[0] += delta[0];
		out[1] += delta[1];
		out[2] = wrapAngle(out[2] + delta[2]);
		break;
	case VariableType::kPoint2:
		out[0] += delta[0];
		out[1] += delta[1];
		break;
	case VariableType::kPoint3:
		out[0] += delta[0];
		out[1] += delta[1];
		out[2] += delta[2];
		break;
	case VariableType::kPose3: {
		const Eigen::Quaterniond q = rotationOf(value);
		const Eigen::Vector3d t = translationOf(value) + q * Eigen::Vector3d(delta[0], delta[1], delta[2]);
		out = pose3Value(t, q * expRotation(Eigen::Vector3d(delta[3], delta[4], delta[5])));
		break;
	}
	case VariableType::kLine2:
		out = line2Value(value[0] + delta[0], value[1] + delta[1]);
		break;
	}
	return out;
}

bool isValidValue(VariableType type, const Value &value)
{
	if (!value.allFinite())
		return false;
	if (type == VariableType::kPose3)
		return std::abs(value.tail<4>().norm() - 1.0) < 1e-6;
	return true;
}

} /* namespace wayword::smoother */
