#include "wayword/smoother/incremental_2d.h"

#include <algorithm>
#include <cmath>
#include <map>

#include <Eigen/OrderingMethods>
#include <Eigen/QR>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

namespace wayword::smoother {

namespace {
constexpr double kGaugeWeight = 1e6;
constexpr int kRecentLast = 8; /* variables kept at the end of the order after re-ordering */
} /* namespace */

IncrementalSmoother2D::IncrementalSmoother2D(const Dataset &dataset, IncrementalOptions options)
	: dataset_(dataset), options_(options)
{
	const auto poses = static_cast<std::size_t>(dataset.pose_count);
	const auto landmarks = static_cast<std::size_t>(dataset.landmark_count);
	linearization_.poses.assign(poses, Eigen::Vector3d::Zero());
	linearization_.landmarks.assign(landmarks, Eigen::Vector2d::Zero());
	linearization_.landmark_known.assign(landmarks, false);
	estimate_ = linearization_;
	poseKnown_.assign(poses, false);
	poseVariable_.assign(poses, -1);
	landmarkVariable_.assign(landmarks, -1);
	for (const auto &[id, value] : dataset.initial_poses) {
		estimate_.poses[static_cast<std::size_t>(id)] = value.head<3>();
		linearization_.poses[static_cast<std::size_t>(id)] = value.head<3>();
		poseKnown_[static_cast<std::size_t>(id)] = true;
	}
	if (!dataset.measurements.empty()) {
		gaugePose_ = dataset.measurements[0].from;
		poseKnown_[static_cast<std::size_t>(gaugePose_)] = true;
	}
}

int IncrementalSmoother2D::addVariable(int id, int dim, bool isPose)
{
	const int v = static_cast<int>(variableDim_.size());
	variableDim_.push_back(dim);
	variableId_.push_back(id);
	variableIsPose_.push_back(isPose);
	variablePosition_.push_back(static_cast<int>(rows_.size()));
	positionVariable_.push_back(v);
	rows_.emplace_back();
	delta_.push_back(Eigen::VectorXd::Zero(dim));
	return v;
}

void IncrementalSmoother2D::markTouched(int position)
{
	if (touched_.size() < rows_.size())
		touched_.resize(rows_.size(), 0);
	touched_[static_cast<std::size_t>(position)] = 1;
}

int IncrementalSmoother2D::variableOfPose(int pose)
{
	int &v = poseVariable_[static_cast<std::size_t>(pose)];
	if (v < 0)
		v = addVariable(pose, 3, true);
	return v;
}

int IncrementalSmoother2D::variableOfLandmark(int landmark)
{
	int &v = landmarkVariable_[static_cast<std::size_t>(landmark)];
	if (v < 0)
		v = addVariable(landmark, 2, false);
	return v;
}

void IncrementalSmoother2D::linearize(const Measurement &m, Pending &out) const
{
	const int a = poseVariable_[static_cast<std::size_t>(m.from)];
	const Eigen::Vector3d &pi = linearization_.poses[static_cast<std::size_t>(m.from)];
	Eigen::MatrixXd Ja, Jb;
	Eigen::VectorXd e;
	int b = 0;
	if (m.kind == MeasurementKind::kPose2Between) {
		b = poseVariable_[static_cast<std::size_t>(m.to)];
		Eigen::Matrix3d Ji, Jj;
		const Eigen::Matrix3d S = m.sqrt_information.topLeftCorner<3, 3>();
		e = S * betweenResidual(pi, linearization_.poses[static_cast<std::size_t>(m.to)], m.z.head<3>(), &Ji, &Jj);
		Ja = S * Ji;
		Jb = S * Jj;
	} else {
		b = landmarkVariable_[static_cast<std::size_t>(m.to)];
		Eigen::Matrix<double, 2, 3> Ji;
		Eigen::Matrix2d Jl;
		const Eigen::Matrix2d S = m.sqrt_information.topLeftCorner<2, 2>();
		e = S * pointResidual(pi, linearization_.landmarks[static_cast<std::size_t>(m.to)], m.z.head<2>(), &Ji, &Jl);
		Ja = S * Ji;
		Jb = S * Jl;
	}
	const int pa = variablePosition_[static_cast<std::size_t>(a)], pb = variablePosition_[static_cast<std::size_t>(b)];
	out.cols.clear();
	out.blocks.clear();
	if (pa < pb) {
		out.cols = {pa, pb};
		out.blocks = {Ja, Jb};
	} else {
		out.cols = {pb, pa};
		out.blocks = {Jb, Ja};
	}
	out.rhs = -e;
}

void IncrementalSmoother2D::linearizePrior(Pending &out) const
{
	const int v = poseVariable_[static_cast<std::size_t>(gaugePose_)];
	out.cols = {variablePosition_[static_cast<std::size_t>(v)]};
	out.blocks = {Eigen::MatrixXd::Identity(3, 3) * kGaugeWeight};
	/* Holds the gauge pose where it is linearised; with this weight it never moves. */
	out.rhs = Eigen::VectorXd::Zero(3);
}

Status IncrementalSmoother2D::eliminate(Pending pending)
{
	while (!pending.cols.empty()) {
		const int k = pending.cols.front();
		Row &row = rows_[static_cast<std::size_t>(k)];
		const int dk = variableDim_[static_cast<std::size_t>(positionVariable_[static_cast<std::size_t>(k)])];
		const int m = static_cast<int>(pending.rhs.size());
		const int top = (row.cols.empty() ? 0 : dk) + m;
		if (top < dk)
			return makeError(StatusCode::kFailedPrecondition, "variable at position ", k,
					 " is not yet determined by its measurements");
		/* Union of the two patterns. */
		std::vector<int> cols;
		std::set_union(row.cols.begin(), row.cols.end(), pending.cols.begin(), pending.cols.end(), std::back_inserter(cols));
		std::vector<int> offset(cols.size() + 1, 0);
		for (std::size_t c = 0; c < cols.size(); ++c)
			offset[c + 1] = offset[c] + variableDim_[static_cast<std::size_t>(positionVariable_[static_cast<std::size_t>(cols[c])])];
		const int width = offset.back();
		Eigen::MatrixXd M = Eigen::MatrixXd::Zero(top, width + 1);
		int r0 = 0;
		auto place = [&](const std::vector<int> &srcCols, const std::vector<Eigen::MatrixXd> &blocks, const Eigen::VectorXd &rhs) {
			std::size_t u = 0;
			for (std::size_t c = 0; c < srcCols.size(); ++c) {
				while (cols[u] != srcCols[c])
					++u;
				M.block(r0, offset[u], blocks[c].rows(), blocks[c].cols()) = blocks[c];
			}
			M.block(r0, width, rhs.size(), 1) = rhs;
			r0 += static_cast<int>(rhs.size());
		};
		if (!row.cols.empty())
			place(row.cols, row.blocks, row.rhs);
		place(pending.cols, pending.blocks, pending.rhs);

		Eigen::HouseholderQR<Eigen::MatrixXd> qr(M);
		Eigen::MatrixXd R = qr.matrixQR().triangularView<Eigen::Upper>();
		/* The new row k: its first dk rows, with a positive diagonal. */
		for (int i = 0; i < dk; ++i)
			if (R(i, i) < 0.0)
				R.row(i) *= -1.0;
		const double scale = std::max(1.0, R.topRows(dk).cwiseAbs().maxCoeff());
		row.cols.clear();
		row.blocks.clear();
		for (std::size_t c = 0; c < cols.size(); ++c) {
			Eigen::MatrixXd block = R.block(0, offset[c], dk, offset[c + 1] - offset[c]);
			if (c == 0 || block.cwiseAbs().maxCoeff() > 1e-14 * scale) {
				row.cols.push_back(cols[c]);
				row.blocks.push_back(std::move(block));
			}
		}
		row.rhs = R.block(0, width, dk, 1);
		markTouched(k);
		++stats_.rows_eliminated;

		/* What is left of the new rows lies right of block k. */
		const int left = top - dk;
		Pending next;
		next.rhs = R.block(dk, width, left, 1);
		for (std::size_t c = 1; c < cols.size() && left > 0; ++c) {
			Eigen::MatrixXd block = R.block(dk, offset[c], left, offset[c + 1] - offset[c]);
			if (block.cwiseAbs().maxCoeff() > 1e-14 * scale) {
				next.cols.push_back(cols[c]);
				next.blocks.push_back(std::move(block));
			}
		}
		pending = std::move(next);
	}
	return Status::ok();
}

void IncrementalSmoother2D::solve()
{
	/*
	 * Back-substitution that skips what cannot have changed (in the spirit of
	 * iSAM2's wildfire): a row is recomputed only when new measurements touched it
	 * or a variable it depends on moved by more than kWildfire.
	 */
	constexpr double kWildfire = 1e-9;
	std::fill(changed_.begin(), changed_.end(), 0);
	changed_.resize(delta_.size(), 0);
	touched_.resize(rows_.size(), 0);
	for (std::size_t p = rows_.size(); p-- > 0;) {
		const Row &row = rows_[p];
		const auto v = static_cast<std::size_t>(positionVariable_[p]);
		bool recompute = touched_[p] != 0;
		for (std::size_t c = 1; c < row.cols.size() && !recompute; ++c)
			recompute = changed_[static_cast<std::size_t>(positionVariable_[static_cast<std::size_t>(row.cols[c])])] != 0;
		touched_[p] = 0;
		if (!recompute)
			continue;
		if (row.cols.empty()) {
			delta_[v].setZero();
			continue;
		}
		Eigen::VectorXd rhs = row.rhs;
		for (std::size_t c = 1; c < row.cols.size(); ++c)
			rhs -= row.blocks[c] * delta_[static_cast<std::size_t>(positionVariable_[static_cast<std::size_t>(row.cols[c])])];
		const Eigen::VectorXd next = row.blocks[0].triangularView<Eigen::Upper>().solve(rhs);
		changed_[v] = (next - delta_[v]).cwiseAbs().maxCoeff() > kWildfire;
		delta_[v] = next;
	}
}

void IncrementalSmoother2D::applyDelta(Estimate2D &target) const
{
	for (std::size_t v = 0; v < variableDim_.size(); ++v) {
		const auto id = static_cast<std::size_t>(variableId_[v]);
		if (variableIsPose_[v]) {
			target.poses[id] = linearization_.poses[id] + delta_[v];
			target.poses[id].z() = wrapAngle(target.poses[id].z());
		} else {
			target.landmarks[id] = linearization_.landmarks[id] + delta_[v];
		}
	}
}

Status IncrementalSmoother2D::update(std::size_t end)
{
	end = std::min(end, dataset_.measurements.size());
	if (added_ == 0 && end > 0) {
		variableOfPose(gaugePose_);
		Pending prior;
		linearizePrior(prior);
		WAYWORD_RETURN_IF_ERROR(eliminate(std::move(prior)));
	}
	for (; added_ < end; ++added_) {
		const Measurement &m = dataset_.measurements[added_];
		if (m.kind != MeasurementKind::kPose2Between && m.kind != MeasurementKind::kPoint2InPose)
			return makeError(StatusCode::kInvalidArgument, dataset_.path, ":", m.line, ": not a 2D measurement");
		/* New variables start from the current estimate and are linearised there. */
		const bool newLandmark = m.kind == MeasurementKind::kPoint2InPose &&
					 !estimate_.landmark_known[static_cast<std::size_t>(m.to)];
		const bool fromKnown = poseKnown_[static_cast<std::size_t>(m.from)];
		extendEstimate2D(m, poseKnown_, estimate_);
		variableOfPose(m.from);
		if (!fromKnown)
			linearization_.poses[static_cast<std::size_t>(m.from)] = estimate_.poses[static_cast<std::size_t>(m.from)];
		if (m.kind == MeasurementKind::kPose2Between) {
			const bool created = poseVariable_[static_cast<std::size_t>(m.to)] < 0;
			variableOfPose(m.to);
			if (created)
				linearization_.poses[static_cast<std::size_t>(m.to)] = estimate_.poses[static_cast<std::size_t>(m.to)];
		} else {
			variableOfLandmark(m.to);
			if (newLandmark) {
				linearization_.landmarks[static_cast<std::size_t>(m.to)] = estimate_.landmarks[static_cast<std::size_t>(m.to)];
				linearization_.landmark_known[static_cast<std::size_t>(m.to)] = true;
			}
		}
		Pending rows;
		linearize(m, rows);
		WAYWORD_RETURN_IF_ERROR(eliminate(std::move(rows)));
	}
	++stats_.steps;
	if (++stepsSinceRelinearization_ >= options_.relinearize_every)
		return relinearize();
	solve();
	applyDelta(estimate_);
	return Status::ok();
}

Status IncrementalSmoother2D::relinearize()
{
	if (added_ == 0)
		return Status::ok();
	++stats_.relinearizations;
	stepsSinceRelinearization_ = 0;
	/* The current estimate becomes the linearisation point. */
	linearization_.poses = estimate_.poses;
	linearization_.landmarks = estimate_.landmarks;
	linearization_.landmark_known = estimate_.landmark_known;
	for (Eigen::VectorXd &d : delta_)
		d.setZero();

	/* Fill-reducing order of the variables (AMD on the block pattern). */
	const int n = static_cast<int>(variableDim_.size());
	std::vector<Eigen::Triplet<double>> pattern;
	auto variables = [this](const Measurement &m) {
		return std::make_pair(poseVariable_[static_cast<std::size_t>(m.from)],
				      m.kind == MeasurementKind::kPose2Between ? poseVariable_[static_cast<std::size_t>(m.to)]
									       : landmarkVariable_[static_cast<std::size_t>(m.to)]);
	};
	for (int v = 0; v < n; ++v)
		pattern.emplace_back(v, v, 1.0);
	for (std::size_t k = 0; k < added_; ++k) {
		const auto [a, b] = variables(dataset_.measurements[k]);
		pattern.emplace_back(a, b, 1.0);
		pattern.emplace_back(b, a, 1.0);
	}
	Eigen::SparseMatrix<double> blockPattern(n, n);
	blockPattern.setFromTriplets(pattern.begin(), pattern.end());
	Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> order;
	Eigen::AMDOrdering<int> amd;
	amd(blockPattern.selfadjointView<Eigen::Lower>(), order);
	/*
	 * Eigen's AMD returns the inverse permutation (as SimplicialCholesky uses it):
	 * order.indices()[p] is the variable placed at position p. As in iSAM, the most
	 * recent variables are then moved to the end (keeping their order), so that the
	 * next odometry steps touch only the last rows of R.
	 */
	std::vector<int> byPosition(static_cast<std::size_t>(n));
	for (int p = 0; p < n; ++p)
		byPosition[static_cast<std::size_t>(p)] = order.indices()[p];
	const int recent = std::min(n, kRecentLast);
	std::vector<int> sequence;
	sequence.reserve(static_cast<std::size_t>(n));
	for (int v : byPosition)
		if (v < n - recent)
			sequence.push_back(v);
	for (int v = n - recent; v < n; ++v)
		sequence.push_back(v);
	std::vector<int> offset(static_cast<std::size_t>(n) + 1, 0);
	for (int position = 0; position < n; ++position) {
		const int v = sequence[static_cast<std::size_t>(position)];
		variablePosition_[static_cast<std::size_t>(v)] = position;
		positionVariable_[static_cast<std::size_t>(position)] = v;
	}
	for (int p = 0; p < n; ++p)
		offset[static_cast<std::size_t>(p) + 1] =
			offset[static_cast<std::size_t>(p)] + variableDim_[static_cast<std::size_t>(positionVariable_[static_cast<std::size_t>(p)])];
	const int size = offset.back();

	/* Normal equations in the new order. */
	std::vector<Eigen::Triplet<double>> triplets;
	Eigen::VectorXd gradient = Eigen::VectorXd::Zero(size);
	auto accumulate = [&](const Pending &rows) {
		for (std::size_t i = 0; i < rows.cols.size(); ++i) {
			const int oi = offset[static_cast<std::size_t>(rows.cols[i])];
			gradient.segment(oi, rows.blocks[i].cols()) -= rows.blocks[i].transpose() * rows.rhs;
			for (std::size_t j = 0; j < rows.cols.size(); ++j) {
				const int oj = offset[static_cast<std::size_t>(rows.cols[j])];
				const Eigen::MatrixXd block = rows.blocks[i].transpose() * rows.blocks[j];
				for (int r = 0; r < block.rows(); ++r)
					for (int c = 0; c < block.cols(); ++c)
						if (oi + r >= oj + c)
							triplets.emplace_back(oi + r, oj + c, block(r, c));
			}
		}
	};
	Pending rows;
	linearizePrior(rows);
	accumulate(rows);
	for (std::size_t k = 0; k < added_; ++k) {
		linearize(dataset_.measurements[k], rows);
		accumulate(rows);
	}
	Eigen::SparseMatrix<double> H(size, size);
	H.setFromTriplets(triplets.begin(), triplets.end());
	Eigen::SimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::NaturalOrdering<int>> cholesky(H);
	if (cholesky.info() != Eigen::Success)
		return makeError(StatusCode::kFailedPrecondition, dataset_.path,
				 ": the problem is singular (a variable is not constrained)");
	const Eigen::SparseMatrix<double> L = cholesky.matrixL();
	const Eigen::VectorXd d = L.triangularView<Eigen::Lower>().solve(-gradient);

	/* R = L^T, cut into block rows. */
	std::vector<int> blockOf(static_cast<std::size_t>(size));
	for (int p = 0; p < n; ++p)
		for (int s = offset[static_cast<std::size_t>(p)]; s < offset[static_cast<std::size_t>(p) + 1]; ++s)
			blockOf[static_cast<std::size_t>(s)] = p;
	for (int p = 0; p < n; ++p) {
		Row &row = rows_[static_cast<std::size_t>(p)];
		const int o = offset[static_cast<std::size_t>(p)];
		const int dim = offset[static_cast<std::size_t>(p) + 1] - o;
		std::map<int, Eigen::MatrixXd> blocks;
		for (int c = o; c < o + dim; ++c)
			for (Eigen::SparseMatrix<double>::InnerIterator it(L, c); it; ++it) {
				const int q = blockOf[static_cast<std::size_t>(it.row())];
				Eigen::MatrixXd &block = blocks[q];
				if (block.size() == 0)
					block = Eigen::MatrixXd::Zero(dim, offset[static_cast<std::size_t>(q) + 1] - offset[static_cast<std::size_t>(q)]);
				block(c - o, it.row() - offset[static_cast<std::size_t>(q)]) = it.value();
			}
		row.cols.clear();
		row.blocks.clear();
		for (auto &[q, block] : blocks) {
			row.cols.push_back(q);
			row.blocks.push_back(std::move(block));
		}
		row.rhs = d.segment(o, dim);
		markTouched(p);
	}
	solve();
	applyDelta(estimate_);
	return Status::ok();
}

} /* namespace wayword::smoother */
