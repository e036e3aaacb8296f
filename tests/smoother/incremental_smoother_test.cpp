#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include <Eigen/Dense>

#include "allocation_counter.h"
#include "shared_data.h"
#include "temp_dir.h"
#include "wayword/smoother/dataset_solver.h"
#include "wayword/smoother/incremental_smoother.h"
#include "wayword/smoother/pose_graph_2d.h"

namespace wayword::smoother {
namespace {

#define SKIP_WITHOUT(path) WAYWORD_SKIP_WITHOUT(path)

/* Feeds a dataset pose by pose, as `wayword smooth` does. */
double runIncremental(const Dataset &dataset, const SmootherOptions &options)
{
	DatasetSolver solver(dataset, options);
	for (const std::size_t end : poseSteps(dataset)) {
		EXPECT_TRUE(solver.addMeasurements(end));
		const Status status = solver.smoother().update();
		EXPECT_TRUE(status) << status.toString();
	}
	return solver.chi2();
}

Dataset squareLoop()
{
	test::TempDir dir;
	test::writeText(dir / "loop.txt", test::readText(std::string(WAYWORD_TEST_DATA_DIR) + "/square_loop.txt"));
	Expected<Dataset> dataset = readDataset(dir / "loop.txt");
	EXPECT_TRUE(dataset);
	return *dataset;
}

TEST(IncrementalSmoother, StepsEndWhereANewPoseArrives)
{
	/* Odometry 0-1 | 1-2, landmark | 2-3, closure 3-0, landmark. */
	EXPECT_EQ(poseSteps(squareLoop()), (std::vector<std::size_t>{1, 3, 6}));
}

TEST(IncrementalSmoother, MatchesTheBatchOptimumOnASmallLoop)
{
	const Dataset dataset = squareLoop();
	Estimate2D batch = initialEstimate2D(dataset, dataset.measurements.size());
	ASSERT_TRUE(solveBatch2D(dataset, dataset.measurements.size(), batch));
	const double optimum = chi2(dataset, batch, dataset.measurements.size());
	for (int every : {1, 2, 100})
		for (double background : {0.0, 2e7}) {
			SmootherOptions options;
			options.relinearize_every = every;
			options.background_flops_per_update = background;
			DatasetSolver solver(dataset, options);
			for (const std::size_t end : poseSteps(dataset)) {
				ASSERT_TRUE(solver.addMeasurements(end));
				ASSERT_TRUE(solver.smoother().update());
			}
			ASSERT_TRUE(solver.smoother().relinearize());
			EXPECT_NEAR(solver.chi2(), optimum, 1e-6) << "relinearize every " << every;
			const Value &pose3 = solver.smoother().value(solver.poseVariable(3));
			EXPECT_LT((pose3.head<3>() - batch.poses[3]).norm(), 1e-4);
		}
}

TEST(IncrementalSmoother, ManhattanEndsWithinOnePercentOfTheBatchOptimum)
{
	const std::string path = test::slamDataPath("isam_kaess/manhattanOlson3500.txt");
	SKIP_WITHOUT(path);
	Expected<Dataset> dataset = readDataset(path);
	ASSERT_TRUE(dataset);
	const std::size_t total = dataset->measurements.size();
	Estimate2D batch = initialEstimate2D(*dataset, total);
	Expected<BatchReport> optimum = solveBatch2D(*dataset, total, batch);
	ASSERT_TRUE(optimum);
	const double incremental = runIncremental(*dataset, {});
	EXPECT_LT(incremental, optimum->final_chi2 * 1.01);
	EXPECT_GT(incremental, optimum->final_chi2 * 0.99);
}

TEST(IncrementalSmoother, Sphere400EndsWithinOnePercentOfGaussNewton)
{
	const std::string path = test::slamDataPath("isam_kaess/sphere400.txt");
	SKIP_WITHOUT(path);
	Expected<Dataset> dataset = readDataset(path);
	ASSERT_TRUE(dataset);
	ASSERT_TRUE(dataset->three_d);
	const double incremental = runIncremental(*dataset, {});
	/* Batch: everything at once, relinearised until chi2 settles. */
	DatasetSolver batch(*dataset);
	ASSERT_TRUE(batch.addMeasurements(dataset->measurements.size()));
	double previous = 0.0;
	for (int i = 0; i < 30; ++i) {
		ASSERT_TRUE(batch.smoother().relinearize());
		if (std::abs(batch.chi2() - previous) < 1e-9 * batch.chi2())
			break;
		previous = batch.chi2();
	}
	EXPECT_LT(incremental, batch.chi2() * 1.01);
	EXPECT_GT(incremental, batch.chi2() * 0.99);
}

/* A small 3D scene: a body walking with a camera whose extrinsic is calibrated, seeing points. */
struct Scene3D {
	IncrementalSmoother smoother;
	std::vector<int> poses, points;
	int extrinsic = -1;
	explicit Scene3D(const SmootherOptions &options = {}) : smoother(SmootherCapacities{64, 256, 1 << 16, 96, 512}, options) {}
};

Value bodyAt(int i)
{
	const double yaw = 0.1 * i;
	return pose3Value({0.5 * i, 0.1 * i * i * 0.05, 0.0}, Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())));
}

void buildScene(Scene3D &scene, std::mt19937 &rng)
{
	std::normal_distribution<double> noise(0.0, 0.01);
	IncrementalSmoother &s = scene.smoother;
	const Value extrinsicTruth = pose3Value({0.1, 0.0, 0.2}, Eigen::Quaterniond(Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitX())));
	scene.extrinsic = *s.addVariable(VariableType::kPose3, extrinsicTruth);
	ASSERT_TRUE(s.addFactor(priorFactor(scene.extrinsic, VariableType::kPose3, extrinsicTruth,
					    sqrtInformationFromSigmas({0.01, 0.01, 0.01, 0.01, 0.01, 0.01}))));
	const std::vector<Eigen::Vector3d> landmarks = {{3, 1, 0.5}, {4, -1, 1.0}, {2, 2, -0.3}};
	for (int i = 0; i < 6; ++i) {
		const Value truth = bodyAt(i);
		scene.poses.push_back(*s.addVariable(VariableType::kPose3, truth));
		if (i == 0) {
			ASSERT_TRUE(s.addFactor(priorFactor(scene.poses[0], VariableType::kPose3, truth,
							    sqrtInformationFromSigmas({1e-3, 1e-3, 1e-3, 1e-3, 1e-3, 1e-3}))));
		} else {
			const Value previous = bodyAt(i - 1);
			const Eigen::Quaterniond qp = rotationOf(previous);
			Value z = pose3Value(qp.conjugate() * (translationOf(truth) - translationOf(previous)) +
						     Eigen::Vector3d(noise(rng), noise(rng), noise(rng)),
					     qp.conjugate() * rotationOf(truth));
			ASSERT_TRUE(s.addFactor(betweenFactor(FactorKind::kBetweenPose3, scene.poses[static_cast<std::size_t>(i - 1)],
							      scene.poses.back(), z,
							      sqrtInformationFromSigmas({0.05, 0.05, 0.05, 0.02, 0.02, 0.02}))));
		}
		for (std::size_t l = 0; l < landmarks.size(); ++l) {
			const Eigen::Vector3d inCamera =
				rotationOf(extrinsicTruth).conjugate() *
				(rotationOf(truth).conjugate() * (landmarks[l] - translationOf(truth)) - translationOf(extrinsicTruth));
			if (i == 0)
				scene.points.push_back(*s.addVariable(VariableType::kPoint3, point3Value(landmarks[l] + Eigen::Vector3d(0.1, -0.1, 0.05))));
			ASSERT_TRUE(s.addFactor(cameraPointFactor(scene.poses.back(), scene.extrinsic, scene.points[l],
								  inCamera + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)),
								  sqrtInformationFromSigmas({0.02, 0.02, 0.05}))));
		}
		const Status status = s.update();
		ASSERT_TRUE(status) << status.toString();
	}
}

/* Dense J at the current estimate (all variables, in id order), for an independent covariance. */
Eigen::MatrixXd denseJacobian(const IncrementalSmoother &s, std::vector<int> &offset)
{
	offset.assign(static_cast<std::size_t>(s.variableCount()) + 1, 0);
	for (int v = 0; v < s.variableCount(); ++v)
		offset[static_cast<std::size_t>(v) + 1] = offset[static_cast<std::size_t>(v)] + tangentDim(s.type(v));
	int rows = 0;
	for (int id = 0; id < s.factorCount(); ++id)
		rows += residualDim(s.factor(id));
	Eigen::MatrixXd J = Eigen::MatrixXd::Zero(rows, offset.back());
	int row = 0;
	for (int id = 0; id < s.factorCount(); ++id) {
		const Factor &f = s.factor(id);
		std::array<const Value *, 3> values{};
		for (int k = 0; k < factorArity(f.kind); ++k)
			values[static_cast<std::size_t>(k)] = &s.value(f.variables[static_cast<std::size_t>(k)]);
		ResidualVector r;
		std::array<JacobianBlock, 3> blocks;
		evaluateFactor(f, values, r, &blocks);
		const int d = residualDim(f);
		for (int k = 0; k < factorArity(f.kind); ++k) {
			const int v = f.variables[static_cast<std::size_t>(k)];
			const int dim = tangentDim(s.type(v));
			J.block(row, offset[static_cast<std::size_t>(v)], d, dim) =
				f.sqrt_information.topLeftCorner(d, d) * blocks[static_cast<std::size_t>(k)].topLeftCorner(d, dim);
		}
		row += d;
	}
	return J;
}

TEST(IncrementalSmoother, MarginalCovariancesMatchTheDenseInverse)
{
	std::mt19937 rng(3);
	Scene3D scene;
	buildScene(scene, rng);
	IncrementalSmoother &s = scene.smoother;
	/* Converged, so that R is linearised where the dense reference is evaluated. */
	for (int i = 0; i < 6; ++i)
		ASSERT_TRUE(s.relinearize());
	std::vector<int> offset;
	const Eigen::MatrixXd J = denseJacobian(s, offset);
	const Eigen::MatrixXd covariance = (J.transpose() * J).inverse();
	for (const int v : {scene.poses[3], scene.points[1], scene.extrinsic}) {
		Eigen::Matrix<double, 6, 6> marginal;
		ASSERT_TRUE(s.marginalCovariance(v, marginal));
		const int d = tangentDim(s.type(v));
		const Eigen::MatrixXd expected = covariance.block(offset[static_cast<std::size_t>(v)], offset[static_cast<std::size_t>(v)], d, d);
		EXPECT_LT((marginal.topLeftCorner(d, d) - expected).norm(), 1e-9 * std::max(1.0, expected.norm()));
	}
	Eigen::Matrix<double, 12, 12> joint;
	ASSERT_TRUE(s.jointMarginalCovariance(scene.poses[5], scene.points[0], joint));
	const auto a = static_cast<std::size_t>(scene.poses[5]), b = static_cast<std::size_t>(scene.points[0]);
	EXPECT_LT((joint.block<6, 3>(0, 6) - covariance.block(offset[a], offset[b], 6, 3)).norm(), 1e-9);
	EXPECT_LT((joint.block<3, 3>(6, 6) - covariance.block(offset[b], offset[b], 3, 3)).norm(), 1e-9);
}

TEST(IncrementalSmoother, IncrementalEqualsBatchOnTheCameraScene)
{
	std::mt19937 rng(11);
	SmootherOptions options;
	options.relinearize_every = 2; /* the camera factors are far from linear at the first guess */
	Scene3D incremental(options);
	buildScene(incremental, rng);
	const double before = incremental.smoother.chi2();
	for (int i = 0; i < 6; ++i)
		ASSERT_TRUE(incremental.smoother.relinearize());
	/* Converged Gauss-Newton and the incremental estimate agree within 1 %. */
	EXPECT_LT(before, 1.01 * incremental.smoother.chi2() + 1e-9);
	EXPECT_GT(before, 0.99 * incremental.smoother.chi2() - 1e-9);
}

TEST(IncrementalSmoother, MeasurementsOfOldPosesMayArriveLate)
{
	/* The loop closure 3-0 arrives after pose 5 exists: the estimate must equal the in-order one. */
	auto build = [](bool late) {
		IncrementalSmoother s(SmootherCapacities{16, 32, 1 << 14, 48, 256});
		const Eigen::Matrix<double, 6, 6> R = sqrtInformationFromSigmas({0.1, 0.1, 0.05});
		std::vector<int> p;
		p.push_back(*s.addVariable(VariableType::kPose2, pose2Value(0, 0, 0)));
		EXPECT_TRUE(s.addFactor(priorFactor(p[0], VariableType::kPose2, pose2Value(0, 0, 0), R * 100)));
		for (int i = 1; i < 6; ++i) {
			p.push_back(*s.addVariable(VariableType::kPose2, pose2Value(i, 0, 0)));
			EXPECT_TRUE(s.addFactor(betweenFactor(FactorKind::kBetweenPose2, p[static_cast<std::size_t>(i - 1)], p.back(),
							      pose2Value(1.05, 0.02, 0.01), R)));
			if (!late && i == 3) {
				EXPECT_TRUE(s.addFactor(betweenFactor(FactorKind::kBetweenPose2, p[0], p[3], pose2Value(3, 0, 0), R)));
			}
			EXPECT_TRUE(s.update());
		}
		if (late) {
			EXPECT_TRUE(s.addFactor(betweenFactor(FactorKind::kBetweenPose2, p[0], p[3], pose2Value(3, 0, 0), R)));
			EXPECT_TRUE(s.update());
		}
		EXPECT_TRUE(s.relinearize());
		return s.value(p[5]);
	};
	EXPECT_LT((build(true) - build(false)).norm(), 1e-9);
}

TEST(IncrementalSmoother, RobustKernelResistsAnOutlier)
{
	auto run = [](RobustKernel kernel) {
		IncrementalSmoother s(SmootherCapacities{16, 32, 1 << 14, 48, 256});
		const Eigen::Matrix<double, 6, 6> R = sqrtInformationFromSigmas({0.1, 0.1});
		const int pose = *s.addVariable(VariableType::kPose2, pose2Value(0, 0, 0));
		EXPECT_TRUE(s.addFactor(priorFactor(pose, VariableType::kPose2, pose2Value(0, 0, 0), sqrtInformationFromSigmas({1e-3, 1e-3, 1e-3}))));
		const int point = *s.addVariable(VariableType::kPoint2, point2Value({2, 0}));
		for (int i = 0; i < 5; ++i)
			EXPECT_TRUE(s.addFactor(pointFactor(FactorKind::kPointInPose2, pose, point, point2Value({2.0, 0.0}), R)));
		Factor outlier = pointFactor(FactorKind::kPointInPose2, pose, point, point2Value({7.0, 3.0}), R);
		outlier.kernel = kernel;
		outlier.kernel_width = 2.0;
		EXPECT_TRUE(s.addFactor(outlier));
		EXPECT_TRUE(s.update());
		for (int i = 0; i < 5; ++i)
			EXPECT_TRUE(s.relinearize()); /* iteratively re-weighted */
		return (s.value(point).head<2>() - Eigen::Vector2d(2, 0)).norm();
	};
	const double plain = run(RobustKernel::kNone), cauchy = run(RobustKernel::kCauchy), huber = run(RobustKernel::kHuber);
	EXPECT_GT(plain, 0.9);  /* the outlier pulls the point by a sixth of 5.8 m */
	EXPECT_LT(cauchy, 0.05);
	EXPECT_LT(huber, 0.2);
}

TEST(IncrementalSmoother, BadFactorsAreRejectedAndCounted)
{
	IncrementalSmoother s(SmootherCapacities{4, 8, 1 << 12, 24, 64});
	const Eigen::Matrix<double, 6, 6> R = sqrtInformationFromSigmas({0.1, 0.1, 0.1});
	const int a = *s.addVariable(VariableType::kPose2, pose2Value(0, 0, 0));
	Expected<int> unknown = s.addFactor(betweenFactor(FactorKind::kBetweenPose2, a, 7, pose2Value(1, 0, 0), R));
	ASSERT_FALSE(unknown);
	EXPECT_NE(unknown.status().message().find("variable 7, which does not exist"), std::string::npos);
	const int l = *s.addVariable(VariableType::kPoint2, point2Value({1, 1}));
	Expected<int> wrongType = s.addFactor(betweenFactor(FactorKind::kBetweenPose2, a, l, pose2Value(1, 0, 0), R));
	ASSERT_FALSE(wrongType);
	EXPECT_NE(wrongType.status().message().find("needs a Pose2"), std::string::npos);
	Factor nanNoise = betweenFactor(FactorKind::kBetweenPose2, a, a, pose2Value(1, 0, 0), R);
	EXPECT_FALSE(s.addFactor(nanNoise)); /* the same variable twice */
	EXPECT_EQ(s.stats().rejected_factors, 3u);
	EXPECT_FALSE(s.addVariable(VariableType::kPose2, pose2Value(std::nan(""), 0, 0)));
	/* Capacity: two more variables fit, the fifth does not. */
	EXPECT_TRUE(s.addVariable(VariableType::kPose2, pose2Value(0, 0, 0)));
	EXPECT_TRUE(s.addVariable(VariableType::kPose2, pose2Value(0, 0, 0)));
	Expected<int> full = s.addVariable(VariableType::kPose2, pose2Value(0, 0, 0));
	ASSERT_FALSE(full);
	EXPECT_EQ(full.status().code(), StatusCode::kResourceExhausted);
}

TEST(IncrementalSmoother, AnUndeterminedVariableWaitsForMoreFactors)
{
	IncrementalSmoother s(SmootherCapacities{8, 16, 1 << 12, 24, 64});
	const int pose = *s.addVariable(VariableType::kPose2, pose2Value(0, 0, 0));
	ASSERT_TRUE(s.addFactor(priorFactor(pose, VariableType::kPose2, pose2Value(0, 0, 0), sqrtInformationFromSigmas({0.1, 0.1, 0.1}))));
	ASSERT_TRUE(s.update());
	/* A wall (Line2, two unknowns) measured once is determined; a Pose3 by one point is not. */
	const int body = *s.addVariable(VariableType::kPose3, pose3Value({0, 0, 0}, Eigen::Quaterniond::Identity()));
	const int extrinsic = *s.addVariable(VariableType::kPose3, pose3Value({0, 0, 0}, Eigen::Quaterniond::Identity()));
	const int point = *s.addVariable(VariableType::kPoint3, point3Value({2, 0, 0}));
	ASSERT_TRUE(s.addFactor(priorFactor(body, VariableType::kPose3, s.value(body), sqrtInformationFromSigmas({0.1, 0.1, 0.1, 0.1, 0.1, 0.1}))));
	ASSERT_TRUE(s.addFactor(cameraPointFactor(body, extrinsic, point, {2, 0, 0}, sqrtInformationFromSigmas({0.1, 0.1, 0.1}))));
	const Status waiting = s.update();
	ASSERT_FALSE(waiting);
	EXPECT_EQ(waiting.code(), StatusCode::kFailedPrecondition);
	EXPECT_NE(waiting.message().find("Pose3) has 3 of the 6"), std::string::npos) << waiting.message();
	/* With its calibration prior the extrinsic is determined and everything folds in. */
	ASSERT_TRUE(s.addFactor(priorFactor(extrinsic, VariableType::kPose3, s.value(extrinsic),
					    sqrtInformationFromSigmas({0.01, 0.01, 0.01, 0.01, 0.01, 0.01}))));
	const Status ok = s.update();
	EXPECT_TRUE(ok) << ok.toString();
	EXPECT_TRUE(s.isPlaced(point));
	EXPECT_TRUE(s.value(point).allFinite());
}

TEST(IncrementalSmoother, DegenerateMeasurementsAreRejectedNotNaN)
{
	IncrementalSmoother s(SmootherCapacities{8, 16, 1 << 12, 24, 64});
	const int body = *s.addVariable(VariableType::kPose3, pose3Value({0, 0, 0}, Eigen::Quaterniond::Identity()));
	ASSERT_TRUE(s.addFactor(priorFactor(body, VariableType::kPose3, s.value(body), sqrtInformationFromSigmas({0.1, 0.1, 0.1, 0.1, 0.1, 0.1}))));
	ASSERT_TRUE(s.update());
	/* An extrinsic seen only through two points on one line: its roll about that line is unobservable. */
	const int extrinsic = *s.addVariable(VariableType::kPose3, pose3Value({0, 0, 0}, Eigen::Quaterniond::Identity()));
	const int near = *s.addVariable(VariableType::kPoint3, point3Value({1, 0, 0}));
	const int far = *s.addVariable(VariableType::kPoint3, point3Value({3, 0, 0}));
	for (const int point : {near, far}) {
		ASSERT_TRUE(s.addFactor(priorFactor(point, VariableType::kPoint3, s.value(point), sqrtInformationFromSigmas({0.01, 0.01, 0.01}))));
		ASSERT_TRUE(s.addFactor(cameraPointFactor(body, extrinsic, point, s.value(point).head<3>(), sqrtInformationFromSigmas({0.1, 0.1, 0.1}))));
	}
	const Status degenerate = s.update();
	ASSERT_FALSE(degenerate);
	EXPECT_EQ(degenerate.code(), StatusCode::kFailedPrecondition);
	EXPECT_GT(s.stats().rejected_factors, 0u);
	EXPECT_TRUE(s.value(body).allFinite());
	/* The smoother carries on. */
	const int next = *s.addVariable(VariableType::kPose3, pose3Value({1, 0, 0}, Eigen::Quaterniond::Identity()));
	ASSERT_TRUE(s.addFactor(betweenFactor(FactorKind::kBetweenPose3, body, next, s.value(next), sqrtInformationFromSigmas({0.1, 0.1, 0.1, 0.1, 0.1, 0.1}))));
	EXPECT_TRUE(s.update());
	EXPECT_TRUE(s.relinearize());
	EXPECT_TRUE(s.value(next).allFinite());
}

TEST(IncrementalSmoother, AFullArenaIsAnErrorNotACrash)
{
	/* Room for a handful of rows only. */
	IncrementalSmoother s(SmootherCapacities{64, 128, 200, 24, 64}, SmootherOptions{1, 8, 4.0, 1e-6, 0.0, 0.0});
	const Eigen::Matrix<double, 6, 6> R = sqrtInformationFromSigmas({0.1, 0.1, 0.1});
	int previous = *s.addVariable(VariableType::kPose2, pose2Value(0, 0, 0));
	ASSERT_TRUE(s.addFactor(priorFactor(previous, VariableType::kPose2, pose2Value(0, 0, 0), R)));
	Status status = Status::ok();
	for (int i = 1; i < 60 && status; ++i) {
		const int v = *s.addVariable(VariableType::kPose2, pose2Value(i, 0, 0));
		ASSERT_TRUE(s.addFactor(betweenFactor(FactorKind::kBetweenPose2, previous, v, pose2Value(1, 0, 0), R)));
		status = s.update();
		previous = v;
	}
	ASSERT_FALSE(status);
	EXPECT_EQ(status.code(), StatusCode::kResourceExhausted);
	EXPECT_NE(status.message().find("nonzeros capacity"), std::string::npos) << status.message();
}

/*
 * A Manhattan-like walk: laps of a 10 x 10 square, each pose closing a loop to the
 * same corner of the previous lap, with odometry noise. Exercises folds, fill
 * rebuilds, background rebuilds and compactions.
 */
void walkLaps(IncrementalSmoother &s, int steps, std::mt19937 &rng, std::vector<int> &poses, bool count, std::uint64_t &allocations)
{
	std::normal_distribution<double> noise(0.0, 0.02);
	const Eigen::Matrix<double, 6, 6> R = sqrtInformationFromSigmas({0.05, 0.05, 0.02});
	constexpr int kLap = 40;
	auto truth = [](int i) {
		const int side = (i / 10) % 4, along = i % 10;
		const double x[4] = {static_cast<double>(along), 10.0, 10.0 - along, 0.0};
		const double y[4] = {0.0, static_cast<double>(along), 10.0, 10.0 - along};
		return pose2Value(x[side], y[side], side * M_PI / 2);
	};
	auto relative = [](const Value &a, const Value &b) {
		const double c = std::cos(a[2]), sn = std::sin(a[2]);
		const double dx = b[0] - a[0], dy = b[1] - a[1];
		return pose2Value(c * dx + sn * dy, -sn * dx + c * dy, b[2] - a[2]);
	};
	for (int step = 0; step < steps; ++step) {
		test::AllocationScope scope;
		const int i = static_cast<int>(poses.size());
		if (i == 0) {
			poses.push_back(*s.addVariable(VariableType::kPose2, truth(0)));
			ASSERT_TRUE(s.addFactor(priorFactor(poses[0], VariableType::kPose2, truth(0), R * 100)));
		} else {
			Value z = relative(truth(i - 1), truth(i));
			z[0] += noise(rng);
			z[1] += noise(rng);
			const Value initial = truth(i);
			poses.push_back(*s.addVariable(VariableType::kPose2, initial));
			ASSERT_TRUE(s.addFactor(betweenFactor(FactorKind::kBetweenPose2, poses[static_cast<std::size_t>(i - 1)], poses.back(), z, R)));
			if (i >= kLap && i % 3 == 0) {
				ASSERT_TRUE(s.addFactor(betweenFactor(FactorKind::kBetweenPose2, poses[static_cast<std::size_t>(i - kLap)],
								      poses.back(), relative(truth(i - kLap), truth(i)), R)));
			}
		}
		const Status status = s.update();
		ASSERT_TRUE(status) << status.toString();
		Eigen::Matrix<double, 6, 6> covariance;
		ASSERT_TRUE(s.marginalCovariance(poses.back(), covariance));
		if (count)
			allocations += scope.allocations();
	}
}

TEST(IncrementalSmoother, UpdatesAllocateNothingAfterConstruction)
{
	for (const double background : {0.0, 1e5}) {
		SmootherOptions options;
		options.relinearize_every = 25;
		options.background_flops_per_update = background;
		options.sync_rebuild_flops = background > 0.0 ? 1e3 : 0.0; /* force the background path */
		/* A small arena, so that compactions happen too. */
		IncrementalSmoother s(SmootherCapacities{800, 1600, 60000, 48, 1200}, options);
		std::mt19937 rng(5);
		std::vector<int> poses;
		poses.reserve(800);
		std::uint64_t allocations = 0;
		walkLaps(s, 600, rng, poses, true, allocations);
		EXPECT_EQ(allocations, 0u) << "background " << background;
		EXPECT_GT(s.stats().relinearizations, 10u);
		EXPECT_GT(s.stats().compactions, 0u);
		if (background > 0.0) {
			EXPECT_GT(s.stats().background_rebuilds, 0u);
		}
		EXPECT_LT(s.chi2(), 3.0 * s.factorCount()); /* a sane optimum: about one per residual row */
	}
}

TEST(DatasetSolver, ReadsTheGtsamVictoriaParkCovariances)
{
	const std::string gtsamPath = test::slamDataPath("gtsam/victoria_park.txt");
	const std::string isamPath = test::slamDataPath("isam_kaess/victoriaPark.txt");
	SKIP_WITHOUT(gtsamPath);
	SKIP_WITHOUT(isamPath);
	Expected<Dataset> gtsam = readDataset(gtsamPath, NoiseConvention::kCovariance);
	Expected<Dataset> isam = readDataset(isamPath);
	ASSERT_TRUE(gtsam) << gtsam.status().toString();
	ASSERT_TRUE(isam);
	ASSERT_EQ(gtsam->measurements.size(), isam->measurements.size());
	/* Odometry covariance 1e-4 is square-root information 100, as the iSAM file writes it. */
	EXPECT_NEAR(gtsam->measurements[0].sqrt_information(0, 0), 100.0, 1e-9);
	EXPECT_NEAR(isam->measurements[0].sqrt_information(0, 0), 100.0, 1e-6);
}

TEST(DatasetSolver, WritesG2oVertices)
{
	const Dataset dataset = squareLoop();
	DatasetSolver solver(dataset);
	ASSERT_TRUE(solver.addMeasurements(dataset.measurements.size()));
	ASSERT_TRUE(solver.smoother().update());
	test::TempDir dir;
	ASSERT_TRUE(solver.writeG2o(dir / "out.g2o"));
	const std::string text = test::readText(dir / "out.g2o");
	EXPECT_EQ(text.rfind("VERTEX_SE2 0 ", 0), 0u);
	EXPECT_NE(text.find("VERTEX_XY 4 "), std::string::npos);
}

} /* namespace */
} /* namespace wayword::smoother */
