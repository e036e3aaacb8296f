#include <gtest/gtest.h>

#include <random>

#include "wayword/smoother/incremental_smoother.h"
#include "wayword/smoother/odometry_composer.h"

namespace wayword::smoother {
namespace {

Value randomStep(VariableType type, std::mt19937 &rng)
{
	std::uniform_real_distribution<double> u(-0.5, 0.5);
	if (type == VariableType::kPose2)
		return pose2Value(1.0 + u(rng), u(rng), u(rng));
	const Eigen::Vector3d axis = Eigen::Vector3d(u(rng), u(rng), 1.0).normalized();
	return pose3Value({1.0 + u(rng), u(rng), u(rng)}, Eigen::Quaterniond(Eigen::AngleAxisd(u(rng), axis)));
}

Eigen::Matrix<double, 6, 6> randomCovariance(int d, std::mt19937 &rng)
{
	std::uniform_real_distribution<double> u(-1.0, 1.0);
	Eigen::MatrixXd M(d, d);
	for (int r = 0; r < d; ++r)
		for (int c = 0; c < d; ++c)
			M(r, c) = 0.05 * u(rng);
	Eigen::Matrix<double, 6, 6> S = Eigen::Matrix<double, 6, 6>::Zero();
	S.topLeftCorner(d, d) = M * M.transpose() + 1e-3 * Eigen::MatrixXd::Identity(d, d);
	return S;
}

/* The last pose's marginal with a prior on the first, from the chain or from the composed factor. */
class Composer : public ::testing::TestWithParam<VariableType>
{
};

TEST_P(Composer, ComposedFactorGivesTheChainsMarginal)
{
	const VariableType type = GetParam();
	const int d = tangentDim(type);
	std::mt19937 rng(17);
	std::vector<Value> steps;
	std::vector<Eigen::Matrix<double, 6, 6>> covariances;
	OdometryComposer composer(type);
	for (int i = 0; i < 6; ++i) {
		steps.push_back(randomStep(type, rng));
		covariances.push_back(randomCovariance(d, rng));
		ASSERT_TRUE(composer.add(steps.back(), covariances.back()));
	}
	EXPECT_EQ(composer.count(), 6);
	const Value origin = type == VariableType::kPose2 ? pose2Value(0.3, -0.2, 0.4)
							  : pose3Value({0.3, -0.2, 0.1}, Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY())));
	Eigen::Matrix<double, 6, 6> priorNoise = Eigen::Matrix<double, 6, 6>::Identity() * 10.0;

	/* The whole chain. */
	IncrementalSmoother chain(SmootherCapacities{16, 16, 1 << 14, 48, 256});
	std::vector<int> ids{*chain.addVariable(type, origin)};
	ASSERT_TRUE(chain.addFactor(priorFactor(ids[0], type, origin, priorNoise)));
	Value current = origin;
	for (std::size_t i = 0; i < steps.size(); ++i) {
		/* Compose the initial value the same way the composer does. */
		OdometryComposer single(type);
		ASSERT_TRUE(single.add(steps[i], covariances[i]));
		Value next;
		if (type == VariableType::kPose2) {
			const double c = std::cos(current[2]), s = std::sin(current[2]);
			next = pose2Value(current[0] + c * steps[i][0] - s * steps[i][1], current[1] + s * steps[i][0] + c * steps[i][1],
					  current[2] + steps[i][2]);
		} else {
			next = pose3Value(translationOf(current) + rotationOf(current) * translationOf(steps[i]),
					  rotationOf(current) * rotationOf(steps[i]));
		}
		ids.push_back(*chain.addVariable(type, next));
		Expected<Factor> f = single.factor(ids[ids.size() - 2], ids.back());
		ASSERT_TRUE(f);
		ASSERT_TRUE(chain.addFactor(*f));
		current = next;
	}
	ASSERT_TRUE(chain.update());
	ASSERT_TRUE(chain.relinearize());

	/* Keyframes only: first and last, linked by the composed factor. */
	IncrementalSmoother keyframes(SmootherCapacities{4, 4, 1 << 12, 24, 64});
	const int first = *keyframes.addVariable(type, origin);
	const int last = *keyframes.addVariable(type, current);
	ASSERT_TRUE(keyframes.addFactor(priorFactor(first, type, origin, priorNoise)));
	Expected<Factor> composed = composer.factor(first, last);
	ASSERT_TRUE(composed);
	ASSERT_TRUE(keyframes.addFactor(*composed));
	ASSERT_TRUE(keyframes.update());
	ASSERT_TRUE(keyframes.relinearize());

	EXPECT_LT((keyframes.value(last) - chain.value(ids.back())).norm(), 1e-9);
	Eigen::Matrix<double, 6, 6> full, reduced;
	ASSERT_TRUE(chain.marginalCovariance(ids.back(), full));
	ASSERT_TRUE(keyframes.marginalCovariance(last, reduced));
	EXPECT_LT((full.topLeftCorner(d, d) - reduced.topLeftCorner(d, d)).norm(), 1e-9 * full.norm())
		<< "chain\n" << full.topLeftCorner(d, d) << "\ncomposed\n" << reduced.topLeftCorner(d, d);
}

INSTANTIATE_TEST_SUITE_P(Poses, Composer, ::testing::Values(VariableType::kPose2, VariableType::kPose3),
			 [](const ::testing::TestParamInfo<VariableType> &test) { return std::string(variableTypeName(test.param)); });

TEST(OdometryComposer, RefusesWhatItCannotCompose)
{
	OdometryComposer composer(VariableType::kPose2);
	EXPECT_FALSE(composer.factor(0, 1)); /* nothing since the keyframe */
	Value bad = pose2Value(1, 0, 0);
	bad[0] = std::nan("");
	EXPECT_FALSE(composer.add(bad, Eigen::Matrix<double, 6, 6>::Identity()));
	OdometryComposer points(VariableType::kPoint3);
	EXPECT_FALSE(points.add(point3Value({1, 0, 0}), Eigen::Matrix<double, 6, 6>::Identity()));
	ASSERT_TRUE(composer.add(pose2Value(1, 0, 0), Eigen::Matrix<double, 6, 6>::Identity() * 0.01));
	composer.reset();
	EXPECT_EQ(composer.count(), 0);
}

} /* namespace */
} /* namespace wayword::smoother */
