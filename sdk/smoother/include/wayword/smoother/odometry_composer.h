#pragma once

#include <Eigen/Core>

#include "wayword/core/status.h"
#include "wayword/smoother/factors.h"
#include "wayword/smoother/variables.h"

namespace wayword::smoother {

/*
 * OdometryComposer: folds a chain of relative-pose measurements (the VIO between two
 * kept keyframes) into one between factor, so that a session of hours keeps only its
 * keyframes in the graph. The mean is the exact composition; the covariance is
 * propagated through the composition's Jacobians, the same first-order model the
 * smoother applies to the chain, so smoothing the composed factor gives the
 * keyframes the marginal the whole chain would have given them (tests check it).
 *
 *   Pose2: z = (dx, dy, dtheta) with noise on those components (the between factor's
 *          residual); z1 (+) z2 = (t1 + R1 t2, theta1 + theta2).
 *   Pose3: z with noise on the body-frame tangent (dt, dtheta), the between factor's
 *          residual to first order.
 *
 * Thread contract: a value type, thread-bound. Ownership: no heap, no references.
 */
class OdometryComposer
{
public:
	explicit OdometryComposer(VariableType type = VariableType::kPose3);

	/* Starts a new chain (at a keyframe). */
	void reset();
	/* Appends the next relative pose and its covariance (top-left dim x dim). */
	Status add(const Value &z, const Eigen::Matrix<double, 6, 6> &covariance);

	int count() const { return count_; }
	const Value &mean() const { return mean_; }
	const Eigen::Matrix<double, 6, 6> &covariance() const { return covariance_; }

	/* The chain as one between factor from keyframe `from` to keyframe `to`. */
	Expected<Factor> factor(int from, int to) const;

private:
	VariableType type_;
	Value mean_;
	Eigen::Matrix<double, 6, 6> covariance_;
	int count_ = 0;
};

} /* namespace wayword::smoother */
