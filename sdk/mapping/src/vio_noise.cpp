#include "wayword/mapping/vio_noise.h"

#include <cmath>

namespace wayword::mapping {

Eigen::Matrix<double, 6, 6> vioRelativeCovariance(const Eigen::Isometry3d &T_w_a, const Eigen::Isometry3d &T_w_b,
						  const VioNoiseModel &model, bool jump)
{
	Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
	if (jump) {
		covariance.diagonal().setConstant(model.jump_sigma * model.jump_sigma);
		return covariance;
	}
	const double root = std::sqrt((T_w_b.translation() - T_w_a.translation()).norm());
	const double horizontal = model.translation_sigma_floor + model.horizontal_sigma_per_sqrt_m * root;
	const double vertical = model.translation_sigma_floor + model.vertical_sigma_per_sqrt_m * root;
	const double yaw = model.yaw_sigma_floor + model.yaw_sigma_per_sqrt_m * root;
	/* World-frame (gravity-aligned) uncertainty, expressed in frame b. */
	const Eigen::Matrix3d R_b_w = T_w_b.rotation().transpose();
	const Eigen::Vector3d translation(horizontal * horizontal, horizontal * horizontal, vertical * vertical);
	const Eigen::Vector3d rotation(model.tilt_sigma * model.tilt_sigma, model.tilt_sigma * model.tilt_sigma, yaw * yaw);
	covariance.topLeftCorner<3, 3>() = R_b_w * translation.asDiagonal() * R_b_w.transpose();
	covariance.bottomRightCorner<3, 3>() = R_b_w * rotation.asDiagonal() * R_b_w.transpose();
	return covariance;
}

double vioDriftVariance(const VioNoiseModel &model, double walked)
{
	if (!model.modelsDriftRate() || !(walked > 0.0))
		return 0.0;
	const double sigma = model.drift_rate_sigma, l = model.drift_rate_correlation_m;
	return 2.0 * sigma * sigma * l * l * (walked / l - 1.0 + std::exp(-walked / l));
}

} /* namespace wayword::mapping */
