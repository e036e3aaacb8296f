#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "wayword/core/status.h"
#include "wayword/smoother/factors.h"
#include "wayword/smoother/variables.h"

namespace wayword::smoother {

namespace detail {
class SquareRootInformation;
struct LinearFactor;
} /* namespace detail */

/* Fixed capacities: everything the smoother uses is allocated from these at construction. */
struct SmootherCapacities {
	int variables = 4096;
	int factors = 16384;
	std::size_t nonzeros = std::size_t{1} << 22; /* doubles of the square-root factor, with slack for fill */
	int step_rows = 96;                          /* residual rows folded in one go (larger updates are split) */
	int front_width = 1536;                      /* scalar columns one fold may span */
};

struct SmootherOptions {
	/* Re-linearise and re-order every this many updates (0: only on request or when needed). */
	int relinearize_every = 100;
	/* After re-ordering, this many of the newest variables are placed last (iSAM's constrained order). */
	int recent_last = 8;
	/* A fold costing more than this multiple of the last rebuild's work re-orders (a rebuild) instead. */
	double fold_cost_ratio = 2.0;
	/* Back-substitution stops where a variable's update moves by less than this (tangent units). */
	double wildfire_threshold = 1e-6;
	/*
	 * Scheduled relinearisations run in the background of later updates, about this
	 * many flops of work in each, so that no single update pays for a whole rebuild;
	 * the estimate switches to the new factor when it has caught up. This keeps a
	 * second factor (twice the nonzeros). 0: rebuild within the update that needs it.
	 */
	double background_flops_per_update = 2e7;
	/* Rebuilds whose last run cost less than this are done at once, within the update. */
	double sync_rebuild_flops = 2e7;
};

struct SmootherStats {
	std::uint64_t updates = 0;
	std::uint64_t folds = 0;             /* incremental updates of R */
	std::uint64_t relinearizations = 0;  /* full rebuilds, scheduled or requested */
	std::uint64_t fill_rebuilds = 0;     /* rebuilds because a fold would cost more (loop closures) */
	std::uint64_t compactions = 0;       /* arena compactions (rows rewritten by folds reclaimed) */
	std::uint64_t background_rebuilds = 0; /* rebuilds spread over updates and switched to */
	std::uint64_t background_abandoned = 0; /* background rebuilds given up (no room, singular) */
	std::uint64_t rejected_factors = 0;  /* factors refused (bad input, unknown variable, undetermined) */
	std::size_t peak_scalars = 0;        /* high-water mark of the square-root factor's arena */
	std::size_t nonzeros = 0;            /* live scalars of R after the last rebuild */
};

/*
 * IncrementalSmoother: an iSAM-style incremental square-root smoother for factor
 * graphs of Pose2, Pose3, Point2, Point3 and Line2 variables (variables.h) with the
 * factors of factors.h, optionally robust.
 *
 * Variables and factors are added at any time, also factors on old variables
 * (measurements out of time order). update() folds what was added into the square-
 * root information factor R with Householder steps on the touched block rows, then
 * back-substitutes only what moved. Every `relinearize_every` updates, when a fold
 * would cost more than a rebuild (a long loop closure), or when the arenas are
 * full, R is rebuilt: all factors re-linearised at the current estimate, variables
 * re-ordered by AMD (SuiteSparse) with the newest last, and factored by a block
 * Cholesky. Marginal covariances of one to four variables come from R on demand.
 *
 * Memory: fixed; all buffers come from SmootherCapacities in the constructor and
 * update() allocates nothing (tests count). A full capacity is an error value
 * (kResourceExhausted) naming the capacity, never a crash.
 *
 * Thread contract: thread-bound; one thread calls everything.
 * Ownership: owns its graph and buffers; copies factors in.
 */
class IncrementalSmoother
{
public:
	explicit IncrementalSmoother(const SmootherCapacities &capacities = {}, const SmootherOptions &options = {});
	~IncrementalSmoother();
	IncrementalSmoother(const IncrementalSmoother &) = delete;
	IncrementalSmoother &operator=(const IncrementalSmoother &) = delete;

	/* A new variable with its initial value; returns its id (0, 1, 2, ... in order). */
	Expected<int> addVariable(VariableType type, const Value &initial);
	/* A new factor on existing variables; returns its id. Rejected factors are counted. */
	Expected<int> addFactor(const Factor &factor);

	/*
	 * Brings everything added since the last update into the estimate. A variable
	 * must be determined by the factors added with it (a Point3 needs three residual
	 * rows, a Pose3 six): otherwise kFailedPrecondition and those factors stay
	 * pending. Factors found numerically degenerate are rejected (counted) with
	 * kFailedPrecondition; the smoother stays consistent either way.
	 */
	Status update();
	/* Re-linearises everything at the current estimate and re-orders (a full rebuild). */
	Status relinearize();

	int variableCount() const { return variableCount_; }
	int factorCount() const { return factorCount_; }
	VariableType type(int variable) const { return types_[static_cast<std::size_t>(variable)]; }
	/* Current estimate (the initial value until a first update places the variable). */
	const Value &value(int variable) const { return estimate_[static_cast<std::size_t>(variable)]; }
	const Factor &factor(int id) const { return factors_[static_cast<std::size_t>(id)]; }
	bool isPlaced(int variable) const { return live_.position[static_cast<std::size_t>(variable)] >= 0; }

	/*
	 * Marginal covariance of a variable in its tangent space (dim x dim, top-left of
	 * `out`), or the joint covariance of two (rows and columns a's tangent, then b's).
	 */
	Status marginalCovariance(int variable, Eigen::Matrix<double, 6, 6> &out) const;
	Status jointMarginalCovariance(int a, int b, Eigen::Matrix<double, 12, 12> &out) const;

	/* sum of r^T Omega r over the factors [first, last) that are in the estimate (no robust kernel). */
	double chi2(int first = 0, int last = -1) const;
	double factorChi2(int id) const;

	const SmootherStats &stats() const { return stats_; }

private:
	enum class FactorState : std::uint8_t { kPending, kActive, kRejected };
	enum class Background : std::uint8_t { kIdle, kAssembling, kFactorizing, kCatchingUp };

	/* A square-root factor with the variable order and linearisation point it was built at. */
	struct Layout {
		std::unique_ptr<detail::SquareRootInformation> sri;
		std::vector<int> position, variable_at;
		std::vector<Value> linearization;
	};

	void linearize(int factor, const Layout &layout, detail::LinearFactor &out) const;
	void place(int variable, Layout &layout);
	void unplace(int first_new_position, Layout &layout);
	Status foldPending();
	/* Builds `target` afresh: order, structure, then (if `assemble`) every factor in it. */
	Status prepare(Layout &target, bool include_pending);
	Status rebuild(bool include_pending);
	void finishRebuild(bool include_pending);
	void startBackground();
	Status advanceBackground();
	void switchToNext();
	void refreshEstimates(bool all);
	void updatePeak();

	SmootherCapacities capacities_;
	SmootherOptions options_;
	Layout live_, next_;

	int variableCount_ = 0, factorCount_ = 0;
	std::vector<VariableType> types_;
	std::vector<Value> estimate_;
	std::vector<Factor> factors_;
	std::vector<FactorState> state_;
	std::vector<char> inNext_; /* factor is part of the factor being rebuilt in the background */
	std::vector<int> pending_;
	int pendingCount_ = 0;

	/* Scratch for rebuilds and folds, sized once. */
	std::unique_ptr<detail::LinearFactor[]> linear_;
	std::vector<int> rowsFor_, adjacencyStart_, adjacency_, positionAdjacencyStart_, positionAdjacency_;
	std::vector<int> amdPe_, amdIw_, amdLen_, amdNv_, amdNext_, amdLast_, amdHead_, amdElen_, amdDegree_, amdW_;
	std::vector<int> compact_, dims_, order_;

	Background background_ = Background::kIdle;
	int assembleCursor_ = 0;
	int updatesSinceRebuild_ = 0;
	double lastRebuildFlops_ = 0.0;
	SmootherStats stats_;
};

} /* namespace wayword::smoother */
