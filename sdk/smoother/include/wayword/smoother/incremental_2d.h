#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "wayword/core/status.h"
#include "wayword/smoother/dataset.h"
#include "wayword/smoother/pose_graph_2d.h"

namespace wayword::smoother {

struct IncrementalOptions {
	/* Re-linearise all factors and re-order the variables every this many steps. */
	int relinearize_every = 100;
};

struct IncrementalStats {
	std::size_t steps = 0;
	std::size_t relinearizations = 0;
	std::size_t rows_eliminated = 0; /* block rows touched by new measurements */
};

/*
 * IncrementalSmoother2D: an iSAM-style incremental square-root smoother for 2D pose
 * graphs with point landmarks.
 *
 * It keeps the upper-triangular square-root information factor R and its right-hand
 * side d of the linearised problem R delta = d, in block-sparse rows. New
 * measurements are linearised and their whitened rows are folded into R block row
 * by block row with small dense Householder QR steps, starting at the oldest
 * variable they touch: an odometry step costs a constant, a loop closure costs in
 * proportion to the rows it fills. Back-substitution gives the update. Every
 * `relinearize_every` steps (and on request) all factors are linearised afresh at
 * the current estimate and R is rebuilt with a fill-reducing (AMD) variable order;
 * new variables are appended at the end of that order.
 *
 * Thread contract: thread-bound.
 * Ownership: keeps a reference to the dataset, which must outlive it.
 */
class IncrementalSmoother2D
{
public:
	IncrementalSmoother2D(const Dataset &dataset, IncrementalOptions options = {});

	/* Adds measurements up to (not including) index `end` and updates the estimate. */
	Status update(std::size_t end);

	/* Re-linearises everything at the current estimate (and re-orders). */
	Status relinearize();

	const Estimate2D &estimate() const { return estimate_; }
	const IncrementalStats &stats() const { return stats_; }
	std::size_t measurementsAdded() const { return added_; }

private:
	struct Row {
		std::vector<int> cols;                /* block positions, ascending, first is the row's own */
		std::vector<Eigen::MatrixXd> blocks;  /* dim(row) x dim(col) */
		Eigen::VectorXd rhs;
	};
	/* New rows being folded in: blocks by position, ascending. */
	struct Pending {
		std::vector<int> cols;
		std::vector<Eigen::MatrixXd> blocks;
		Eigen::VectorXd rhs;
	};

	/* A new variable appended at the end of the order (a new last row of R). */
	int addVariable(int id, int dim, bool isPose);
	void markTouched(int position);
	int variableOfPose(int pose);
	int variableOfLandmark(int landmark);
	void linearize(const Measurement &m, Pending &out) const;
	void linearizePrior(Pending &out) const;
	Status eliminate(Pending pending);
	void solve();
	void applyDelta(Estimate2D &target) const;

	const Dataset &dataset_;
	IncrementalOptions options_;
	Estimate2D linearization_; /* theta_0 */
	Estimate2D estimate_;      /* theta_0 (+) delta */
	std::vector<bool> poseKnown_;
	std::vector<int> poseVariable_, landmarkVariable_;
	std::vector<int> variableDim_, variablePosition_, positionVariable_;
	std::vector<int> variableId_;     /* pose or landmark id */
	std::vector<bool> variableIsPose_;
	std::vector<Row> rows_;           /* by position */
	std::vector<Eigen::VectorXd> delta_; /* by variable */
	std::vector<char> touched_;          /* by position: row changed since the last solve */
	std::vector<char> changed_;          /* by variable: delta moved in this solve */
	std::size_t added_ = 0;
	int gaugePose_ = -1;
	int stepsSinceRelinearization_ = 0;
	IncrementalStats stats_;
};

} /* namespace wayword::smoother */
