#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "wayword/smoother/factors.h"

namespace wayword::smoother {
namespace {

Value randomValue(VariableType type, std::mt19937 &rng)
{
	std::uniform_real_distribution<double> u(-2.0, 2.0);
	switch (type) {
	case VariableType::kPose2: return pose2Value(u(rng), u(rng), 0.7 * u(rng));
	case VariableType::kPoint2: return point2Value({u(rng) + 4.0, u(rng)});
	case VariableType::kPose3: {
		const Eigen::Vector3d axis = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
		return pose3Value({u(rng), u(rng), u(rng)}, Eigen::Quaterniond(Eigen::AngleAxisd(0.6 * u(rng), axis)));
	}
	case VariableType::kPoint3: return point3Value({u(rng) + 5.0, u(rng), u(rng)});
	case VariableType::kLine2: return line2Value(0.5 * u(rng) + 0.3, 6.0 + u(rng));
	}
	return Value::Zero();
}

/* dr/d(tangent) by central differences through the retraction. */
JacobianBlock numericJacobian(const Factor &f, std::array<Value, 3> values, int slot)
{
	const double h = 1e-6;
	const VariableType type = requiredType(f, slot);
	JacobianBlock J = JacobianBlock::Zero();
	for (int i = 0; i < tangentDim(type); ++i) {
		double step[6] = {0, 0, 0, 0, 0, 0};
		step[i] = h;
		std::array<Value, 3> plus = values, minus = values;
		plus[static_cast<std::size_t>(slot)] = retract(type, values[static_cast<std::size_t>(slot)], step);
		step[i] = -h;
		minus[static_cast<std::size_t>(slot)] = retract(type, values[static_cast<std::size_t>(slot)], step);
		ResidualVector rp, rm;
		evaluateFactor(f, {&plus[0], &plus[1], &plus[2]}, rp, nullptr);
		evaluateFactor(f, {&minus[0], &minus[1], &minus[2]}, rm, nullptr);
		J.col(i) = (rp - rm) / (2 * h);
	}
	return J;
}

Factor makeFactor(FactorKind kind, std::mt19937 &rng, VariableType priorType = VariableType::kPose2)
{
	Factor f;
	f.kind = kind;
	f.prior_type = priorType;
	f.variables = {0, 1, 2};
	f.sqrt_information = Eigen::Matrix<double, 6, 6>::Identity();
	f.drift_distance = 0.8;
	f.decay = 0.9;
	/* A measurement of the right type, not exactly consistent with the values. */
	if (kind == FactorKind::kPrior)
		f.z = randomValue(priorType, rng);
	else if (kind == FactorKind::kBetweenPose2)
		f.z = randomValue(VariableType::kPose2, rng);
	else if (kind == FactorKind::kBetweenPose3 || kind == FactorKind::kDriftingBetweenPose3)
		f.z = randomValue(VariableType::kPose3, rng);
	else if (kind == FactorKind::kWallLine2)
		f.z = line2Value(0.2, 3.0);
	else
		f.z = point3Value({1.0, 0.2, 0.1});
	return f;
}

struct Case {
	FactorKind kind;
	VariableType prior;
};

class FactorJacobians : public ::testing::TestWithParam<Case>
{
};

TEST_P(FactorJacobians, MatchCentralDifferences)
{
	std::mt19937 rng(7);
	for (int trial = 0; trial < 20; ++trial) {
		const Factor f = makeFactor(GetParam().kind, rng, GetParam().prior);
		std::array<Value, 3> values{};
		for (int k = 0; k < factorArity(f.kind); ++k)
			values[static_cast<std::size_t>(k)] = randomValue(requiredType(f, k), rng);
		ResidualVector r;
		std::array<JacobianBlock, 3> J;
		evaluateFactor(f, {&values[0], &values[1], &values[2]}, r, &J);
		ASSERT_TRUE(r.allFinite());
		for (int k = 0; k < factorArity(f.kind); ++k) {
			const JacobianBlock numeric = numericJacobian(f, values, k);
			const int rows = residualDim(f), cols = tangentDim(requiredType(f, k));
			EXPECT_LT((J[static_cast<std::size_t>(k)].topLeftCorner(rows, cols) - numeric.topLeftCorner(rows, cols)).norm(), 1e-5)
				<< factorKindName(f.kind) << " slot " << k << " trial " << trial << "\nanalytic\n"
				<< J[static_cast<std::size_t>(k)].topLeftCorner(rows, cols) << "\nnumeric\n"
				<< numeric.topLeftCorner(rows, cols);
		}
	}
}

INSTANTIATE_TEST_SUITE_P(
	AllKinds, FactorJacobians,
	::testing::Values(Case{FactorKind::kPrior, VariableType::kPose2}, Case{FactorKind::kPrior, VariableType::kPose3},
			  Case{FactorKind::kPrior, VariableType::kPoint3}, Case{FactorKind::kPrior, VariableType::kLine2},
			  Case{FactorKind::kBetweenPose2, {}}, Case{FactorKind::kBetweenPose3, {}},
			  Case{FactorKind::kPointInPose2, {}}, Case{FactorKind::kPointInPose3, {}},
			  Case{FactorKind::kRangeBearing2, {}}, Case{FactorKind::kRangeBearing3, {}},
			  Case{FactorKind::kCameraPoint3, {}}, Case{FactorKind::kWallLine2, {}},
			  Case{FactorKind::kDriftingBetweenPose3, {}}, Case{FactorKind::kBetweenPoint3, {}}),
	[](const ::testing::TestParamInfo<Case> &test) {
		std::string name = factorKindName(test.param.kind);
		if (test.param.kind == FactorKind::kPrior)
			name += std::string("_") + variableTypeName(test.param.prior);
		for (char &c : name)
			if (!std::isalnum(static_cast<unsigned char>(c)))
				c = '_';
		return name;
	});

TEST(Factors, ResidualsVanishForExactMeasurements)
{
	const Value a = pose3Value({1, 2, 3}, Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 0.5).normalized())));
	const Value b = pose3Value({-1, 0.5, 2}, Eigen::Quaterniond(Eigen::AngleAxisd(-0.9, Eigen::Vector3d(0, 1, 1).normalized())));
	/* z = a^-1 b */
	const Eigen::Quaterniond qa = rotationOf(a);
	const Value z = pose3Value(qa.conjugate() * (translationOf(b) - translationOf(a)), qa.conjugate() * rotationOf(b));
	Factor between = betweenFactor(FactorKind::kBetweenPose3, 0, 1, z, Eigen::Matrix<double, 6, 6>::Identity());
	ResidualVector r;
	evaluateFactor(between, {&a, &b, nullptr}, r, nullptr);
	EXPECT_LT(r.norm(), 1e-12);

	/* A camera 10 cm ahead of the body, looking along its x axis, sees a point 2 m ahead. */
	const Value body = pose3Value({0, 0, 0}, Eigen::Quaterniond::Identity());
	const Value extrinsic = pose3Value({0.1, 0, 0}, Eigen::Quaterniond::Identity());
	const Value point = point3Value({2.1, 0, 0});
	Factor camera = cameraPointFactor(0, 1, 2, {2.0, 0, 0}, Eigen::Matrix<double, 6, 6>::Identity());
	evaluateFactor(camera, {&body, &extrinsic, &point}, r, nullptr);
	EXPECT_LT(r.head<3>().norm(), 1e-12);

	/* A wall x = 3 (phi 0, rho 3) seen from (1, 0) facing +y: phi -pi/2, rho 2. */
	const Value pose = pose2Value(1, 0, M_PI / 2);
	const Value wall = line2Value(0.0, 3.0);
	Factor line = wallLineFactor(0, 1, -M_PI / 2, 2.0, Eigen::Matrix<double, 6, 6>::Identity());
	evaluateFactor(line, {&pose, &wall, nullptr}, r, nullptr);
	EXPECT_LT(r.head<2>().norm(), 1e-12);

	/* Range and bearing of (3, 4) from the origin. */
	const Value origin = pose2Value(0, 0, 0);
	const Value landmark = point2Value({3, 4});
	Factor rb = pointFactor(FactorKind::kRangeBearing2, 0, 1, point2Value({5.0, std::atan2(4.0, 3.0)}),
				Eigen::Matrix<double, 6, 6>::Identity());
	evaluateFactor(rb, {&origin, &landmark, nullptr}, r, nullptr);
	EXPECT_LT(r.head<2>().norm(), 1e-12);
}

TEST(Factors, Pose3RotationResidualIsTwiceTheQuaternionVector)
{
	const Value a = pose3Value({0, 0, 0}, Eigen::Quaterniond::Identity());
	const Value b = pose3Value({0, 0, 0}, Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ())));
	Factor f = betweenFactor(FactorKind::kBetweenPose3, 0, 1, a, Eigen::Matrix<double, 6, 6>::Identity());
	ResidualVector r;
	evaluateFactor(f, {&a, &b, nullptr}, r, nullptr);
	EXPECT_NEAR(r[5], 2.0 * std::sin(0.25), 1e-12);
	/* The same rotation by the other quaternion sign gives the same residual (q.w >= 0). */
	Value flipped = b;
	flipped.tail<4>() *= -1.0;
	ResidualVector r2;
	evaluateFactor(f, {&a, &flipped, nullptr}, r2, nullptr);
	EXPECT_LT((r - r2).norm(), 1e-12);
}

TEST(Factors, RobustWeightsDownWeightLargeResiduals)
{
	Factor f;
	f.kernel = RobustKernel::kHuber;
	f.kernel_width = 1.0;
	EXPECT_DOUBLE_EQ(robustWeight(f, 0.25), 1.0);
	EXPECT_DOUBLE_EQ(robustWeight(f, 16.0), 0.25);
	f.kernel = RobustKernel::kCauchy;
	EXPECT_DOUBLE_EQ(robustWeight(f, 3.0), 0.25);
	f.kernel = RobustKernel::kNone;
	EXPECT_DOUBLE_EQ(robustWeight(f, 1e6), 1.0);
}

TEST(Factors, ValidationNamesWhatIsWrong)
{
	Factor f = betweenFactor(FactorKind::kBetweenPose2, 0, 1, pose2Value(1, 0, 0), sqrtInformationFromSigmas({0.1, 0.1, 0.05}));
	EXPECT_TRUE(validateFactor(f));

	Factor nan = f;
	nan.z[0] = std::nan("");
	EXPECT_NE(validateFactor(nan).message().find("non-finite measurement"), std::string::npos);

	Factor notPd = f;
	notPd.sqrt_information(2, 2) = 0.0;
	EXPECT_NE(validateFactor(notPd).message().find("not positive definite"), std::string::npos);

	Factor lower = f;
	lower.sqrt_information(1, 0) = 0.5;
	EXPECT_NE(validateFactor(lower).message().find("upper triangular"), std::string::npos);

	Factor unset = f;
	unset.variables[1] = -1;
	EXPECT_FALSE(validateFactor(unset));

	Factor quaternion = betweenFactor(FactorKind::kBetweenPose3, 0, 1, Value::Zero(), Eigen::Matrix<double, 6, 6>::Identity());
	EXPECT_NE(validateFactor(quaternion).message().find("unit quaternion"), std::string::npos);

	Factor kernel = f;
	kernel.kernel = RobustKernel::kHuber;
	kernel.kernel_width = -1.0;
	EXPECT_FALSE(validateFactor(kernel));

	const Value identity = pose3Value(Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());
	Factor walked = driftingBetweenFactor(0, 1, 2, identity, 1.0, Eigen::Matrix<double, 6, 6>::Identity());
	EXPECT_TRUE(validateFactor(walked));
	walked.drift_distance = -0.5;
	EXPECT_NE(validateFactor(walked).message().find("distance walked"), std::string::npos);
	walked.drift_distance = std::nan("");
	EXPECT_FALSE(validateFactor(walked));
	walked.drift_distance = 1.0;
	walked.variables[2] = -1;
	EXPECT_FALSE(validateFactor(walked));
}

TEST(Factors, DriftingBetweenSeesTheDriftGatheredOnTheStep)
{
	/* Two poses 2 m apart; an odometry drifting 1 cm east and 2 cm south per metre walked. */
	const Value a = pose3Value({1, 2, 0}, Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ())));
	const Value b = pose3Value({1, 4, 0}, Eigen::Quaterniond(Eigen::AngleAxisd(0.9, Eigen::Vector3d::UnitZ())));
	const Value rate = point3Value({0.01, -0.02, 0.0});
	const double walked = 2.0;
	const Eigen::Quaterniond qa = rotationOf(a);
	const Eigen::Vector3d seen = translationOf(b) + walked * rate.head<3>();
	const Value z = pose3Value(qa.conjugate() * (seen - translationOf(a)), qa.conjugate() * rotationOf(b));
	ResidualVector r;
	const Factor drifting = driftingBetweenFactor(0, 1, 2, z, walked, Eigen::Matrix<double, 6, 6>::Identity());
	evaluateFactor(drifting, {&a, &b, &rate}, r, nullptr);
	EXPECT_LT(r.norm(), 1e-12);
	/* Without the rate the same measurement is off by the 4.5 cm gathered. */
	const Factor plain = betweenFactor(FactorKind::kBetweenPose3, 0, 1, z, Eigen::Matrix<double, 6, 6>::Identity());
	evaluateFactor(plain, {&a, &b, nullptr}, r, nullptr);
	EXPECT_NEAR(r.head<3>().norm(), walked * rate.head<3>().norm(), 1e-9);

	/* The rate walks and reverts: b - decay * a. */
	const Value next = point3Value({0.010, -0.019, 0.0});
	Factor walk = betweenFactor(FactorKind::kBetweenPoint3, 0, 1, point3Value({0.002, -0.003, 0.0}), Eigen::Matrix<double, 6, 6>::Identity());
	walk.decay = 0.8;
	evaluateFactor(walk, {&rate, &next, nullptr}, r, nullptr);
	EXPECT_LT(r.head<3>().norm(), 1e-12);
	EXPECT_TRUE(validateFactor(walk));
	walk.decay = 0.0;
	EXPECT_NE(validateFactor(walk).message().find("decay"), std::string::npos);
	walk.decay = 1.5;
	EXPECT_FALSE(validateFactor(walk));
}

TEST(Factors, NoiseFromCovarianceAndInformation)
{
	Eigen::Matrix2d covariance;
	covariance << 4.0, 1.0, 1.0, 2.0;
	Expected<Eigen::Matrix<double, 6, 6>> R = sqrtInformationFromCovariance(covariance);
	ASSERT_TRUE(R);
	const Eigen::Matrix2d Rs = R->topLeftCorner<2, 2>();
	EXPECT_LT((Rs.transpose() * Rs - covariance.inverse()).norm(), 1e-12);
	EXPECT_FALSE(sqrtInformationFromCovariance(-covariance));
	Eigen::Matrix2d asymmetric = covariance;
	asymmetric(0, 1) = 3.0;
	EXPECT_FALSE(sqrtInformationFromInformation(asymmetric));
}

} /* namespace */
} /* namespace wayword::smoother */
