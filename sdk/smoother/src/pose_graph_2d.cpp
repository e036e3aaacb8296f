#include "wayword/smoother/pose_graph_2d.h"

#include <cmath>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

namespace wayword::smoother {

namespace {

Eigen::Matrix2d rotation(double theta)
{
	const double c = std::cos(theta), s = std::sin(theta);
	Eigen::Matrix2d R;
	R << c, -s, s, c;
	return R;
}

/* d(R(theta)^T v)/d theta */
Eigen::Vector2d rotationTransposeDerivative(double theta, const Eigen::Vector2d &v)
{
	const double c = std::cos(theta), s = std::sin(theta);
	return {-s * v.x() + c * v.y(), -c * v.x() - s * v.y()};
}

Eigen::Vector3d compose(const Eigen::Vector3d &a, const Eigen::Vector3d &delta)
{
	const Eigen::Vector2d t = a.head<2>() + rotation(a.z()) * delta.head<2>();
	return {t.x(), t.y(), wrapAngle(a.z() + delta.z())};
}

} /* namespace */

Eigen::Vector3d betweenResidual(const Eigen::Vector3d &pi, const Eigen::Vector3d &pj, const Eigen::Vector3d &z,
				Eigen::Matrix3d *d_r_d_i, Eigen::Matrix3d *d_r_d_j)
{
	const Eigen::Matrix2d Rt = rotation(pi.z()).transpose();
	const Eigen::Vector2d d = pj.head<2>() - pi.head<2>();
	Eigen::Vector3d r;
	r.head<2>() = Rt * d - z.head<2>();
	r.z() = wrapAngle(pj.z() - pi.z() - z.z());
	if (d_r_d_i) {
		d_r_d_i->setZero();
		d_r_d_i->topLeftCorner<2, 2>() = -Rt;
		d_r_d_i->block<2, 1>(0, 2) = rotationTransposeDerivative(pi.z(), d);
		(*d_r_d_i)(2, 2) = -1.0;
	}
	if (d_r_d_j) {
		d_r_d_j->setZero();
		d_r_d_j->topLeftCorner<2, 2>() = Rt;
		(*d_r_d_j)(2, 2) = 1.0;
	}
	return r;
}

Eigen::Vector2d pointResidual(const Eigen::Vector3d &pi, const Eigen::Vector2d &l, const Eigen::Vector2d &z,
			      Eigen::Matrix<double, 2, 3> *d_r_d_i, Eigen::Matrix2d *d_r_d_l)
{
	const Eigen::Matrix2d Rt = rotation(pi.z()).transpose();
	const Eigen::Vector2d d = l - pi.head<2>();
	if (d_r_d_i) {
		d_r_d_i->leftCols<2>() = -Rt;
		d_r_d_i->col(2) = rotationTransposeDerivative(pi.z(), d);
	}
	if (d_r_d_l)
		*d_r_d_l = Rt;
	return Rt * d - z;
}

void extendEstimate2D(const Measurement &m, std::vector<bool> &poseKnown, Estimate2D &estimate)
{
	const auto from = static_cast<std::size_t>(m.from), to = static_cast<std::size_t>(m.to);
	if (m.kind == MeasurementKind::kPose2Between) {
		if (poseKnown[from] && !poseKnown[to]) {
			estimate.poses[to] = compose(estimate.poses[from], m.z.head<3>());
			poseKnown[to] = true;
		} else if (poseKnown[to] && !poseKnown[from]) {
			/* Measured backwards: from = to (+) z^-1. */
			const Eigen::Vector3d &p = estimate.poses[to];
			const double theta = wrapAngle(p.z() - m.z.z());
			const Eigen::Vector2d t = p.head<2>() - rotation(theta) * m.z.head<2>();
			estimate.poses[from] = {t.x(), t.y(), theta};
			poseKnown[from] = true;
		}
	} else if (m.kind == MeasurementKind::kPoint2InPose && !estimate.landmark_known[to]) {
		const Eigen::Vector3d &p = estimate.poses[from];
		estimate.landmarks[to] = p.head<2>() + rotation(p.z()) * m.z.head<2>();
		estimate.landmark_known[to] = true;
	}
}

Estimate2D initialEstimate2D(const Dataset &dataset, std::size_t count)
{
	Estimate2D estimate;
	estimate.poses.assign(static_cast<std::size_t>(dataset.pose_count), Eigen::Vector3d::Zero());
	estimate.landmarks.assign(static_cast<std::size_t>(dataset.landmark_count), Eigen::Vector2d::Zero());
	estimate.landmark_known.assign(static_cast<std::size_t>(dataset.landmark_count), false);
	std::vector<bool> poseKnown(estimate.poses.size(), false);
	for (const auto &[id, value] : dataset.initial_poses) {
		estimate.poses[static_cast<std::size_t>(id)] = value.head<3>();
		poseKnown[static_cast<std::size_t>(id)] = true;
	}
	/* The gauge: the first measured pose sits at the origin (or at its vertex). */
	if (count > 0)
		poseKnown[static_cast<std::size_t>(dataset.measurements[0].from)] = true;
	for (std::size_t k = 0; k < count; ++k)
		extendEstimate2D(dataset.measurements[k], poseKnown, estimate);
	return estimate;
}

double chi2(const Dataset &dataset, const Estimate2D &estimate, std::size_t count)
{
	double total = 0.0;
	for (std::size_t k = 0; k < count; ++k) {
		const Measurement &m = dataset.measurements[k];
		const auto from = static_cast<std::size_t>(m.from), to = static_cast<std::size_t>(m.to);
		if (m.kind == MeasurementKind::kPose2Between) {
			const Eigen::Vector3d e = m.sqrt_information.topLeftCorner<3, 3>() *
						  betweenResidual(estimate.poses[from], estimate.poses[to], m.z.head<3>());
			total += e.squaredNorm();
		} else if (m.kind == MeasurementKind::kPoint2InPose) {
			const Eigen::Vector2d e = m.sqrt_information.topLeftCorner<2, 2>() *
						  pointResidual(estimate.poses[from], estimate.landmarks[to], m.z.head<2>());
			total += e.squaredNorm();
		}
	}
	return total;
}

Expected<BatchReport> solveBatch2D(const Dataset &dataset, std::size_t count, Estimate2D &estimate,
				   const BatchOptions &options)
{
	if (dataset.three_d)
		return makeError(StatusCode::kInvalidArgument, dataset.path, ": a 3D dataset given to the 2D solver");
	if (count == 0)
		return BatchReport{};
	/* Variable layout: the poses measured so far (3 each) and landmarks (2 each), in order of appearance. */
	std::vector<int> poseColumn(estimate.poses.size(), -1);
	std::vector<int> landmarkColumn(estimate.landmarks.size(), -1);
	int columns = 0;
	auto usePose = [&](int pose) {
		if (poseColumn[static_cast<std::size_t>(pose)] < 0) {
			poseColumn[static_cast<std::size_t>(pose)] = columns;
			columns += 3;
		}
	};
	for (std::size_t k = 0; k < count; ++k) {
		const Measurement &m = dataset.measurements[k];
		usePose(m.from);
		if (m.kind == MeasurementKind::kPose2Between)
			usePose(m.to);
		else if (landmarkColumn[static_cast<std::size_t>(m.to)] < 0) {
			landmarkColumn[static_cast<std::size_t>(m.to)] = columns;
			columns += 2;
		}
	}
	const int gauge = poseColumn[static_cast<std::size_t>(dataset.measurements[0].from)];

	BatchReport report;
	report.initial_chi2 = chi2(dataset, estimate, count);
	double current = report.initial_chi2;
	double lambda = 1e-6;
	std::vector<Eigen::Triplet<double>> triplets;
	Eigen::VectorXd gradient(columns);
	Eigen::SparseMatrix<double> H(columns, columns);
	Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;
	bool analysed = false;

	for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
		triplets.clear();
		gradient.setZero();
		auto addBlock = [&triplets](int row, int col, const Eigen::MatrixXd &block) {
			for (int r = 0; r < block.rows(); ++r)
				for (int c = 0; c < block.cols(); ++c)
					triplets.emplace_back(row + r, col + c, block(r, c));
		};
		for (std::size_t k = 0; k < count; ++k) {
			const Measurement &m = dataset.measurements[k];
			if (m.kind == MeasurementKind::kPose2Between) {
				Eigen::Matrix3d Ji, Jj;
				const Eigen::Matrix3d S = m.sqrt_information.topLeftCorner<3, 3>();
				const Eigen::Vector3d e = S * betweenResidual(estimate.poses[static_cast<std::size_t>(m.from)],
									      estimate.poses[static_cast<std::size_t>(m.to)],
									      m.z.head<3>(), &Ji, &Jj);
				Ji = S * Ji;
				Jj = S * Jj;
				const int a = poseColumn[static_cast<std::size_t>(m.from)], b = poseColumn[static_cast<std::size_t>(m.to)];
				addBlock(a, a, Ji.transpose() * Ji);
				addBlock(b, b, Jj.transpose() * Jj);
				addBlock(a, b, Ji.transpose() * Jj);
				addBlock(b, a, Jj.transpose() * Ji);
				gradient.segment<3>(a) += Ji.transpose() * e;
				gradient.segment<3>(b) += Jj.transpose() * e;
			} else if (m.kind == MeasurementKind::kPoint2InPose) {
				Eigen::Matrix<double, 2, 3> Ji;
				Eigen::Matrix2d Jl;
				const Eigen::Matrix2d S = m.sqrt_information.topLeftCorner<2, 2>();
				const Eigen::Vector2d e = S * pointResidual(estimate.poses[static_cast<std::size_t>(m.from)],
									    estimate.landmarks[static_cast<std::size_t>(m.to)],
									    m.z.head<2>(), &Ji, &Jl);
				const Eigen::Matrix<double, 2, 3> Wi = S * Ji;
				const Eigen::Matrix2d Wl = S * Jl;
				const int a = poseColumn[static_cast<std::size_t>(m.from)], l = landmarkColumn[static_cast<std::size_t>(m.to)];
				addBlock(a, a, Wi.transpose() * Wi);
				addBlock(l, l, Wl.transpose() * Wl);
				addBlock(a, l, Wi.transpose() * Wl);
				addBlock(l, a, Wl.transpose() * Wi);
				gradient.segment<3>(a) += Wi.transpose() * e;
				gradient.segment<2>(l) += Wl.transpose() * e;
			}
		}
		/* Gauge: the first pose is held where it is. */
		addBlock(gauge, gauge, Eigen::Matrix3d::Identity() * 1e12);
		H.setFromTriplets(triplets.begin(), triplets.end());

		bool improved = false;
		for (int attempt = 0; attempt < 10 && !improved; ++attempt) {
			Eigen::SparseMatrix<double> damped = H;
			for (int i = 0; i < columns; ++i)
				damped.coeffRef(i, i) *= 1.0 + lambda;
			if (!analysed) {
				solver.analyzePattern(damped);
				analysed = true;
			}
			solver.factorize(damped);
			if (solver.info() != Eigen::Success)
				return makeError(StatusCode::kFailedPrecondition, dataset.path,
						 ": the problem is singular (a variable is not constrained)");
			const Eigen::VectorXd step = solver.solve(-gradient);
			Estimate2D candidate = estimate;
			for (std::size_t p = 0; p < poseColumn.size(); ++p)
				if (poseColumn[p] >= 0) {
					candidate.poses[p] += step.segment<3>(poseColumn[p]);
					candidate.poses[p].z() = wrapAngle(candidate.poses[p].z());
				}
			for (std::size_t l = 0; l < landmarkColumn.size(); ++l)
				if (landmarkColumn[l] >= 0)
					candidate.landmarks[l] += step.segment<2>(landmarkColumn[l]);
			const double next = chi2(dataset, candidate, count);
			if (std::isfinite(next) && next <= current) {
				estimate = std::move(candidate);
				improved = true;
				const double gain = current - next;
				current = next;
				lambda = std::max(lambda / 10.0, 1e-12);
				report.iterations = iteration + 1;
				if (gain <= options.relative_tolerance * std::max(current, 1e-12)) {
					report.final_chi2 = current;
					return report;
				}
			} else {
				lambda *= 10.0;
			}
		}
		if (!improved)
			break;
	}
	report.final_chi2 = current;
	return report;
}

} /* namespace wayword::smoother */
