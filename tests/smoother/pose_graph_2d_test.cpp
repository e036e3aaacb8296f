#include <gtest/gtest.h>

#include <filesystem>

#include "temp_dir.h"
#include "wayword/smoother/pose_graph_2d.h"

namespace wayword::smoother {
namespace {

/* Central differences, with angle wrapping in the residual taken care of by small steps. */
template<int Rows, int Cols, typename F>
Eigen::Matrix<double, Rows, Cols> numericJacobian(F f, const Eigen::Matrix<double, Cols, 1> &x)
{
	Eigen::Matrix<double, Rows, Cols> J;
	const double h = 1e-6;
	for (int c = 0; c < Cols; ++c) {
		Eigen::Matrix<double, Cols, 1> plus = x, minus = x;
		plus[c] += h;
		minus[c] -= h;
		J.col(c) = (f(plus) - f(minus)) / (2 * h);
	}
	return J;
}

TEST(PoseGraph2D, BetweenJacobiansMatchNumericalDifferentiation)
{
	const Eigen::Vector3d pi(1.0, -2.0, 0.7), pj(3.5, 0.5, 2.9), z(2.0, 1.0, 2.1);
	Eigen::Matrix3d Ji, Jj;
	betweenResidual(pi, pj, z, &Ji, &Jj);
	const auto numericI = numericJacobian<3, 3>([&](const Eigen::Vector3d &x) { return betweenResidual(x, pj, z); }, pi);
	const auto numericJ = numericJacobian<3, 3>([&](const Eigen::Vector3d &x) { return betweenResidual(pi, x, z); }, pj);
	EXPECT_LT((Ji - numericI).norm(), 1e-6);
	EXPECT_LT((Jj - numericJ).norm(), 1e-6);
}

TEST(PoseGraph2D, PointJacobiansMatchNumericalDifferentiation)
{
	const Eigen::Vector3d pi(0.4, 1.5, -2.2);
	const Eigen::Vector2d l(4.0, -1.0), z(1.0, 2.0);
	Eigen::Matrix<double, 2, 3> Ji;
	Eigen::Matrix2d Jl;
	pointResidual(pi, l, z, &Ji, &Jl);
	const auto numericI = numericJacobian<2, 3>([&](const Eigen::Vector3d &x) { return pointResidual(x, l, z); }, pi);
	const auto numericL = numericJacobian<2, 2>([&](const Eigen::Vector2d &x) { return pointResidual(pi, x, z); }, l);
	EXPECT_LT((Ji - numericI).norm(), 1e-6);
	EXPECT_LT((Jl - numericL).norm(), 1e-6);
}

TEST(PoseGraph2D, ResidualIsZeroForAnExactMeasurement)
{
	const Eigen::Vector3d pi(1.0, 2.0, 0.5);
	const Eigen::Vector3d z(1.0, 0.5, 0.25);
	const Eigen::Vector3d pj(pi.x() + std::cos(0.5) * 1.0 - std::sin(0.5) * 0.5,
				 pi.y() + std::sin(0.5) * 1.0 + std::cos(0.5) * 0.5, 0.75);
	EXPECT_LT(betweenResidual(pi, pj, z).norm(), 1e-12);
	EXPECT_NEAR(std::abs(wrapAngle(3 * M_PI)), M_PI, 1e-12);
	EXPECT_NEAR(wrapAngle(0.25 + 4 * M_PI), 0.25, 1e-12);
}

TEST(PoseGraph2D, BatchSolvesAnExactLoopToZero)
{
	/* A square loop with a consistent closure: the optimum has chi2 = 0. */
	test::TempDir dir;
	test::writeText(dir / "square.txt",
			"ODOMETRY 0 1 1 0 1.5707963267948966 10 0 0 10 0 10\n"
			"ODOMETRY 1 2 1 0 1.5707963267948966 10 0 0 10 0 10\n"
			"ODOMETRY 2 3 1 0 1.5707963267948966 10 0 0 10 0 10\n"
			"EDGE2 3 0 1 0 1.5707963267948966 10 0 0 10 0 10\n"
			"LANDMARK 0 0 0.5 0.5 10 0 10\n"
			"LANDMARK 2 0 0.5 0.5 10 0 10\n");
	Expected<Dataset> dataset = readDataset(dir / "square.txt");
	ASSERT_TRUE(dataset) << dataset.status().toString();
	Estimate2D estimate = initialEstimate2D(*dataset, dataset->measurements.size());
	/* Disturb the initial guess so there is work to do. */
	estimate.poses[2] += Eigen::Vector3d(0.3, -0.2, 0.1);
	Expected<BatchReport> report = solveBatch2D(*dataset, dataset->measurements.size(), estimate);
	ASSERT_TRUE(report) << report.status().toString();
	EXPECT_GT(report->initial_chi2, 1.0);
	EXPECT_LT(report->final_chi2, 1e-12);
	EXPECT_NEAR(estimate.poses[2].x(), 1.0, 1e-6);
	EXPECT_NEAR(estimate.poses[2].y(), 1.0, 1e-6);
	EXPECT_NEAR(estimate.landmarks[0].x(), 0.5, 1e-6);
}

TEST(PoseGraph2D, ManhattanBatchReachesAStableOptimum)
{
	const std::string path = std::string(WAYWORD_SHARED_DATA_DIR) + "/slam/isam_kaess/manhattanOlson3500.txt";
	if (!std::filesystem::exists(path))
		GTEST_SKIP() << path << " is absent: the shared SLAM datasets are not on this machine";
	Expected<Dataset> dataset = readDataset(path);
	ASSERT_TRUE(dataset);
	Estimate2D estimate = initialEstimate2D(*dataset, dataset->measurements.size());
	Expected<BatchReport> report = solveBatch2D(*dataset, dataset->measurements.size(), estimate);
	ASSERT_TRUE(report);
	EXPECT_GT(report->initial_chi2, 10 * report->final_chi2);
	/* Running again from the optimum changes nothing: it is a minimum. */
	Expected<BatchReport> again = solveBatch2D(*dataset, dataset->measurements.size(), estimate);
	ASSERT_TRUE(again);
	EXPECT_NEAR(again->final_chi2, report->final_chi2, 1e-6 * report->final_chi2);
}

} /* namespace */
} /* namespace wayword::smoother */

