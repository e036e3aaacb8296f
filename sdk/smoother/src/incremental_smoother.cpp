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
	sri_ = std::make_unique<detail::SquareRootInformation>(sqrt);

	types_.assign(V, VariableType::kPose2);
	linearization_.assign(V, Value::Zero());
	estimate_.assign(V, Value::Zero());
	position_.assign(V, -1);
	variableAt_.assign(V, -1);
	factors_.assign(F, Factor{});
	state_.assign(F, FactorState::kPending);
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
	linearization_[v] = estimate_[v] = type == VariableType::kPose3 ? pose3Value(translationOf(initial), rotationOf(initial))
									 : initial;
	position_[v] = -1;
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

void IncrementalSmoother::linearize(int id, detail::LinearFactor &out) const
{
	const Factor &f = factors_[static_cast<std::size_t>(id)];
	const int arity = factorArity(f.kind);
	std::array<const Value *, 3> values{};
	for (int k = 0; k < arity; ++k)
		values[static_cast<std::size_t>(k)] = &linearization_[static_cast<std::size_t>(f.variables[static_cast<std::size_t>(k)])];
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
		out.positions[slot] = position_[static_cast<std::size_t>(f.variables[slot])];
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

void IncrementalSmoother::place(int variable)
{
	const auto v = static_cast<std::size_t>(variable);
	const int p = sri_->append(tangentDim(types_[v]));
	position_[v] = p;
	variableAt_[static_cast<std::size_t>(p)] = variable;
	linearization_[v] = estimate_[v];
}

void IncrementalSmoother::unplace(int first_new_position)
{
	for (int p = first_new_position; p < sri_->size(); ++p)
		position_[static_cast<std::size_t>(variableAt_[static_cast<std::size_t>(p)])] = -1;
	sri_->truncate(first_new_position);
}

void IncrementalSmoother::refreshEstimates(bool all)
{
	for (int p = 0; p < sri_->size(); ++p)
		if (all || sri_->changed(p)) {
			const auto v = static_cast<std::size_t>(variableAt_[static_cast<std::size_t>(p)]);
			estimate_[v] = retract(types_[v], linearization_[v], sri_->delta(p));
		}
}

void IncrementalSmoother::updatePeak()
{
	stats_.peak_scalars = std::max(stats_.peak_scalars, sri_->scalarsUsed());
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
			if (position_[static_cast<std::size_t>(v)] < 0)
				rowsFor_[static_cast<std::size_t>(v)] += residualDim(f);
		}
	}
	int undetermined = -1, have = 0;
	for (int i = 0; i < pendingCount_; ++i) {
		const Factor &f = factors_[static_cast<std::size_t>(pending_[static_cast<std::size_t>(i)])];
		for (int k = 0; k < factorArity(f.kind); ++k) {
			const auto v = static_cast<std::size_t>(f.variables[static_cast<std::size_t>(k)]);
			if (position_[v] < 0 && rowsFor_[v] > 0) {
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

	bool rebuildNow = options_.relinearize_every > 0 && updatesSinceRebuild_ >= options_.relinearize_every;
	if (!rebuildNow && pendingCount_ > 0) {
		Status folded = foldPending();
		if (folded.code() == StatusCode::kResourceExhausted)
			rebuildNow = true;
		else if (!folded)
			return folded;
	}
	if (rebuildNow)
		return rebuild(true);
	return Status::ok();
}

Status IncrementalSmoother::foldPending()
{
	int i = 0;
	Status result = Status::ok();
	while (i < pendingCount_) {
		int rows = 0, j = i;
		while (j < pendingCount_) {
			const int d = residualDim(factors_[static_cast<std::size_t>(pending_[static_cast<std::size_t>(j)])]);
			if (rows + d > capacities_.step_rows)
				break;
			rows += d;
			++j;
		}
		const int firstNew = sri_->size();
		for (int c = i; c < j; ++c) {
			const Factor &f = factors_[static_cast<std::size_t>(pending_[static_cast<std::size_t>(c)])];
			for (int k = 0; k < factorArity(f.kind); ++k)
				if (position_[static_cast<std::size_t>(f.variables[static_cast<std::size_t>(k)])] < 0)
					place(f.variables[static_cast<std::size_t>(k)]);
		}
		for (int c = i; c < j; ++c)
			linearize(pending_[static_cast<std::size_t>(c)], linear_[static_cast<std::size_t>(c - i)]);
		const double limit = lastRebuildFlops_ > 0.0 ? options_.fold_cost_ratio * lastRebuildFlops_
							     : std::numeric_limits<double>::infinity();
		Status folded = sri_->fold(linear_.get(), j - i, limit);
		if (!folded) {
			unplace(firstNew);
			if (folded.code() == StatusCode::kResourceExhausted) {
				if (sri_->scalarsUsed() > sri_->scalarCapacity() * 9 / 10)
					++stats_.compactions;
				else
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
	sri_->solve(false);
	refreshEstimates(false);
	updatePeak();
	return result;
}

Status IncrementalSmoother::relinearize()
{
	return rebuild(true);
}

Status IncrementalSmoother::rebuild(bool include_pending)
{
	++stats_.relinearizations;
	updatesSinceRebuild_ = 0;
	/* rowsFor_ marks the variables this rebuild places for the first time. */
	if (include_pending)
		for (int i = 0; i < pendingCount_; ++i) {
			const Factor &f = factors_[static_cast<std::size_t>(pending_[static_cast<std::size_t>(i)])];
			for (int k = 0; k < factorArity(f.kind); ++k) {
				const auto v = static_cast<std::size_t>(f.variables[static_cast<std::size_t>(k)]);
				if (position_[v] < 0) {
					position_[v] = 0;
					rowsFor_[v] = 1;
				}
			}
		}
	/* The current estimate becomes the linearisation point; placed variables get compact numbers by age. */
	int n = 0;
	for (int v = 0; v < variableCount_; ++v) {
		const auto i = static_cast<std::size_t>(v);
		if (position_[i] < 0) {
			compact_[i] = -1;
			continue;
		}
		linearization_[i] = estimate_[i];
		compact_[i] = n;
		order_[static_cast<std::size_t>(n)] = v;
		++n;
	}
	auto inRebuild = [this, include_pending](int id) {
		const FactorState s = state_[static_cast<std::size_t>(id)];
		return s == FactorState::kActive || (include_pending && s == FactorState::kPending);
	};

	/* Variable adjacency (compact numbers), without duplicates or the diagonal. */
	std::fill_n(adjacencyStart_.begin(), n + 1, 0);
	for (int id = 0; id < factorCount_; ++id) {
		if (!inRebuild(id))
			continue;
		const Factor &f = factors_[static_cast<std::size_t>(id)];
		const int arity = factorArity(f.kind);
		for (int a = 0; a < arity; ++a)
			adjacencyStart_[static_cast<std::size_t>(compact_[static_cast<std::size_t>(f.variables[static_cast<std::size_t>(a)])]) + 1] += arity - 1;
	}
	for (int c = 0; c < n; ++c)
		adjacencyStart_[static_cast<std::size_t>(c) + 1] += adjacencyStart_[static_cast<std::size_t>(c)];
	std::copy_n(adjacencyStart_.begin(), n, amdW_.begin()); /* fill cursors */
	for (int id = 0; id < factorCount_; ++id) {
		if (!inRebuild(id))
			continue;
		const Factor &f = factors_[static_cast<std::size_t>(id)];
		const int arity = factorArity(f.kind);
		for (int a = 0; a < arity; ++a)
			for (int b = 0; b < arity; ++b)
				if (a != b) {
					const int ca = compact_[static_cast<std::size_t>(f.variables[static_cast<std::size_t>(a)])];
					const int cb = compact_[static_cast<std::size_t>(f.variables[static_cast<std::size_t>(b)])];
					adjacency_[static_cast<std::size_t>(amdW_[static_cast<std::size_t>(ca)]++)] = cb;
				}
	}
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
	for (int k = 0; k < n; ++k) {
		const int c = amdLast_[static_cast<std::size_t>(k)];
		if (c < n - recent) {
			const int v = order_[static_cast<std::size_t>(c)];
			position_[static_cast<std::size_t>(v)] = p;
			variableAt_[static_cast<std::size_t>(p)] = v;
			++p;
		}
	}
	for (int c = n - recent; c < n; ++c, ++p) {
		const int v = order_[static_cast<std::size_t>(c)];
		position_[static_cast<std::size_t>(v)] = p;
		variableAt_[static_cast<std::size_t>(p)] = v;
	}
	for (int q = 0; q < n; ++q)
		dims_[static_cast<std::size_t>(q)] = tangentDim(types_[static_cast<std::size_t>(variableAt_[static_cast<std::size_t>(q)])]);
	sri_->reset(dims_.data(), n);

	/* The same adjacency by position. */
	int cursor = 0;
	for (int q = 0; q < n; ++q) {
		positionAdjacencyStart_[static_cast<std::size_t>(q)] = cursor;
		const int c = compact_[static_cast<std::size_t>(variableAt_[static_cast<std::size_t>(q)])];
		for (int e = adjacencyStart_[static_cast<std::size_t>(c)]; e < adjacencyStart_[static_cast<std::size_t>(c) + 1]; ++e)
			positionAdjacency_[static_cast<std::size_t>(cursor++)] =
				position_[static_cast<std::size_t>(order_[static_cast<std::size_t>(adjacency_[static_cast<std::size_t>(e)])])];
	}
	positionAdjacencyStart_[static_cast<std::size_t>(n)] = cursor;

	Status status = sri_->buildStructure(positionAdjacencyStart_.data(), positionAdjacency_.data());
	if (status) {
		for (int id = 0; id < factorCount_; ++id)
			if (inRebuild(id)) {
				linearize(id, linear_[0]);
				sri_->assemble(linear_[0]);
			}
		status = sri_->factorize();
	}
	if (!status) {
		if (include_pending && pendingCount_ > 0) {
			/* Leave out what this update brought, refused and counted, and rebuild what was there. */
			for (int v = 0; v < variableCount_; ++v)
				if (rowsFor_[static_cast<std::size_t>(v)] != 0) {
					rowsFor_[static_cast<std::size_t>(v)] = 0;
					position_[static_cast<std::size_t>(v)] = -1;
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
	for (int v = 0; v < variableCount_; ++v)
		rowsFor_[static_cast<std::size_t>(v)] = 0;
	if (include_pending) {
		for (int i = 0; i < pendingCount_; ++i)
			state_[static_cast<std::size_t>(pending_[static_cast<std::size_t>(i)])] = FactorState::kActive;
		pendingCount_ = 0;
	}
	lastRebuildFlops_ = sri_->lastFactorizeFlops();
	sri_->solve(true);
	refreshEstimates(true);
	stats_.nonzeros = sri_->nonZeroScalars();
	updatePeak();
	return Status::ok();
}

Status IncrementalSmoother::marginalCovariance(int variable, Eigen::Matrix<double, 6, 6> &out) const
{
	if (variable < 0 || variable >= variableCount_ || position_[static_cast<std::size_t>(variable)] < 0)
		return makeError(StatusCode::kInvalidArgument, "smoother: variable ", variable, " is not in the estimate");
	out.setZero();
	const int p = position_[static_cast<std::size_t>(variable)];
	return sri_->marginal(&p, 1, out.data(), 6);
}

Status IncrementalSmoother::jointMarginalCovariance(int a, int b, Eigen::Matrix<double, 12, 12> &out) const
{
	for (const int v : {a, b})
		if (v < 0 || v >= variableCount_ || position_[static_cast<std::size_t>(v)] < 0)
			return makeError(StatusCode::kInvalidArgument, "smoother: variable ", v, " is not in the estimate");
	out.setZero();
	const int p[2] = {position_[static_cast<std::size_t>(a)], position_[static_cast<std::size_t>(b)]};
	return sri_->marginal(p, 2, out.data(), 12);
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
