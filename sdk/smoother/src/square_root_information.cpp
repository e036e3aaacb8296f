#include "square_root_information.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include <Eigen/Cholesky>

namespace wayword::smoother::detail {

namespace {

using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using RowBlock = Eigen::Map<RowMajorMatrix, 0, Eigen::OuterStride<>>;
using ConstRowBlock = Eigen::Map<const RowMajorMatrix, 0, Eigen::OuterStride<>>;
using SmallMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;

/* Rows of the front above the pending rows: room for the block row being eliminated. */
constexpr int kTopRows = 6;

} /* namespace */

SquareRootInformation::SquareRootInformation(const SqrtCapacities &c)
	: frontRows_(c.front_rows), frontWidth_(c.front_width)
{
	const auto n = static_cast<std::size_t>(c.positions);
	dims_.assign(n, 0);
	rows_.assign(n, RowView{});
	cols_.assign(c.blocks, 0);
	colOffset_.assign(c.blocks, 0);
	data_.assign(c.scalars, 0.0);
	delta_.assign(n * 6, 0.0);
	changed_.assign(n, 0);
	touched_.assign(n, 0);
	marker_.assign(n, -1);
	parent_.assign(n, -1);
	childHead_.assign(n, -1);
	childNext_.assign(n, -1);
	list_.assign(n, 0);
	linkHead_.assign(n, -1);
	linkNext_.assign(n, -1);
	nextEntry_.assign(n, 0);
	slot_.assign(n, -1);
	front_.assign(n, 0);
	frontMerge_.assign(n, 0);
	frontOffset_.assign(n, 0);
	positionInFront_.assign(n, -1);
	frontData_.assign(static_cast<std::size_t>(kTopRows + c.front_rows) * static_cast<std::size_t>(c.front_width + 1), 0.0);
	reflect_.assign(static_cast<std::size_t>(c.front_width + 1), 0.0);
	undo_.assign(n, Undo{});
	product_.assign(6 * (6 * n + 1), 0.0);
	solveY_.assign(n * 6, 0.0);
	solveAcc_.assign(n * 6, 0.0);
}

void SquareRootInformation::reset(const int *dims, int count)
{
	size_ = count;
	colTop_ = dataTop_ = 0;
	for (int p = 0; p < count; ++p) {
		const auto i = static_cast<std::size_t>(p);
		dims_[i] = dims[p];
		rows_[i] = RowView{};
		changed_[i] = touched_[i] = 0;
	}
	std::fill(delta_.begin(), delta_.begin() + static_cast<std::ptrdiff_t>(count) * 6, 0.0);
}

int SquareRootInformation::append(int dim)
{
	const int p = size_++;
	const auto i = static_cast<std::size_t>(p);
	dims_[i] = dim;
	rows_[i] = RowView{};
	changed_[i] = touched_[i] = 0;
	std::fill_n(&delta_[i * 6], 6, 0.0);
	return p;
}

void SquareRootInformation::truncate(int count)
{
	size_ = std::min(size_, count);
}

bool SquareRootInformation::allocateRow(int position, int col_count, int width)
{
	const auto need = static_cast<std::size_t>(dims_[static_cast<std::size_t>(position)]) * static_cast<std::size_t>(width + 1);
	if (colTop_ + static_cast<std::size_t>(col_count) > cols_.size() || dataTop_ + need > data_.size())
		return false;
	rows_[static_cast<std::size_t>(position)] = RowView{colTop_, col_count, dataTop_, width};
	colTop_ += static_cast<std::size_t>(col_count);
	dataTop_ += need;
	return true;
}

int SquareRootInformation::findColumn(int position, int col) const
{
	const RowView &row = rows_[static_cast<std::size_t>(position)];
	const int *first = &cols_[row.col_begin];
	const int *last = first + row.col_count;
	const int *it = std::lower_bound(first, last, col);
	if (it == last || *it != col)
		return -1;
	return colOffset_[row.col_begin + static_cast<std::size_t>(it - first)];
}

std::size_t SquareRootInformation::nonZeroScalars() const
{
	std::size_t total = 0;
	for (int p = 0; p < size_; ++p) {
		const RowView &row = rows_[static_cast<std::size_t>(p)];
		if (row.col_count > 0)
			total += static_cast<std::size_t>(dims_[static_cast<std::size_t>(p)]) * static_cast<std::size_t>(row.width);
	}
	return total;
}

Status SquareRootInformation::buildStructure(const int *start, const int *adjacency)
{
	const int n = size_;
	std::fill_n(marker_.begin(), n, -1);
	std::fill_n(childHead_.begin(), n, -1);
	for (int k = 0; k < n; ++k) {
		/* Row k of R: its own neighbours after k, and what its children in the elimination tree fill in. */
		int length = 0;
		list_[static_cast<std::size_t>(length++)] = k;
		marker_[static_cast<std::size_t>(k)] = k;
		for (int e = start[k]; e < start[k + 1]; ++e) {
			const int j = adjacency[e];
			if (j > k && marker_[static_cast<std::size_t>(j)] != k) {
				marker_[static_cast<std::size_t>(j)] = k;
				list_[static_cast<std::size_t>(length++)] = j;
			}
		}
		for (int c = childHead_[static_cast<std::size_t>(k)]; c >= 0; c = childNext_[static_cast<std::size_t>(c)]) {
			const RowView &child = rows_[static_cast<std::size_t>(c)];
			for (int e = 1; e < child.col_count; ++e) {
				const int j = cols_[child.col_begin + static_cast<std::size_t>(e)];
				if (j > k && marker_[static_cast<std::size_t>(j)] != k) {
					marker_[static_cast<std::size_t>(j)] = k;
					list_[static_cast<std::size_t>(length++)] = j;
				}
			}
		}
		std::sort(list_.begin() + 1, list_.begin() + length);
		int width = 0;
		for (int e = 0; e < length; ++e)
			width += dims_[static_cast<std::size_t>(list_[static_cast<std::size_t>(e)])];
		if (!allocateRow(k, length, width))
			return Status(StatusCode::kResourceExhausted, {}); /* the owner names the capacity */
		const RowView &row = rows_[static_cast<std::size_t>(k)];
		int offset = 0;
		for (int e = 0; e < length; ++e) {
			const int j = list_[static_cast<std::size_t>(e)];
			cols_[row.col_begin + static_cast<std::size_t>(e)] = j;
			colOffset_[row.col_begin + static_cast<std::size_t>(e)] = offset;
			offset += dims_[static_cast<std::size_t>(j)];
		}
		std::fill_n(&data_[row.data_begin], static_cast<std::size_t>(dims_[static_cast<std::size_t>(k)]) * static_cast<std::size_t>(width + 1), 0.0);
		const int parent = length > 1 ? list_[1] : -1;
		parent_[static_cast<std::size_t>(k)] = parent;
		if (parent >= 0) {
			childNext_[static_cast<std::size_t>(k)] = childHead_[static_cast<std::size_t>(parent)];
			childHead_[static_cast<std::size_t>(parent)] = k;
		}
	}
	return Status::ok();
}

void SquareRootInformation::assemble(const LinearFactor &f)
{
	for (int x = 0; x < f.count; ++x) {
		const int px = f.positions[static_cast<std::size_t>(x)];
		const int dx = dims_[static_cast<std::size_t>(px)];
		const RowView &row = rows_[static_cast<std::size_t>(px)];
		const int stride = row.width + 1;
		double *base = rowData(px);
		const auto Jx = f.blocks[static_cast<std::size_t>(x)].topLeftCorner(f.rows, dx);
		for (int y = 0; y < f.count; ++y) {
			const int py = f.positions[static_cast<std::size_t>(y)];
			if (py < px)
				continue;
			const int dy = dims_[static_cast<std::size_t>(py)];
			RowBlock target(base + findColumn(px, py), dx, dy, Eigen::OuterStride<>(stride));
			target.noalias() += Jx.transpose().lazyProduct(f.blocks[static_cast<std::size_t>(y)].topLeftCorner(f.rows, dy));
		}
		RowBlock rhs(base + row.width, dx, 1, Eigen::OuterStride<>(stride));
		rhs.noalias() += Jx.transpose().lazyProduct(f.rhs.head(f.rows));
	}
}

Status SquareRootInformation::factorize()
{
	beginFactorize();
	bool done = false;
	return factorizeSome(std::numeric_limits<double>::infinity(), done);
}

void SquareRootInformation::beginFactorize()
{
	factorizeFlops_ = 0.0;
	factorizeCursor_ = 0;
	std::fill_n(linkHead_.begin(), size_, -1);
}

Status SquareRootInformation::factorizeSome(double flop_budget, bool &done)
{
	const int n = size_;
	const double stopAt = factorizeFlops_ + flop_budget;
	done = false;
	for (; factorizeCursor_ < n && factorizeFlops_ < stopAt; ++factorizeCursor_) {
		const int k = factorizeCursor_;
		const RowView &rk = rows_[static_cast<std::size_t>(k)];
		const int dk = dims_[static_cast<std::size_t>(k)];
		const int strideK = rk.width + 1;
		double *K = rowData(k);
		for (int e = 0; e < rk.col_count; ++e)
			slot_[static_cast<std::size_t>(cols_[rk.col_begin + static_cast<std::size_t>(e)])] =
				colOffset_[rk.col_begin + static_cast<std::size_t>(e)];
		/* Subtract what the rows above with a block in column k contribute. */
		for (int i = linkHead_[static_cast<std::size_t>(k)]; i >= 0;) {
			const int nextI = linkNext_[static_cast<std::size_t>(i)];
			const RowView &ri = rows_[static_cast<std::size_t>(i)];
			const int di = dims_[static_cast<std::size_t>(i)];
			const int strideI = ri.width + 1;
			const double *I = rowData(i);
			const auto e0 = static_cast<std::size_t>(nextEntry_[static_cast<std::size_t>(i)]);
			const int offK = colOffset_[e0];
			const int suffix = strideI - offK; /* row i from block column k on, right-hand side included */
			const std::size_t end = ri.col_begin + static_cast<std::size_t>(ri.col_count);
			if (suffix == strideK) {
				/* Same pattern from k on (the common case along chains): subtract in place. */
				for (int r = 0; r < dk; ++r) {
					Eigen::Map<Eigen::VectorXd> target(K + r * strideK, strideK);
					for (int q = 0; q < di; ++q)
						target -= I[q * strideI + offK + r] * Eigen::Map<const Eigen::VectorXd>(I + q * strideI + offK, suffix);
				}
			} else {
				/* B^T (row i suffix) into scratch, then scattered into row k's blocks. */
				for (int r = 0; r < dk; ++r) {
					Eigen::Map<Eigen::VectorXd> product(&product_[static_cast<std::size_t>(r) * static_cast<std::size_t>(suffix)], suffix);
					product.setZero();
					for (int q = 0; q < di; ++q)
						product += I[q * strideI + offK + r] * Eigen::Map<const Eigen::VectorXd>(I + q * strideI + offK, suffix);
				}
				for (std::size_t e = e0; e < end; ++e) {
					const int j = cols_[e];
					const int dj = dims_[static_cast<std::size_t>(j)];
					const int from = colOffset_[e] - offK;
					const int to = slot_[static_cast<std::size_t>(j)];
					for (int r = 0; r < dk; ++r)
						for (int q = 0; q < dj; ++q)
							K[r * strideK + to + q] -= product_[static_cast<std::size_t>(r * suffix + from + q)];
				}
				for (int r = 0; r < dk; ++r)
					K[r * strideK + rk.width] -= product_[static_cast<std::size_t>(r * suffix + suffix - 1)];
			}
			factorizeFlops_ += 2.0 * di * dk * (ri.width - colOffset_[e0] + 1);
			/* Row i's next block column, if any, is where it contributes next. */
			nextEntry_[static_cast<std::size_t>(i)] = static_cast<int>(e0 + 1);
			if (e0 + 1 < end) {
				const int c = cols_[e0 + 1];
				linkNext_[static_cast<std::size_t>(i)] = linkHead_[static_cast<std::size_t>(c)];
				linkHead_[static_cast<std::size_t>(c)] = i;
			}
			i = nextI;
		}
		for (int e = 0; e < rk.col_count; ++e)
			slot_[static_cast<std::size_t>(cols_[rk.col_begin + static_cast<std::size_t>(e)])] = -1;

		/* Diagonal block: H_kk = L L^T; then the rest of the row becomes L^-1 (row). */
		const SmallMatrix A = RowBlock(K, dk, dk, Eigen::OuterStride<>(strideK));
		const Eigen::LLT<SmallMatrix> llt(A);
		if (llt.info() != Eigen::Success || !A.allFinite())
			return makeError(StatusCode::kFailedPrecondition, "the problem is singular at variable position ", k,
					 " (a variable is not constrained by its factors)");
		const SmallMatrix L = llt.matrixL();
		const int rest = strideK - dk;
		for (int r = 0; r < dk; ++r) {
			Eigen::Map<Eigen::VectorXd> rowR(K + r * strideK + dk, rest);
			for (int s = 0; s < r; ++s)
				rowR -= L(r, s) * Eigen::Map<const Eigen::VectorXd>(K + s * strideK + dk, rest);
			rowR /= L(r, r);
		}
		RowBlock(K, dk, dk, Eigen::OuterStride<>(strideK)) = L.transpose();
		factorizeFlops_ += static_cast<double>(dk) * dk * rest;
		nextEntry_[static_cast<std::size_t>(k)] = static_cast<int>(rk.col_begin + 1);
		if (rk.col_count > 1) {
			const int c = cols_[rk.col_begin + 1];
			linkNext_[static_cast<std::size_t>(k)] = linkHead_[static_cast<std::size_t>(c)];
			linkHead_[static_cast<std::size_t>(c)] = k;
		}
		touched_[static_cast<std::size_t>(k)] = 1;
	}
	done = factorizeCursor_ >= n;
	return Status::ok();
}

void SquareRootInformation::compact()
{
	/* Live rows in address order, slid down over the space of rewritten ones. */
	int live = 0;
	for (int p = 0; p < size_; ++p)
		if (rows_[static_cast<std::size_t>(p)].col_count > 0)
			list_[static_cast<std::size_t>(live++)] = p;
	std::sort(list_.begin(), list_.begin() + live, [this](int a, int b) {
		return rows_[static_cast<std::size_t>(a)].data_begin < rows_[static_cast<std::size_t>(b)].data_begin;
	});
	std::size_t colTop = 0, dataTop = 0;
	for (int i = 0; i < live; ++i) {
		RowView &row = rows_[static_cast<std::size_t>(list_[static_cast<std::size_t>(i)])];
		const auto scalars = static_cast<std::size_t>(dims_[static_cast<std::size_t>(list_[static_cast<std::size_t>(i)])]) *
				     static_cast<std::size_t>(row.width + 1);
		const auto count = static_cast<std::size_t>(row.col_count);
		std::memmove(&data_[dataTop], &data_[row.data_begin], scalars * sizeof(double));
		std::memmove(&cols_[colTop], &cols_[row.col_begin], count * sizeof(int));
		std::memmove(&colOffset_[colTop], &colOffset_[row.col_begin], count * sizeof(int));
		row.data_begin = dataTop;
		row.col_begin = colTop;
		dataTop += scalars;
		colTop += count;
	}
	dataTop_ = dataTop;
	colTop_ = colTop;
}

void SquareRootInformation::restore(int undo_count)
{
	for (int u = undo_count; u-- > 0;)
		rows_[static_cast<std::size_t>(undo_[static_cast<std::size_t>(u)].position)] = undo_[static_cast<std::size_t>(u)].row;
}

Status SquareRootInformation::fold(const LinearFactor *factors, int count, double max_flops)
{
	int m = 0;
	for (int f = 0; f < count; ++f)
		m += factors[f].rows;
	if (m > frontRows_)
		return Status(StatusCode::kResourceExhausted, {}); /* expected: the owner rebuilds; no message, no allocation */

	/* Symbolic: the block rows the new rows reach, in order (each row fills in its pattern). */
	int u = 0;
	for (int f = 0; f < count; ++f)
		for (int b = 0; b < factors[f].count; ++b) {
			const int p = factors[f].positions[static_cast<std::size_t>(b)];
			if (positionInFront_[static_cast<std::size_t>(p)] < 0) {
				positionInFront_[static_cast<std::size_t>(p)] = 0;
				front_[static_cast<std::size_t>(u++)] = p;
			}
		}
	std::sort(front_.begin(), front_.begin() + u);
	for (int i = 0; i < u; ++i) {
		const RowView &row = rows_[static_cast<std::size_t>(front_[static_cast<std::size_t>(i)])];
		int added = 0;
		for (int e = 1; e < row.col_count; ++e) {
			const int j = cols_[row.col_begin + static_cast<std::size_t>(e)];
			if (positionInFront_[static_cast<std::size_t>(j)] < 0) {
				positionInFront_[static_cast<std::size_t>(j)] = 0;
				frontMerge_[static_cast<std::size_t>(added++)] = j;
			}
		}
		/* Merge the (sorted) new columns into the unvisited tail, from the back. */
		int a = u - 1, b = added - 1, w = u + added - 1;
		while (b >= 0) {
			if (a > i && front_[static_cast<std::size_t>(a)] > frontMerge_[static_cast<std::size_t>(b)])
				front_[static_cast<std::size_t>(w--)] = front_[static_cast<std::size_t>(a--)];
			else
				front_[static_cast<std::size_t>(w--)] = frontMerge_[static_cast<std::size_t>(b--)];
		}
		u += added;
	}
	int W = 0;
	for (int i = 0; i < u; ++i) {
		frontOffset_[static_cast<std::size_t>(i)] = W;
		W += dims_[static_cast<std::size_t>(front_[static_cast<std::size_t>(i)])];
	}
	double flops = 0.0;
	std::size_t scalars = 0, blocks = 0;
	for (int i = 0; i < u; ++i) {
		const int d = dims_[static_cast<std::size_t>(front_[static_cast<std::size_t>(i)])];
		const int suffix = W - frontOffset_[static_cast<std::size_t>(i)] + 1;
		flops += 2.0 * (d + m) * d * suffix;
		scalars += static_cast<std::size_t>(d) * static_cast<std::size_t>(suffix);
		blocks += static_cast<std::size_t>(u - i);
	}
	auto clearMarks = [this, u]() {
		for (int i = 0; i < u; ++i)
			positionInFront_[static_cast<std::size_t>(front_[static_cast<std::size_t>(i)])] = -1;
	};
	lastFoldFlops_ = flops;
	needsSpace_ = dataTop_ + scalars > data_.size() || colTop_ + blocks > cols_.size();
	if (W > frontWidth_ || flops > max_flops || needsSpace_) {
		clearMarks();
		return Status(StatusCode::kResourceExhausted, {}); /* expected: the owner rebuilds (no message, no allocation) */
	}
	for (int i = 0; i < u; ++i)
		positionInFront_[static_cast<std::size_t>(front_[static_cast<std::size_t>(i)])] = i;

	/* Numeric: the front holds the row being eliminated on top of the pending rows. */
	const int stride = W + 1;
	const int total = kTopRows + m;
	std::fill_n(frontData_.begin(), static_cast<std::size_t>(total) * static_cast<std::size_t>(stride), 0.0);
	auto F = [this, stride](int r, int c) -> double & {
		return frontData_[static_cast<std::size_t>(r) * static_cast<std::size_t>(stride) + static_cast<std::size_t>(c)];
	};
	int r0 = kTopRows;
	for (int f = 0; f < count; ++f) {
		const LinearFactor &lf = factors[f];
		for (int b = 0; b < lf.count; ++b) {
			const int p = lf.positions[static_cast<std::size_t>(b)];
			const int off = frontOffset_[static_cast<std::size_t>(positionInFront_[static_cast<std::size_t>(p)])];
			const int d = dims_[static_cast<std::size_t>(p)];
			for (int r = 0; r < lf.rows; ++r)
				for (int c = 0; c < d; ++c)
					F(r0 + r, off + c) = lf.blocks[static_cast<std::size_t>(b)](r, c);
		}
		for (int r = 0; r < lf.rows; ++r)
			F(r0 + r, W) = lf.rhs[r];
		r0 += lf.rows;
	}

	const std::size_t savedCols = colTop_, savedData = dataTop_;
	int undoCount = 0;
	for (int i = 0; i < u; ++i) {
		const int k = front_[static_cast<std::size_t>(i)];
		const int dk = dims_[static_cast<std::size_t>(k)];
		const int o = frontOffset_[static_cast<std::size_t>(i)];
		bool reached = false;
		for (int r = kTopRows; r < total && !reached; ++r)
			for (int c = o; c < o + dk && !reached; ++c)
				reached = F(r, c) != 0.0;
		if (!reached)
			continue;
		const int top = kTopRows - dk;
		const RowView old = rows_[static_cast<std::size_t>(k)];
		const double *K = rowData(k);
		for (int e = 0; e < old.col_count; ++e) {
			const int c = cols_[old.col_begin + static_cast<std::size_t>(e)];
			const int dc = dims_[static_cast<std::size_t>(c)];
			const int dest = frontOffset_[static_cast<std::size_t>(positionInFront_[static_cast<std::size_t>(c)])];
			const int src = colOffset_[old.col_begin + static_cast<std::size_t>(e)];
			for (int r = 0; r < dk; ++r)
				for (int q = 0; q < dc; ++q)
					F(top + r, dest + q) = K[r * (old.width + 1) + src + q];
		}
		if (old.col_count > 0)
			for (int r = 0; r < dk; ++r)
				F(top + r, W) = K[r * (old.width + 1) + old.width];

		double scale[6];
		for (int j = 0; j < dk; ++j) {
			double s = 0.0;
			for (int r = top; r < total; ++r)
				s += F(r, o + j) * F(r, o + j);
			scale[j] = std::sqrt(s);
		}
		for (int j = 0; j < dk; ++j) {
			const int col = o + j, pr = top + j;
			double norm2 = 0.0;
			for (int r = pr; r < total; ++r)
				norm2 += F(r, col) * F(r, col);
			if (!(norm2 > 0.0) || std::sqrt(norm2) <= 1e-10 * scale[j]) {
				restore(undoCount);
				colTop_ = savedCols;
				dataTop_ = savedData;
				clearMarks();
				return makeError(StatusCode::kFailedPrecondition, "variable at position ", k,
						 " is not determined by its factors (direction ", j, ")");
			}
			const double x0 = F(pr, col);
			const double alpha = x0 > 0.0 ? -std::sqrt(norm2) : std::sqrt(norm2);
			const double v0 = x0 - alpha;
			const double tau = 2.0 / (norm2 - x0 * x0 + v0 * v0);
			const int len = W - col;
			Eigen::Map<Eigen::VectorXd> w(reflect_.data(), len);
			w = v0 * Eigen::Map<const Eigen::VectorXd>(&F(pr, col + 1), len);
			for (int r = pr + 1; r < total; ++r)
				if (F(r, col) != 0.0)
					w += F(r, col) * Eigen::Map<const Eigen::VectorXd>(&F(r, col + 1), len);
			Eigen::Map<Eigen::VectorXd>(&F(pr, col + 1), len) -= (tau * v0) * w;
			for (int r = pr + 1; r < total; ++r)
				if (F(r, col) != 0.0) {
					Eigen::Map<Eigen::VectorXd>(&F(r, col + 1), len) -= (tau * F(r, col)) * w;
					F(r, col) = 0.0;
				}
			F(pr, col) = alpha;
			if (alpha < 0.0)
				Eigen::Map<Eigen::VectorXd>(&F(pr, col), len + 1) *= -1.0;
		}

		/* The new row k: the blocks of the front that are not exactly zero. */
		int ncols = 0, width = 0;
		for (int q = i; q < u; ++q) {
			const int off = frontOffset_[static_cast<std::size_t>(q)];
			const int d = dims_[static_cast<std::size_t>(front_[static_cast<std::size_t>(q)])];
			bool nonzero = q == i;
			for (int r = top; r < kTopRows && !nonzero; ++r)
				for (int c = off; c < off + d && !nonzero; ++c)
					nonzero = F(r, c) != 0.0;
			if (nonzero) {
				frontMerge_[static_cast<std::size_t>(ncols++)] = q;
				width += d;
			}
		}
		undo_[static_cast<std::size_t>(undoCount++)] = Undo{k, old};
		allocateRow(k, ncols, width); /* cannot fail: the bound was checked above */
		const RowView &row = rows_[static_cast<std::size_t>(k)];
		double *out = rowData(k);
		int offset = 0;
		for (int e = 0; e < ncols; ++e) {
			const int q = frontMerge_[static_cast<std::size_t>(e)];
			const int c = front_[static_cast<std::size_t>(q)];
			const int d = dims_[static_cast<std::size_t>(c)];
			cols_[row.col_begin + static_cast<std::size_t>(e)] = c;
			colOffset_[row.col_begin + static_cast<std::size_t>(e)] = offset;
			const int src = frontOffset_[static_cast<std::size_t>(q)];
			for (int r = 0; r < dk; ++r)
				for (int cc = 0; cc < d; ++cc)
					out[r * (width + 1) + offset + cc] = F(top + r, src + cc);
			offset += d;
		}
		for (int r = 0; r < dk; ++r) {
			out[r * (width + 1) + width] = F(top + r, W);
			std::fill(&F(top + r, o), &F(top + r, W) + 1, 0.0);
		}
		touched_[static_cast<std::size_t>(k)] = 1;
	}
	clearMarks();
	return Status::ok();
}

void SquareRootInformation::solve(bool all, double threshold)
{
	/*
	 * Back-substitution that skips what cannot have changed (in the spirit of
	 * iSAM2's wildfire): a row is recomputed only when it was rewritten or a
	 * variable it depends on moved by more than `threshold`.
	 */
	for (int p = size_; p-- > 0;) {
		const auto i = static_cast<std::size_t>(p);
		const RowView &row = rows_[i];
		bool recompute = all || touched_[i] != 0;
		for (int e = 1; e < row.col_count && !recompute; ++e)
			recompute = changed_[static_cast<std::size_t>(cols_[row.col_begin + static_cast<std::size_t>(e)])] != 0;
		touched_[i] = 0;
		if (!recompute || row.col_count == 0) {
			changed_[i] = 0;
			continue;
		}
		const int d = dims_[i];
		const int stride = row.width + 1;
		const int rest = row.width - d;
		const double *K = rowData(p);
		/* The deltas this row depends on, gathered in the row's column order. */
		double *gathered = product_.data();
		for (int e = 1; e < row.col_count; ++e) {
			const auto entry = row.col_begin + static_cast<std::size_t>(e);
			const int c = cols_[entry];
			std::copy_n(&delta_[static_cast<std::size_t>(c) * 6], dims_[static_cast<std::size_t>(c)],
				    gathered + colOffset_[entry] - d);
		}
		const Eigen::Map<const Eigen::VectorXd> g(gathered, rest);
		double x[6];
		for (int r = 0; r < d; ++r)
			x[r] = K[r * stride + row.width] - Eigen::Map<const Eigen::VectorXd>(K + r * stride + d, rest).dot(g);
		for (int r = d; r-- > 0;) {
			double v = x[r];
			for (int q = r + 1; q < d; ++q)
				v -= K[r * stride + q] * x[q];
			x[r] = v / K[r * stride + r];
		}
		double moved = 0.0;
		for (int r = 0; r < d; ++r) {
			moved = std::max(moved, std::abs(x[r] - delta_[i * 6 + static_cast<std::size_t>(r)]));
			delta_[i * 6 + static_cast<std::size_t>(r)] = x[r];
		}
		changed_[i] = all || moved > threshold;
	}
}

Status SquareRootInformation::marginal(const int *positions, int count, double *out, int ld) const
{
	if (count < 1 || count > 4)
		return makeError(StatusCode::kInvalidArgument, "marginal of 1 to 4 variables, not ", count);
	int lowest = size_;
	for (int t = 0; t < count; ++t) {
		if (positions[t] < 0 || positions[t] >= size_ || rows_[static_cast<std::size_t>(positions[t])].col_count == 0)
			return makeError(StatusCode::kInvalidArgument, "marginal of a variable that is not in the factor");
		lowest = std::min(lowest, positions[t]);
	}
	int column = 0;
	for (int t = 0; t < count; ++t) {
		const int s = positions[t];
		for (int j = 0; j < dims_[static_cast<std::size_t>(s)]; ++j, ++column) {
			std::fill(solveY_.begin() + lowest * 6, solveY_.begin() + size_ * 6, 0.0);
			std::fill(solveAcc_.begin() + lowest * 6, solveAcc_.begin() + size_ * 6, 0.0);
			/* R^T y = e_(s, j), forward from s. */
			for (int p = s; p < size_; ++p) {
				const RowView &row = rows_[static_cast<std::size_t>(p)];
				const int d = dims_[static_cast<std::size_t>(p)];
				const int stride = row.width + 1;
				const double *K = rowData(p);
				double *y = &solveY_[static_cast<std::size_t>(p) * 6];
				const double *acc = &solveAcc_[static_cast<std::size_t>(p) * 6];
				for (int r = 0; r < d; ++r) {
					double v = (p == s && r == j ? 1.0 : 0.0) - acc[r];
					for (int q = 0; q < r; ++q)
						v -= K[q * stride + r] * y[q];
					y[r] = v / K[r * stride + r];
				}
				for (int e = 1; e < row.col_count; ++e) {
					const auto entry = row.col_begin + static_cast<std::size_t>(e);
					const int c = cols_[entry];
					double *target = &solveAcc_[static_cast<std::size_t>(c) * 6];
					for (int q = 0; q < dims_[static_cast<std::size_t>(c)]; ++q) {
						double v = 0.0;
						for (int r = 0; r < d; ++r)
							v += K[r * stride + colOffset_[entry] + q] * y[r];
						target[q] += v;
					}
				}
			}
			/* R x = y, backward down to the lowest position asked for (x overwrites y). */
			for (int p = size_; p-- > lowest;) {
				const RowView &row = rows_[static_cast<std::size_t>(p)];
				const int d = dims_[static_cast<std::size_t>(p)];
				const int stride = row.width + 1;
				const double *K = rowData(p);
				double *x = &solveY_[static_cast<std::size_t>(p) * 6];
				for (int r = d; r-- > 0;) {
					double v = x[r];
					for (int q = r + 1; q < d; ++q)
						v -= K[r * stride + q] * x[q];
					for (int e = 1; e < row.col_count; ++e) {
						const auto entry = row.col_begin + static_cast<std::size_t>(e);
						const int c = cols_[entry];
						const double *xc = &solveY_[static_cast<std::size_t>(c) * 6];
						for (int q = 0; q < dims_[static_cast<std::size_t>(c)]; ++q)
							v -= K[r * stride + colOffset_[entry] + q] * xc[q];
					}
					x[r] = v / K[r * stride + r];
				}
			}
			int rowOut = 0;
			for (int t2 = 0; t2 < count; ++t2) {
				const int p = positions[t2];
				for (int q = 0; q < dims_[static_cast<std::size_t>(p)]; ++q, ++rowOut)
					out[column * ld + rowOut] = solveY_[static_cast<std::size_t>(p) * 6 + static_cast<std::size_t>(q)];
			}
		}
	}
	return Status::ok();
}

} /* namespace wayword::smoother::detail */
