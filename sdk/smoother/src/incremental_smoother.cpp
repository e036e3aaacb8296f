#include "wayword/smoother/incremental_smoother.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <amd.h>

#include "square_root_information.h"

namespace wayword::smoother {

IncrementalSmoother::IncrementalSmoother(const SmootherCapacities &capacities, const SmootherOptions &options)
	: capacities_(capacities), options_(options)
{
	capacities_.variables = std::max(1, capacities_.variables);
	capacities_.factors = std::max(1, capacities_.factors);
	capacities_.step_rows = std::max(6, capacities_.step_rows);
	capacities_.front_width = std::max(12, capacities_.front_width);
	const auto V = static_cast<std::size_t>(capacities_.variables);
	const auto F = static_cast<std::size_t>(capacities_.factors);
	detail::SqrtCapacities sqrt;
	sqrt.positions = capacities_.variables;
	sqrt.scalars = capacities_.nonzeros;
	sqrt.blocks = capacities_.nonzeros / 4 + V;
	sqrt.front_rows = capacities_.step_rows;
	sqrt.front_width = capacities_.front_width;
	auto makeLayout = [&](Layout &layout) {
		layout.sri = std::make_unique<detail::SquareRootInformation>(sqrt);
		layout.position.assign(V, -1);
		layout.variable_at.assign(V, -1);
		layout.linearization.assign(V, Value::Zero());
	};
	makeLayout(live_);
	if (options_.background_flops_per_update > 0.0)
		makeLayout(next_);

	types_.assign(V, VariableType::kPose2);
	estimate_.assign(V, Value::Zero());
	factors_.assign(F, Factor{});
	state_.assign(F, FactorState::kPending);
	inNext_.assign(F, 0);
	pending_.assign(F, 0);
	linear_ = std::make_unique<detail::LinearFactor[]>(static_cast<std::size_t>(capacities_.step_rows));
	rowsFor_.assign(V, 0);
	/* Each factor links at most three variables: six directed pairs. */
	const std::size_t pairs = 6 * F;
	adjacencyStart_.assign(V + 1, 0);
	adjacency_.assign(pairs, 0);
	positionAdjacencyStart_.assign(V + 1, 0);
	positionAdjacency_.assign(pairs, 0);
	amdPe_.assign(V, 0);
	amdIw_.assign(pairs + pairs / 5 + 2 * V + 16, 0);
	amdLen_.assign(V, 0);
	amdNv_.assign(V, 0);
	amdNext_.assign(V, 0);
	amdLast_.assign(V, 0);
	amdHead_.assign(V, 0);
	amdElen_.assign(V, 0);
	amdDegree_.assign(V, 0);
	amdW_.assign(V, 0);
	compact_.assign(V, -1);
	dims_.assign(V, 0);
	order_.assign(V, 0);
}

IncrementalSmoother::~IncrementalSmoother() = default;

Expected<int> IncrementalSmoother::addVariable(VariableType type, const Value &initial)
{
	if (variableCount_ >= capacities_.variables)
		return makeError(StatusCode::kResourceExhausted, "smoother: all ", capacities_.variables,
				 " variables are in use (raise capacities.variables)");
	if (!isValidValue(type, initial))
		return makeError(StatusCode::kInvalidArgument, "smoother: the initial value of a new ", variableTypeName(type),
				 " is not finite (or not a unit quaternion)");
	const auto v = static_cast<std::size_t>(variableCount_);
	types_[v] = type;
	estimate_[v] = type == VariableType::kPose3 ? pose3Value(translationOf(initial), rotationOf(initial)) : initial;
	live_.position[v] = -1;
	if (next_.sri)
		next_.position[v] = -1;
	return variableCount_++;
}

Expected<int> IncrementalSmoother::addFactor(const Factor &factor)
{
	auto reject = [this](Status status) {
		++stats_.rejected_factors;
		return status;
	};
	if (factorCount_ >= capacities_.factors)
		return reject(makeError(StatusCode::kResourceExhausted, "smoother: all ", capacities_.factors,
					" factors are in use (raise capacities.factors)"));
	Status valid = validateFactor(factor);
	if (!valid)
		return reject(valid);
	for (int k = 0; k < factorArity(factor.kind); ++k) {
		const int v = factor.variables[static_cast<std::size_t>(k)];
		if (v >= variableCount_)
			return reject(makeError(StatusCode::kInvalidArgument, "smoother: ", factorKindName(factor.kind),
						" factor names variable ", v, ", which does not exist"));
		if (types_[static_cast<std::size_t>(v)] != requiredType(factor, k))
			return reject(makeError(StatusCode::kInvalidArgument, "smoother: ", factorKindName(factor.kind),
						" factor needs a ", variableTypeName(requiredType(factor, k)), " as variable ", k,
						"; variable ", v, " is a ", variableTypeName(types_[static_cast<std::size_t>(v)])));
		for (int k2 = 0; k2 < k; ++k2)
			if (factor.variables[static_cast<std::size_t>(k2)] == v)
				return reject(makeError(StatusCode::kInvalidArgument, "smoother: ", factorKindName(factor.kind),
							" factor names variable ", v, " twice"));
	}
	const int id = factorCount_++;
	factors_[static_cast<std::size_t>(id)] = factor;
	state_[static_cast<std::size_t>(id)] = FactorState::kPending;
	pending_[static_cast<std::size_t>(pendingCount_++)] = id;
	return id;
}

void IncrementalSmoother::linearize(int id, const Layout &layout, detail::LinearFactor &out) const
{
	const Factor &f = factors_[static_cast<std::size_t>(id)];
	const int arity = factorArity(f.kind);
	std::array<const Value *, 3> values{};
	for (int k = 0; k < arity; ++k)
		values[static_cast<std::size_t>(k)] = &layout.linearization[static_cast<std::size_t>(f.variables[static_cast<std::size_t>(k)])];
	ResidualVector r;
	evaluateFactor(f, values, r, &out.blocks);
	const int d = residualDim(f);
	const Eigen::Matrix<double, 6, 6> &R = f.sqrt_information;
	/* Whitening by the upper-triangular R, written out (sizes are at most 6). */
	double e[6] = {0, 0, 0, 0, 0, 0};
	double squared = 0.0;
	for (int i = 0; i < d; ++i) {
		for (int j = i; j < d; ++j)
			e[i] += R(i, j) * r[j];
		squared += e[i] * e[i];
	}
	/* Robust kernels by iteratively re-weighted least squares: rows scaled by sqrt(w). */
	const double w = std::sqrt(robustWeight(f, squared));
	out.rows = d;
	out.count = arity;
	for (int k = 0; k < arity; ++k) {
		const auto slot = static_cast<std::size_t>(k);
		const int dim = tangentDim(types_[static_cast<std::size_t>(f.variables[slot])]);
		out.positions[slot] = layout.position[static_cast<std::size_t>(f.variables[slot])];
		JacobianBlock &J = out.blocks[slot];
		for (int c = 0; c < dim; ++c)
			for (int i = 0; i < d; ++i) {
				double v = 0.0;
				for (int j = i; j < d; ++j)
					v += R(i, j) * J(j, c);
				J(i, c) = w * v; /* row i only reads rows j >= i, which are still unscaled */
			}
	}
	for (int i = 0; i < d; ++i)
		out.rhs[i] = -w * e[i];
}

void IncrementalSmoother::place(int variable, Layout &layout)
{
	const auto v = static_cast<std::size_t>(variable);
	const int p = layout.sri->append(tangentDim(types_[v]));
	layout.position[v] = p;
	layout.variable_at[static_cast<std::size_t>(p)] = variable;
	layout.linearization[v] = estimate_[v];
}

void IncrementalSmoother::unplace(int first_new_position, Layout &layout)
{
	for (int p = first_new_position; p < layout.sri->size(); ++p)
		layout.position[static_cast<std::size_t>(layout.variable_at[static_cast<std::size_t>(p)])] = -1;
	layout.sri->truncate(first_new_position);
}

void IncrementalSmoother::refreshEstimates(bool all)
{
	const detail::SquareRootInformation &sri = *live_.sri;
	for (int p = 0; p < sri.size(); ++p)
		if (all || sri.changed(p)) {
			const auto v = static_cast<std::size_t>(live_.variable_at[static_cast<std::size_t>(p)]);
			estimate_[v] = retract(types_[v], live_.linearization[v], sri.delta(p));
		}
}

void IncrementalSmoother::updatePeak()
{
	stats_.peak_scalars = std::max(stats_.peak_scalars, live_.sri->scalarsUsed());
}

Status IncrementalSmoother::update()
{
	++stats_.updates;
	++updatesSinceRebuild_;
	/* A new variable must be determined by the factors that bring it. */
	for (int i = 0; i < pendingCount_; ++i) {
		const Factor &f = factors_[static_cast<std::size_t>(pending_[static_cast<std::size_t>(i)])];
		for (int k = 0; k < factorArity(f.kind); ++k) {
			const int v = f.variables[static_cast<std::size_t>(k)];
			if (live_.position[static_cast<std::size_t>(v)] < 0)
				rowsFor_[static_cast<std::size_t>(v)] += residualDim(f);
		}
	}
	int undetermined = -1, have = 0;
	for (int i = 0; i < pendingCount_; ++i) {
		const Factor &f = factors_[static_cast<std::size_t>(pending_[static_cast<std::size_t>(i)])];
		for (int k = 0; k < factorArity(f.kind); ++k) {
			const auto v = static_cast<std::size_t>(f.variables[static_cast<std::size_t>(k)]);
			if (live_.position[v] < 0 && rowsFor_[v] > 0) {
				if (undetermined < 0 && rowsFor_[v] < tangentDim(types_[v])) {
					undetermined = static_cast<int>(v);
					have = rowsFor_[v];
				}
				rowsFor_[v] = 0;
			}
		}
	}
	if (undetermined >= 0)
		return makeError(StatusCode::kFailedPrecondition, "smoother: variable ", undetermined, " (",
				 variableTypeName(types_[static_cast<std::size_t>(undetermined)]), ") has ", have, " of the ",
				 tangentDim(types_[static_cast<std::size_t>(undetermined)]),
				 " residual rows it needs; its factors stay pending until more arrive");

	const bool due = options_.relinearize_every > 0 && updatesSinceRebuild_ >= options_.relinearize_every;
	const bool background = next_.sri != nullptr && lastRebuildFlops_ > options_.sync_rebuild_flops;
	if (due && !background)
		return rebuild(true);
	if (pendingCount_ > 0) {
		Status folded = foldPending();
		if (folded.code() == StatusCode::kResourceExhausted)
			return rebuild(true);
		if (!folded)
			return folded;
	}
	if (due && background_ == Background::kIdle)
		startBackground();
	if (background_ != Background::kIdle)
		return advanceBackground();
	return Status::ok();
}

Status IncrementalSmoother::foldPending()
{
	int i = 0;
	bool reorderAfter = false;
	Status result = Status::ok();
	detail::SquareRootInformation &sri = *live_.sri;
	while (i < pendingCount_) {
		int rows = 0, j = i;
		while (j < pendingCount_) {
			const int d = residualDim(factors_[static_cast<std::size_t>(pending_[static_cast<std::size_t>(j)])]);
			if (rows + d > capacities_.step_rows)
				break;
			rows += d;
			++j;
		}
		const int firstNew = sri.size();
		for (int c = i; c < j; ++c) {
			const Factor &f = factors_[static_cast<std::size_t>(pending_[static_cast<std::size_t>(c)])];
			for (int k = 0; k < factorArity(f.kind); ++k)
				if (live_.position[static_cast<std::size_t>(f.variables[static_cast<std::size_t>(k)])] < 0)
					place(f.variables[static_cast<std::size_t>(k)], live_);
		}
		for (int c = i; c < j; ++c)
			linearize(pending_[static_cast<std::size_t>(c)], live_, linear_[static_cast<std::size_t>(c - i)]);
		const double limit = lastRebuildFlops_ > 0.0 ? options_.fold_cost_ratio * lastRebuildFlops_
							     : std::numeric_limits<double>::infinity();
		Status folded = sri.fold(linear_.get(), j - i, limit);
		if (folded.code() == StatusCode::kResourceExhausted && sri.foldNeedsSpace()) {
			/* Reclaim the space of rows earlier folds rewrote, and try again. */
			sri.compact();
			++stats_.compactions;
			folded = sri.fold(linear_.get(), j - i, limit);
		}
		if (folded.code() == StatusCode::kResourceExhausted && !sri.foldNeedsSpace() && next_.sri &&
		    lastRebuildFlops_ > options_.sync_rebuild_flops) {
			/* A costly fold (a long loop): do it, and re-order in the background (once it is in). */
			reorderAfter = true;
			folded = sri.fold(linear_.get(), j - i, std::numeric_limits<double>::infinity());
		}
		if (!folded) {
			unplace(firstNew, live_);
			if (folded.code() == StatusCode::kResourceExhausted) {
				++stats_.fill_rebuilds;
			} else {
				/* Degenerate factors: refused and counted, the rest stays consistent. */
				for (int c = i; c < j; ++c) {
					state_[static_cast<std::size_t>(pending_[static_cast<std::size_t>(c)])] = FactorState::kRejected;
					++stats_.rejected_factors;
				}
				i = j;
				folded.prepend("smoother: factors rejected");
			}
			result = folded;
			break;
		}
		for (int c = i; c < j; ++c)
			state_[static_cast<std::size_t>(pending_[static_cast<std::size_t>(c)])] = FactorState::kActive;
		++stats_.folds;
		i = j;
	}
	/* What was folded or rejected leaves the pending list. */
	std::copy(pending_.begin() + i, pending_.begin() + pendingCount_, pending_.begin());
	pendingCount_ -= i;
	sri.solve(false, options_.wildfire_threshold);
	refreshEstimates(false);
	updatePeak();
	if (reorderAfter && background_ == Background::kIdle)
		startBackground();
	return result;
}

Status IncrementalSmoother::relinearize()
{
	return rebuild(true);
}

Status IncrementalSmoother::prepare(Layout &target, bool include_pending)
{
	const bool intoLive = &target == &live_;
	if (!intoLive)
		std::fill_n(target.position.begin(), variableCount_, -1);
	/* rowsFor_ marks the variables this rebuild places for the first time. */
	if (include_pending)
		for (int i = 0; i < pendingCount_; ++i) {
			const Factor &f = factors_[static_cast<std::size_t>(pending_[static_cast<std::size_t>(i)])];
			for (int k = 0; k < factorArity(f.kind); ++k) {
				const auto v = static_cast<std::size_t>(f.variables[static_cast<std::size_t>(k)]);
				if (live_.position[v] < 0) {
					live_.position[v] = 0;
					rowsFor_[v] = 1;
				}
			}
		}
	/* The current estimate becomes the linearisation point; placed variables get compact numbers by age. */
	int n = 0;
	for (int v = 0; v < variableCount_; ++v) {
		const auto i = static_cast<std::size_t>(v);
		if (live_.position[i] < 0) {
			compact_[i] = -1;
			continue;
		}
		target.linearization[i] = estimate_[i];
		compact_[i] = n;
		order_[static_cast<std::size_t>(n)] = v;
		++n;
	}
	auto inSet = [this, include_pending](int id) {
		const FactorState s = state_[static_cast<std::size_t>(id)];
		return s == FactorState::kActive || (include_pending && s == FactorState::kPending);
	};

	/* Variable adjacency (compact numbers), without duplicates or the diagonal: count, then fill. */
	auto forEachPair = [&](auto &&visit) {
		for (int id = 0; id < factorCount_; ++id) {
			if (!inSet(id))
				continue;
			const Factor &f = factors_[static_cast<std::size_t>(id)];
			const int arity = factorArity(f.kind);
			for (int a = 0; a < arity; ++a)
				for (int b = 0; b < arity; ++b)
					if (a != b)
						visit(compact_[static_cast<std::size_t>(f.variables[static_cast<std::size_t>(a)])],
						      compact_[static_cast<std::size_t>(f.variables[static_cast<std::size_t>(b)])]);
		}
	};
	std::fill_n(adjacencyStart_.begin(), n + 1, 0);
	forEachPair([&](int ca, int) { ++adjacencyStart_[static_cast<std::size_t>(ca) + 1]; });
	for (int c = 0; c < n; ++c)
		adjacencyStart_[static_cast<std::size_t>(c) + 1] += adjacencyStart_[static_cast<std::size_t>(c)];
	std::copy_n(adjacencyStart_.begin(), n, amdW_.begin()); /* fill cursors */
	forEachPair([&](int ca, int cb) { adjacency_[static_cast<std::size_t>(amdW_[static_cast<std::size_t>(ca)]++)] = cb; });
	/* Deduplicate each row in place (amdHead_ serves as a marker). */
	std::fill_n(amdHead_.begin(), n, -1);
	int written = 0;
	for (int c = 0; c < n; ++c) {
		const int begin = adjacencyStart_[static_cast<std::size_t>(c)], end = adjacencyStart_[static_cast<std::size_t>(c) + 1];
		adjacencyStart_[static_cast<std::size_t>(c)] = written;
		for (int e = begin; e < end; ++e) {
			const int j = adjacency_[static_cast<std::size_t>(e)];
			if (amdHead_[static_cast<std::size_t>(j)] != c) {
				amdHead_[static_cast<std::size_t>(j)] = c;
				adjacency_[static_cast<std::size_t>(written++)] = j;
			}
		}
	}
	adjacencyStart_[static_cast<std::size_t>(n)] = written;

	/* Fill-reducing order: AMD (amd_2 works in our buffers and destroys its copy of the graph). */
	for (int c = 0; c < n; ++c) {
		amdPe_[static_cast<std::size_t>(c)] = adjacencyStart_[static_cast<std::size_t>(c)];
		amdLen_[static_cast<std::size_t>(c)] = adjacencyStart_[static_cast<std::size_t>(c) + 1] - adjacencyStart_[static_cast<std::size_t>(c)];
	}
	std::copy_n(adjacency_.begin(), written, amdIw_.begin());
	if (n > 0) {
		double control[AMD_CONTROL], info[AMD_INFO];
		amd_defaults(control);
		amd_2(n, amdPe_.data(), amdIw_.data(), amdLen_.data(), static_cast<int>(amdIw_.size()), written, amdNv_.data(),
		      amdNext_.data(), amdLast_.data(), amdHead_.data(), amdElen_.data(), amdDegree_.data(), amdW_.data(),
		      control, info);
	}
	/* amdLast_[k] is the k-th variable to eliminate; the newest few go last, in age order (iSAM). */
	const int recent = std::min(n, std::max(0, options_.recent_last));
	int p = 0;
	auto assign = [&](int c) {
		const int v = order_[static_cast<std::size_t>(c)];
		target.position[static_cast<std::size_t>(v)] = p;
		target.variable_at[static_cast<std::size_t>(p)] = v;
		++p;
	};
	for (int k = 0; k < n; ++k)
		if (amdLast_[static_cast<std::size_t>(k)] < n - recent)
			assign(amdLast_[static_cast<std::size_t>(k)]);
	for (int c = n - recent; c < n; ++c)
		assign(c);
	for (int q = 0; q < n; ++q)
		dims_[static_cast<std::size_t>(q)] = tangentDim(types_[static_cast<std::size_t>(target.variable_at[static_cast<std::size_t>(q)])]);
	target.sri->reset(dims_.data(), n);

	/* The same adjacency by position. */
	int cursor = 0;
	for (int q = 0; q < n; ++q) {
		positionAdjacencyStart_[static_cast<std::size_t>(q)] = cursor;
		const int c = compact_[static_cast<std::size_t>(target.variable_at[static_cast<std::size_t>(q)])];
		for (int e = adjacencyStart_[static_cast<std::size_t>(c)]; e < adjacencyStart_[static_cast<std::size_t>(c) + 1]; ++e)
			positionAdjacency_[static_cast<std::size_t>(cursor++)] =
				target.position[static_cast<std::size_t>(order_[static_cast<std::size_t>(adjacency_[static_cast<std::size_t>(e)])])];
	}
	positionAdjacencyStart_[static_cast<std::size_t>(n)] = cursor;
	Status built = target.sri->buildStructure(positionAdjacencyStart_.data(), positionAdjacency_.data());
	if (!built && intoLive)
		return makeError(StatusCode::kResourceExhausted, "smoother: the square-root factor of ", n,
				 " variables needs more than the ", capacities_.nonzeros,
				 " scalars of the nonzeros capacity; raise capacities.nonzeros");
	return built;
}

Status IncrementalSmoother::rebuild(bool include_pending)
{
	background_ = Background::kIdle; /* a rebuild in the background is overtaken */
	++stats_.relinearizations;
	updatesSinceRebuild_ = 0;
	Status status = prepare(live_, include_pending);
	if (status) {
		for (int id = 0; id < factorCount_; ++id) {
			const FactorState s = state_[static_cast<std::size_t>(id)];
			if (s == FactorState::kActive || (include_pending && s == FactorState::kPending)) {
				linearize(id, live_, linear_[0]);
				live_.sri->assemble(linear_[0]);
			}
		}
		status = live_.sri->factorize();
	}
	if (!status) {
		if (include_pending && pendingCount_ > 0) {
			/* Leave out what this update brought, refused and counted, and rebuild what was there. */
			for (int v = 0; v < variableCount_; ++v)
				if (rowsFor_[static_cast<std::size_t>(v)] != 0) {
					rowsFor_[static_cast<std::size_t>(v)] = 0;
					live_.position[static_cast<std::size_t>(v)] = -1;
				}
			for (int i = 0; i < pendingCount_; ++i)
				state_[static_cast<std::size_t>(pending_[static_cast<std::size_t>(i)])] = FactorState::kRejected;
			stats_.rejected_factors += static_cast<std::uint64_t>(pendingCount_);
			pendingCount_ = 0;
			Status again = rebuild(false);
			if (!again)
				return again;
			return status.prepend("smoother: the factors of this update were rejected");
		}
		return status;
	}
	finishRebuild(include_pending);
	return Status::ok();
}

void IncrementalSmoother::finishRebuild(bool include_pending)
{
	for (int v = 0; v < variableCount_; ++v)
		rowsFor_[static_cast<std::size_t>(v)] = 0;
	if (include_pending) {
		for (int i = 0; i < pendingCount_; ++i)
			state_[static_cast<std::size_t>(pending_[static_cast<std::size_t>(i)])] = FactorState::kActive;
		pendingCount_ = 0;
	}
	lastRebuildFlops_ = live_.sri->lastFactorizeFlops();
	live_.sri->solve(true, options_.wildfire_threshold);
	refreshEstimates(true);
	stats_.nonzeros = live_.sri->nonZeroScalars();
	updatePeak();
}

void IncrementalSmoother::startBackground()
{
	updatesSinceRebuild_ = 0;
	for (int id = 0; id < factorCount_; ++id)
		inNext_[static_cast<std::size_t>(id)] = state_[static_cast<std::size_t>(id)] == FactorState::kActive;
	if (!prepare(next_, false)) {
		background_ = Background::kIdle; /* no room for it: the live factor carries on */
		++stats_.background_abandoned;
		return;
	}
	assembleCursor_ = 0;
	background_ = Background::kAssembling;
}

Status IncrementalSmoother::advanceBackground()
{
	/* Rough cost of linearising and assembling one factor, in flops. */
	constexpr double kAssembleFlops = 2000.0;
	double budget = options_.background_flops_per_update;
	detail::SquareRootInformation &sri = *next_.sri;
	if (background_ == Background::kAssembling) {
		for (; assembleCursor_ < factorCount_ && budget > 0.0; ++assembleCursor_)
			if (inNext_[static_cast<std::size_t>(assembleCursor_)]) {
				linearize(assembleCursor_, next_, linear_[0]);
				sri.assemble(linear_[0]);
				budget -= kAssembleFlops;
			}
		if (assembleCursor_ < factorCount_)
			return Status::ok();
		sri.beginFactorize();
		background_ = Background::kFactorizing;
	}
	if (background_ == Background::kFactorizing) {
		if (budget <= 0.0)
			return Status::ok();
		bool done = false;
		if (!sri.factorizeSome(budget, done)) {
			background_ = Background::kIdle; /* numerically singular at the new point: keep the live factor */
			++stats_.background_abandoned;
			return Status::ok();
		}
		if (!done)
			return Status::ok();
		background_ = Background::kCatchingUp;
		return Status::ok();
	}
	/* Catching up: what the live factor received meanwhile, folded into the new one. */
	for (int v = 0; v < variableCount_; ++v)
		if (live_.position[static_cast<std::size_t>(v)] >= 0 && next_.position[static_cast<std::size_t>(v)] < 0)
			place(v, next_);
	/* Small chunks within the budget, at least one per update so that it always catches up. */
	constexpr int kCatchUpRows = 12;
	int id = 0;
	while (budget > 0.0) {
		int count = 0, rows = 0;
		for (; id < factorCount_; ++id) {
			if (inNext_[static_cast<std::size_t>(id)] || state_[static_cast<std::size_t>(id)] != FactorState::kActive)
				continue;
			const int d = residualDim(factors_[static_cast<std::size_t>(id)]);
			if (count > 0 && rows + d > kCatchUpRows)
				break;
			linearize(id, next_, linear_[static_cast<std::size_t>(count)]);
			inNext_[static_cast<std::size_t>(id)] = 1;
			rows += d;
			++count;
		}
		if (count == 0) {
			switchToNext();
			return Status::ok();
		}
		Status folded = sri.fold(linear_.get(), count, std::numeric_limits<double>::infinity());
		if (!folded && sri.foldNeedsSpace()) {
			sri.compact();
			folded = sri.fold(linear_.get(), count, std::numeric_limits<double>::infinity());
		}
		if (!folded) {
			background_ = Background::kIdle; /* cannot catch up: keep the live factor */
			++stats_.background_abandoned;
			return Status::ok();
		}
		budget -= sri.lastFoldFlops();
	}
	return Status::ok();
}

void IncrementalSmoother::switchToNext()
{
	std::swap(live_, next_);
	background_ = Background::kIdle;
	++stats_.relinearizations;
	++stats_.background_rebuilds;
	lastRebuildFlops_ = live_.sri->lastFactorizeFlops();
	live_.sri->solve(true, options_.wildfire_threshold);
	refreshEstimates(true);
	stats_.nonzeros = live_.sri->nonZeroScalars();
	updatePeak();
}

Status IncrementalSmoother::marginalCovariance(int variable, Eigen::Matrix<double, 6, 6> &out) const
{
	if (variable < 0 || variable >= variableCount_ || live_.position[static_cast<std::size_t>(variable)] < 0)
		return makeError(StatusCode::kInvalidArgument, "smoother: variable ", variable, " is not in the estimate");
	out.setZero();
	const int p = live_.position[static_cast<std::size_t>(variable)];
	return live_.sri->marginal(&p, 1, out.data(), 6);
}

Status IncrementalSmoother::jointMarginalCovariance(int a, int b, Eigen::Matrix<double, 12, 12> &out) const
{
	for (const int v : {a, b})
		if (v < 0 || v >= variableCount_ || live_.position[static_cast<std::size_t>(v)] < 0)
			return makeError(StatusCode::kInvalidArgument, "smoother: variable ", v, " is not in the estimate");
	out.setZero();
	const int p[2] = {live_.position[static_cast<std::size_t>(a)], live_.position[static_cast<std::size_t>(b)]};
	return live_.sri->marginal(p, 2, out.data(), 12);
}

double IncrementalSmoother::factorChi2(int id) const
{
	const Factor &f = factors_[static_cast<std::size_t>(id)];
	std::array<const Value *, 3> values{};
	for (int k = 0; k < factorArity(f.kind); ++k)
		values[static_cast<std::size_t>(k)] = &estimate_[static_cast<std::size_t>(f.variables[static_cast<std::size_t>(k)])];
	ResidualVector r;
	evaluateFactor(f, values, r, nullptr);
	const int d = residualDim(f);
	return (f.sqrt_information.topLeftCorner(d, d).triangularView<Eigen::Upper>() * r.head(d)).squaredNorm();
}

double IncrementalSmoother::chi2(int first, int last) const
{
	if (last < 0 || last > factorCount_)
		last = factorCount_;
	double total = 0.0;
	for (int id = std::max(0, first); id < last; ++id)
		if (state_[static_cast<std::size_t>(id)] == FactorState::kActive)
			total += factorChi2(id);
	return total;
}

} /* namespace wayword::smoother */
