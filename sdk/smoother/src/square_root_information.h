#pragma once

// Private to wayword::smoother: the block-sparse square-root information factor R
// (upper triangular, R delta = d) that the incremental smoother keeps, with the
// three ways it changes: a full rebuild (symbolic structure from an elimination
// tree, then an in-place up-looking block Cholesky of the normal equations), an
// incremental fold of new whitened rows (Householder on the touched block rows, in
// the spirit of iSAM), and back-substitution that recomputes only what moved.
// Every buffer is allocated once, in the constructor, from the capacities.

#include <array>
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "wayword/core/status.h"
#include "wayword/smoother/factors.h"

namespace wayword::smoother::detail {

struct SqrtCapacities {
	int positions = 0;         /* variables */
	std::size_t scalars = 0;   /* doubles of all rows of R, right-hand sides included */
	std::size_t blocks = 0;    /* block entries of R */
	int front_rows = 0;        /* residual rows folded in one go */
	int front_width = 0;       /* scalar columns a fold may span */
};

/* One linearised factor, whitened and robust-weighted: J delta = rhs (rhs = -e). */
struct LinearFactor {
	int rows = 0;
	int count = 0;
	std::array<int, 3> positions{};
	std::array<JacobianBlock, 3> blocks{};
	ResidualVector rhs = ResidualVector::Zero();
};

/*
 * SquareRootInformation: R and d in block rows, one per position (variable), each
 * row stored densely over its sparse block pattern, rows bump-allocated in fixed
 * arenas. A fold writes changed rows to fresh space (so a failed fold can be undone);
 * when the arenas are full the owner rebuilds, which compacts them.
 *
 * Thread contract: thread-bound. Ownership: owns all its buffers.
 */
class SquareRootInformation
{
public:
	explicit SquareRootInformation(const SqrtCapacities &capacities);

	int size() const { return size_; }
	int dim(int position) const { return dims_[static_cast<std::size_t>(position)]; }

	/* Starts afresh with `count` empty rows of the given dimensions. */
	void reset(const int *dims, int count);
	/* Appends an empty row at the end (the caller keeps within capacity). */
	int append(int dim);
	/* Removes rows appended after `count` (undoing a failed fold). */
	void truncate(int count);

	/*
	 * Full rebuild, step 1: the block pattern of R from the adjacency of the
	 * positions (CSR, symmetric, duplicates allowed), rows allocated and zeroed.
	 */
	Status buildStructure(const int *adjacency_start, const int *adjacency);
	/* Step 2: adds J^T J and J^T rhs of one factor into the rows. */
	void assemble(const LinearFactor &factor);
	/* Step 3: factors in place, R^T R = H and R^T d = J^T rhs; names the failing position. */
	Status factorize();
	/* Step 3 in slices: rows in order until about `flop_budget` is spent; `done` after the last. */
	void beginFactorize();
	Status factorizeSome(double flop_budget, bool &done);

	/* Slides the live rows together, reclaiming the space of rows a fold rewrote. */
	void compact();
	/* Whether the last fold that failed for resources lacked arena space (compaction helps). */
	bool foldNeedsSpace() const { return needsSpace_; }
	/* Estimated work of the last fold attempted, in flops. */
	double lastFoldFlops() const { return lastFoldFlops_; }

	/*
	 * Folds new rows into R. kResourceExhausted, with R unchanged, when the front or
	 * the arenas are too small or the fold would cost more than `max_flops`;
	 * kFailedPrecondition, with R unchanged, when a variable is left undetermined.
	 */
	Status fold(const LinearFactor *factors, int count, double max_flops);

	/*
	 * Back-substitution; `all` recomputes every row, else only rows rewritten since
	 * or depending on a variable that moved by more than `threshold`.
	 */
	void solve(bool all, double threshold);
	const double *delta(int position) const { return &delta_[static_cast<std::size_t>(position) * 6]; }
	bool changed(int position) const { return changed_[static_cast<std::size_t>(position)] != 0; }

	/*
	 * The joint marginal covariance of up to 4 positions, (R^T R)^-1 restricted to
	 * them, written to `out` (column-major, leading dimension `ld`).
	 */
	Status marginal(const int *positions, int count, double *out, int ld) const;

	double lastFactorizeFlops() const { return factorizeFlops_; }
	std::size_t scalarsUsed() const { return dataTop_; }
	std::size_t blocksUsed() const { return colTop_; }
	std::size_t scalarCapacity() const { return data_.size(); }
	std::size_t nonZeroScalars() const; /* live entries of R (for statistics) */

private:
	struct RowView {
		std::size_t col_begin = 0;
		int col_count = 0;
		std::size_t data_begin = 0;
		int width = 0; /* scalar columns, right-hand side excluded */
	};
	struct Undo {
		int position;
		RowView row;
	};

	bool allocateRow(int position, int col_count, int width);
	double *rowData(int position) { return &data_[rows_[static_cast<std::size_t>(position)].data_begin]; }
	const double *rowData(int position) const { return &data_[rows_[static_cast<std::size_t>(position)].data_begin]; }
	/* Scalar offset of block column `col` within row `position`; -1 if absent. */
	int findColumn(int position, int col) const;
	void restore(int undo_count);

	std::vector<int> dims_;
	std::vector<RowView> rows_;
	std::vector<int> cols_, colOffset_;
	std::vector<double> data_;
	std::size_t colTop_ = 0, dataTop_ = 0;
	int size_ = 0;

	std::vector<double> delta_;
	std::vector<char> changed_, touched_;

	/* Scratch, sized once. */
	std::vector<int> marker_, parent_, childHead_, childNext_, list_;
	std::vector<int> linkHead_, linkNext_, nextEntry_, slot_;
	std::vector<int> front_, frontMerge_, frontOffset_, positionInFront_;
	std::vector<double> frontData_, reflect_, product_;
	std::vector<Undo> undo_;
	mutable std::vector<double> solveY_, solveAcc_;
	int frontRows_ = 0, frontWidth_ = 0;
	double factorizeFlops_ = 0.0;
	int factorizeCursor_ = 0;
	bool needsSpace_ = false;
	double lastFoldFlops_ = 0.0;
};

} /* namespace wayword::smoother::detail */
