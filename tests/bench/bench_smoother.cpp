// bench_smoother: one SLAM dataset, one solver, one line of figures, so that each
// solver's peak memory is its own process's. Solvers:
//   wayword        our incremental smoother, one update per new pose (as a robot)
//   wayword-batch  our factorisation, relinearised to convergence (Gauss-Newton)
//   ceres-batch    Ceres (SPARSE_NORMAL_CHOLESKY, SuiteSparse, one thread), all at once
//   ceres-every    Ceres as an incremental peer: the same steps, re-solved every N poses
// Ceres minimises the same residuals (translation, then rotation; 2 vec(q) in 3D) with
// the same square-root information, so its chi2 (twice its final cost) compares.
// tests/bench/run_smoother_bench.sh runs the whole table for docs/BENCHMARKS.md.

#include <sys/resource.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include <ceres/ceres.h>

#include "wayword/smoother/dataset_solver.h"

namespace {

using wayword::smoother::Dataset;
using wayword::smoother::Measurement;
using wayword::smoother::MeasurementKind;

double now()
{
	return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double peakRssMb()
{
	struct rusage usage {};
	getrusage(RUSAGE_SELF, &usage);
	return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

struct StepTimes {
	std::vector<double> ms;
	void add(double seconds) { ms.push_back(seconds * 1e3); }
	double quantile(double q)
	{
		if (ms.empty())
			return 0.0;
		std::vector<double> sorted = ms;
		std::sort(sorted.begin(), sorted.end());
		return sorted[static_cast<std::size_t>(q * static_cast<double>(sorted.size() - 1))];
	}
};

template<typename T>
T normalizeAngle(const T &a)
{
	const T twoPi(2.0 * M_PI);
	return a - twoPi * ceres::floor((a + T(M_PI)) / twoPi);
}

/* 2D between: (R_i^T (t_j - t_i) - z_t, wrap(theta_j - theta_i - z_theta)), whitened. */
struct Between2 {
	Between2(const Measurement &m) : z(m.z.head<3>()), R(m.sqrt_information.topLeftCorner<3, 3>()) {}
	template<typename T>
	bool operator()(const T *a, const T *b, T *residual) const
	{
		const T c = ceres::cos(a[2]), s = ceres::sin(a[2]);
		const T dx = b[0] - a[0], dy = b[1] - a[1];
		T r[3] = {c * dx + s * dy - T(z[0]), -s * dx + c * dy - T(z[1]), normalizeAngle(b[2] - a[2] - T(z[2]))};
		for (int i = 0; i < 3; ++i) {
			residual[i] = T(0.0);
			for (int j = i; j < 3; ++j)
				residual[i] += T(R(i, j)) * r[j];
		}
		return true;
	}
	Eigen::Vector3d z;
	Eigen::Matrix3d R;
};

/* 2D point in a pose frame: R_i^T (l - t_i) - z, whitened. */
struct Point2 {
	Point2(const Measurement &m) : z(m.z.head<2>()), R(m.sqrt_information.topLeftCorner<2, 2>()) {}
	template<typename T>
	bool operator()(const T *a, const T *l, T *residual) const
	{
		const T c = ceres::cos(a[2]), s = ceres::sin(a[2]);
		const T dx = l[0] - a[0], dy = l[1] - a[1];
		const T r0 = c * dx + s * dy - T(z[0]), r1 = -s * dx + c * dy - T(z[1]);
		residual[0] = T(R(0, 0)) * r0 + T(R(0, 1)) * r1;
		residual[1] = T(R(1, 1)) * r1;
		return true;
	}
	Eigen::Vector2d z;
	Eigen::Matrix2d R;
};

/* 3D between: (t, 2 vec(q)) of Z^-1 X_i^-1 X_j, whitened (Ceres' pose_graph_3d form). */
struct Between3 {
	Between3(const Measurement &m)
		: tz(m.z.head<3>()), qz(m.z[6], m.z[3], m.z[4], m.z[5]), R(m.sqrt_information)
	{
	}
	template<typename T>
	bool operator()(const T *ta, const T *qa, const T *tb, const T *qb, T *residual) const
	{
		const Eigen::Map<const Eigen::Matrix<T, 3, 1>> pa(ta), pb(tb);
		const Eigen::Map<const Eigen::Quaternion<T>> ra(qa), rb(qb);
		const Eigen::Quaternion<T> raInverse = ra.conjugate();
		const Eigen::Matrix<T, 3, 1> tab = raInverse * (pb - pa);
		const Eigen::Quaternion<T> qab = raInverse * rb;
		const Eigen::Quaternion<T> qzInverse = qz.template cast<T>().conjugate();
		Eigen::Matrix<T, 6, 1> r;
		r.template head<3>() = qzInverse * (tab - tz.template cast<T>());
		r.template tail<3>() = T(2.0) * (qzInverse * qab).vec();
		for (int i = 0; i < 6; ++i) {
			residual[i] = T(0.0);
			for (int j = i; j < 6; ++j)
				residual[i] += T(R(i, j)) * r[j];
		}
		return true;
	}
	Eigen::Vector3d tz;
	Eigen::Quaterniond qz;
	Eigen::Matrix<double, 6, 6> R;
};

/* Ceres' copy of the problem, grown measurement by measurement from odometry composition. */
class CeresProblem
{
public:
	explicit CeresProblem(const Dataset &d) : dataset_(d)
	{
		const auto poses = static_cast<std::size_t>(d.pose_count);
		pose2_.assign(poses, {0, 0, 0});
		t3_.assign(poses, {0, 0, 0});
		q3_.assign(poses, {0, 0, 0, 1});
		landmarks_.assign(static_cast<std::size_t>(d.landmark_count), {0, 0});
		known_.assign(poses, false);
		landmarkKnown_.assign(landmarks_.size(), false);
		manifoldSet_.assign(poses, false);
		options_.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
		options_.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
		options_.num_threads = 1;
		options_.max_num_iterations = 100;
		options_.function_tolerance = 1e-9;
		options_.logging_type = ceres::SILENT;
	}

	void add(std::size_t end)
	{
		for (; added_ < end; ++added_)
			addMeasurement(dataset_.measurements[added_]);
	}

	double solve(int max_iterations)
	{
		options_.max_num_iterations = max_iterations;
		ceres::Solver::Summary summary;
		ceres::Solve(options_, &problem_, &summary);
		return 2.0 * summary.final_cost;
	}

private:
	void addMeasurement(const Measurement &m)
	{
		const auto a = static_cast<std::size_t>(m.from), b = static_cast<std::size_t>(m.to);
		if (added_ == 0) {
			known_[a] = true;
			first_ = a;
		}
		if (m.kind == MeasurementKind::kPose2Between) {
			if (!known_[b]) {
				const auto &p = pose2_[a];
				const double c = std::cos(p[2]), s = std::sin(p[2]);
				pose2_[b] = {p[0] + c * m.z[0] - s * m.z[1], p[1] + s * m.z[0] + c * m.z[1], p[2] + m.z[2]};
				known_[b] = true;
			}
			problem_.AddResidualBlock(new ceres::AutoDiffCostFunction<Between2, 3, 3, 3>(new Between2(m)), nullptr,
						  pose2_[a].data(), pose2_[b].data());
			holdFirst(pose2_[first_].data());
		} else if (m.kind == MeasurementKind::kPoint2InPose) {
			if (!landmarkKnown_[b]) {
				const auto &p = pose2_[a];
				const double c = std::cos(p[2]), s = std::sin(p[2]);
				landmarks_[b] = {p[0] + c * m.z[0] - s * m.z[1], p[1] + s * m.z[0] + c * m.z[1]};
				landmarkKnown_[b] = true;
			}
			problem_.AddResidualBlock(new ceres::AutoDiffCostFunction<Point2, 2, 3, 2>(new Point2(m)), nullptr,
						  pose2_[a].data(), landmarks_[b].data());
			holdFirst(pose2_[first_].data());
		} else if (m.kind == MeasurementKind::kPose3Between) {
			if (!known_[b]) {
				const Eigen::Quaterniond qa(q3_[a][3], q3_[a][0], q3_[a][1], q3_[a][2]);
				const Eigen::Quaterniond qz(m.z[6], m.z[3], m.z[4], m.z[5]);
				const Eigen::Vector3d t = Eigen::Vector3d(t3_[a][0], t3_[a][1], t3_[a][2]) + qa * m.z.head<3>();
				const Eigen::Quaterniond q = (qa * qz).normalized();
				t3_[b] = {t.x(), t.y(), t.z()};
				q3_[b] = {q.x(), q.y(), q.z(), q.w()};
				known_[b] = true;
			}
			problem_.AddResidualBlock(new ceres::AutoDiffCostFunction<Between3, 6, 3, 4, 3, 4>(new Between3(m)), nullptr,
						  t3_[a].data(), q3_[a].data(), t3_[b].data(), q3_[b].data());
			for (const std::size_t p : {a, b})
				if (!manifoldSet_[p]) {
					problem_.SetManifold(q3_[p].data(), new ceres::EigenQuaternionManifold);
					manifoldSet_[p] = true;
				}
			if (!held_) {
				problem_.SetParameterBlockConstant(t3_[first_].data());
				problem_.SetParameterBlockConstant(q3_[first_].data());
				held_ = true;
			}
		}
	}

	void holdFirst(double *block)
	{
		if (!held_) {
			problem_.SetParameterBlockConstant(block);
			held_ = true;
		}
	}

	const Dataset &dataset_;
	ceres::Problem problem_;
	ceres::Solver::Options options_;
	std::vector<std::array<double, 3>> pose2_, t3_;
	std::vector<std::array<double, 4>> q3_;
	std::vector<std::array<double, 2>> landmarks_;
	std::vector<bool> known_, landmarkKnown_;
	std::vector<bool> manifoldSet_;
	std::size_t added_ = 0, first_ = 0;
	bool held_ = false;
};

void print(const char *solver, const Dataset &d, double total, StepTimes &steps, double chi2)
{
	std::printf("| %s | %s | %.3f | %.3f | %.3f | %.3f | %.2f | %.1f |\n", d.path.substr(d.path.rfind('/') + 1).c_str(), solver,
		    total, steps.quantile(0.5), steps.quantile(0.99), steps.quantile(1.0), chi2, peakRssMb());
}

} /* namespace */

int main(int argc, char **argv)
{
	if (argc < 3 || std::string(argv[1]) == "--help") {
		std::fprintf(stderr,
			     "usage: bench_smoother DATASET wayword|wayword-batch|ceres-batch|ceres-every [N]\n"
			     "Prints one markdown row: dataset | solver | total s | median, p99, max step ms | chi2 | peak RSS MB\n");
		return argc < 3 ? 2 : 0;
	}
	wayword::Expected<Dataset> dataset = wayword::smoother::readDataset(argv[1]);
	if (!dataset) {
		std::fprintf(stderr, "bench_smoother: %s\n", dataset.status().toString().c_str());
		return 1;
	}
	const std::string solver = argv[2];
	const int every = argc > 3 ? std::max(1, std::atoi(argv[3])) : 100;
	const std::vector<std::size_t> steps = wayword::smoother::poseSteps(*dataset);
	StepTimes times;
	const double start = now();
	double chi2 = 0.0;
	if (solver == "wayword" || solver == "wayword-batch") {
		wayword::smoother::DatasetSolver ours(*dataset);
		if (solver == "wayword") {
			for (const std::size_t end : steps) {
				const double t0 = now();
				wayword::Status status = ours.addMeasurements(end);
				if (status)
					status = ours.smoother().update();
				if (!status) {
					std::fprintf(stderr, "bench_smoother: %s\n", status.toString().c_str());
					return 1;
				}
				times.add(now() - t0);
			}
		} else {
			const double t0 = now();
			if (!ours.addMeasurements(dataset->measurements.size()))
				return 1;
			double previous = 0.0;
			for (int i = 0; i < 50; ++i) {
				if (!ours.smoother().relinearize())
					return 1;
				if (std::abs(ours.chi2() - previous) <= 1e-9 * ours.chi2())
					break;
				previous = ours.chi2();
			}
			times.add(now() - t0);
		}
		chi2 = ours.chi2();
	} else if (solver == "ceres-batch" || solver == "ceres-every") {
		CeresProblem ceres(*dataset);
		if (solver == "ceres-batch") {
			const double t0 = now();
			ceres.add(dataset->measurements.size());
			chi2 = ceres.solve(100);
			times.add(now() - t0);
		} else {
			for (std::size_t k = 0; k < steps.size(); ++k) {
				const double t0 = now();
				ceres.add(steps[k]);
				if ((k + 1) % static_cast<std::size_t>(every) == 0 || k + 1 == steps.size())
					chi2 = ceres.solve(k + 1 == steps.size() ? 100 : 10);
				times.add(now() - t0);
			}
		}
	} else {
		std::fprintf(stderr, "bench_smoother: unknown solver '%s'\n", solver.c_str());
		return 2;
	}
	print(solver == "ceres-every" ? ("ceres-every-" + std::to_string(every)).c_str() : solver.c_str(), *dataset, now() - start,
	      times, chi2);
	return 0;
}
