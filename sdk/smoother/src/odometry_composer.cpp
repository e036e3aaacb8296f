#include "wayword/smoother/odometry_composer.h"

#include <cmath>

namespace wayword::smoother {

OdometryComposer::OdometryComposer(VariableType type) : type_(type)
{
	reset();
}

void OdometryComposer::reset()
{
	mean_ = type_ == VariableType::kPose3 ? pose3Value(Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity())
					      : pose2Value(0, 0, 0);
	covariance_.setZero();
	count_ = 0;
}

Status OdometryComposer::add(const Value &z, const Eigen::Matrix<double, 6, 6> &covariance)
{
	if (type_ != VariableType::kPose2 && type_ != VariableType::kPose3)
		return makeError(StatusCode::kInvalidArgument, "odometry composer: ", variableTypeName(type_), " is not a pose type");
	const int d = tangentDim(type_);
	if (!isValidValue(type_, z) || !covariance.topLeftCorner(d, d).allFinite())
		return makeError(StatusCode::kInvalidArgument, "odometry composer: non-finite measurement or covariance");
	Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Identity(); /* d(composed)/d(chain so far) */
	Eigen::Matrix<double, 6, 6> B = Eigen::Matrix<double, 6, 6>::Identity(); /* d(composed)/d(z) */
	if (type_ == VariableType::kPose2) {
		const double c = std::cos(mean_[2]), s = std::sin(mean_[2]);
		A(0, 2) = -s * z[0] - c * z[1];
		A(1, 2) = c * z[0] - s * z[1];
		B(0, 0) = c;
		B(0, 1) = -s;
		B(1, 0) = s;
		B(1, 1) = c;
		mean_ = pose2Value(mean_[0] + c * z[0] - s * z[1], mean_[1] + s * z[0] + c * z[1], mean_[2] + z[2]);
	} else {
		/* A perturbation of the chain, moved through z: the adjoint of z^-1. */
		const Eigen::Matrix3d Rt = rotationOf(z).toRotationMatrix().transpose();
		A.topLeftCorner<3, 3>() = Rt;
		A.block<3, 3>(0, 3) = -Rt * skew(translationOf(z));
		A.bottomRightCorner<3, 3>() = Rt;
		const Eigen::Quaterniond q = rotationOf(mean_);
		mean_ = pose3Value(translationOf(mean_) + q * translationOf(z), q * rotationOf(z));
	}
	const auto top = covariance.topLeftCorner(d, d);
	covariance_.topLeftCorner(d, d) = A.topLeftCorner(d, d) * covariance_.topLeftCorner(d, d) * A.topLeftCorner(d, d).transpose() +
					  B.topLeftCorner(d, d) * top * B.topLeftCorner(d, d).transpose();
	++count_;
	return Status::ok();
}

Expected<Factor> OdometryComposer::factor(int from, int to) const
{
	if (count_ == 0)
		return makeError(StatusCode::kFailedPrecondition, "odometry composer: no measurement since the last keyframe");
	const int d = tangentDim(type_);
	const Eigen::MatrixXd symmetric = 0.5 * (covariance_.topLeftCorner(d, d) + covariance_.topLeftCorner(d, d).transpose());
	Expected<Eigen::Matrix<double, 6, 6>> R = sqrtInformationFromCovariance(symmetric);
	if (!R)
		return R.status();
	return betweenFactor(type_ == VariableType::kPose3 ? FactorKind::kBetweenPose3 : FactorKind::kBetweenPose2, from, to,
			     mean_, *R);
}

} /* namespace wayword::smoother */
