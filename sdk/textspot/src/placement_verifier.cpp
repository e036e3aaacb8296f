#include "wayword/textspot/placement_verifier.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace wayword::textspot {

PlacementVerifier::PlacementVerifier(std::size_t words, int max_rows, int max_cols)
    : maxRows_(std::max(1, max_rows)), maxCols_(std::max(1, max_cols)), rowTaps_(maxRows_, kRows), columnTaps_(maxCols_, kCols),
      rows_(static_cast<std::size_t>(maxCols_)), placed_(static_cast<std::size_t>(kRows) * kCols), narrow_(placed_.size()),
      cells_(static_cast<std::size_t>(kCellRows) * kCellCols * kBins), features_(kFeatures, 0.0f), weights_(words), bias_(words, 0.0f)
{
}

bool PlacementVerifier::describe(const cv::Mat &gray, float from, float to)
{
	if (gray.empty() || gray.type() != CV_8UC1 || gray.rows > maxRows_ || gray.cols > maxCols_ || !(from < to))
		return false;
	const int x0 = std::clamp(static_cast<int>(from * static_cast<float>(gray.cols)), 0, gray.cols - 1);
	const int x1 = std::clamp(static_cast<int>(std::ceil(to * static_cast<float>(gray.cols))), x0 + 1, gray.cols);
	const int span = x1 - x0;
	if (!rowTaps_.build(gray.rows, kRows) || !columnTaps_.build(span, kCols))
		return false;
	/* Area means when shrinking, linear when growing (as the decoder normalises): a row down, then along it. */
	for (int y = 0; y < kRows; ++y) {
		rowTaps_.accumulateRow(y, [&gray, x0](int r) { return gray.ptr<std::uint8_t>(r) + x0; }, span, rows_.data());
		const float *row = rows_.data();
		for (int x = 0; x < kCols; ++x)
			placed_[static_cast<std::size_t>(y * kCols + x)] = columnTaps_.applyUnit([row](int k) { return row[k]; }, x);
	}
	gradients();
	return true;
}

namespace {

/* The perspective map of the unit square onto a quad (corners in the order (0,0), (1,0), (1,1), (0,1)). */
struct SquareToQuad {
	double a = 0, b = 0, c = 0, d = 0, e = 0, f = 0, g = 0, h = 0;

	bool fit(const std::array<float, 8> &q)
	{
		const double x0 = q[0], y0 = q[1], x1 = q[2], y1 = q[3], x2 = q[4], y2 = q[5], x3 = q[6], y3 = q[7];
		const double sx = x0 - x1 + x2 - x3, sy = y0 - y1 + y2 - y3;
		if (std::abs(sx) < 1e-9 && std::abs(sy) < 1e-9) { /* a parallelogram: affine */
			a = x1 - x0, b = x3 - x0, c = x0, d = y1 - y0, e = y3 - y0, f = y0, g = h = 0.0;
			return true;
		}
		const double dx1 = x1 - x2, dx2 = x3 - x2, dy1 = y1 - y2, dy2 = y3 - y2;
		const double den = dx1 * dy2 - dx2 * dy1;
		if (std::abs(den) < 1e-12)
			return false;
		g = (sx * dy2 - dx2 * sy) / den;
		h = (dx1 * sy - sx * dy1) / den;
		a = x1 - x0 + g * x1, b = x3 - x0 + h * x3, c = x0;
		d = y1 - y0 + g * y1, e = y3 - y0 + h * y3, f = y0;
		return true;
	}
};

} /* namespace */

bool PlacementVerifier::describeQuad(const cv::Mat &gray, const std::array<float, 8> &quad, int columns)
{
	if (gray.empty() || gray.type() != CV_8UC1)
		return false;
	for (int k = 0; k < 4; ++k) {
		const float u = quad[static_cast<std::size_t>(2 * k)], v = quad[static_cast<std::size_t>(2 * k + 1)];
		if (!(u >= 0.0f && v >= 0.0f && u <= static_cast<float>(gray.cols - 1) && v <= static_cast<float>(gray.rows - 1)))
			return false;
	}
	const auto side = [&quad](int i, int j) {
		return std::hypot(quad[static_cast<std::size_t>(2 * j)] - quad[static_cast<std::size_t>(2 * i)],
				  quad[static_cast<std::size_t>(2 * j + 1)] - quad[static_cast<std::size_t>(2 * i + 1)]);
	};
	const float across = std::max(side(0, 1), side(3, 2)), up = std::max(side(0, 3), side(1, 2));
	SquareToQuad map;
	if (std::min(side(0, 1), side(3, 2)) < 1.0f || std::min(side(0, 3), side(1, 2)) < 1.0f || !map.fit(quad))
		return false;
	const int n = std::clamp(columns, 2, kCols);
	/* Samples a cell side: about a pixel apart, at most two (a large quad aliases a little; its gradients barely change). */
	const int perRow = std::clamp(static_cast<int>(std::ceil(up / kRows)), 1, 2);
	const int perColumn = std::clamp(static_cast<int>(std::ceil(across / static_cast<float>(n))), 1, 2);
	const float weight = 1.0f / static_cast<float>(perRow * perColumn);
	const int lastX = gray.cols - 1, lastY = gray.rows - 1;
	float *out = n == kCols ? placed_.data() : narrow_.data();
	/*
	 * Along a row of samples the map's numerators and denominator are linear in s: they
	 * are stepped, and each sample costs one division. Every sample lies inside the quad,
	 * whose corners lie in the frame, so only the far neighbour needs a bound.
	 */
	const int samples = n * perColumn;
	const float ds = 1.0f / static_cast<float>(samples);
	const float a = static_cast<float>(map.a) * ds, d = static_cast<float>(map.d) * ds, g = static_cast<float>(map.g) * ds;
	for (int y = 0; y < kRows; ++y) {
		float *row = out + static_cast<std::size_t>(y * kCols);
		std::fill(row, row + n, 0.0f);
		for (int j = 0; j < perRow; ++j) {
			const double t = (y + (j + 0.5) / perRow) / kRows;
			float un = static_cast<float>(map.b * t + map.c) + 0.5f * a, vn = static_cast<float>(map.e * t + map.f) + 0.5f * d;
			float w = static_cast<float>(map.h * t + 1.0) + 0.5f * g;
			for (int x = 0; x < n; ++x) {
				float sum = 0.0f;
				for (int i = 0; i < perColumn; ++i, un += a, vn += d, w += g) {
					const float inverse = 1.0f / w;
					const float u = std::max(0.0f, un * inverse), v = std::max(0.0f, vn * inverse);
					const int u0 = std::min(static_cast<int>(u), lastX), v0 = std::min(static_cast<int>(v), lastY);
					const int u1 = std::min(u0 + 1, lastX);
					const float fu = u - static_cast<float>(u0), fv = v - static_cast<float>(v0);
					const std::uint8_t *r0 = gray.ptr<std::uint8_t>(v0), *r1 = gray.ptr<std::uint8_t>(std::min(v0 + 1, lastY));
					const float top = r0[u0] + fu * (static_cast<float>(r0[u1]) - r0[u0]);
					const float bottom = r1[u0] + fu * (static_cast<float>(r1[u1]) - r1[u0]);
					sum += top + fv * (bottom - top);
				}
				row[x] += sum * weight;
			}
		}
	}
	if (n < kCols) /* stretched across, linearly between the sampled columns' centres */
		for (int y = 0; y < kRows; ++y) {
			const float *row = &narrow_[static_cast<std::size_t>(y * kCols)];
			float *into = &placed_[static_cast<std::size_t>(y * kCols)];
			for (int x = 0; x < kCols; ++x) {
				const float at = std::clamp((static_cast<float>(x) + 0.5f) * static_cast<float>(n) / kCols - 0.5f, 0.0f, static_cast<float>(n - 1));
				const int i0 = std::min(static_cast<int>(at), n - 2);
				const float share = at - static_cast<float>(i0);
				into[x] = row[i0] + share * (row[i0 + 1] - row[i0]);
			}
		}
	gradients();
	return true;
}

void PlacementVerifier::gradients()
{
	std::fill(cells_.begin(), cells_.end(), 0.0f);
	constexpr float kPi = std::numbers::pi_v<float>;
	constexpr float kBinsPerRadian = kBins / kPi;
	float magnitude[kCols], position[kCols];
	for (int y = 0; y < kRows; ++y) {
		const float *up = &placed_[static_cast<std::size_t>(std::max(0, y - 1) * kCols)];
		const float *down = &placed_[static_cast<std::size_t>(std::min(kRows - 1, y + 1) * kCols)];
		const float *row = &placed_[static_cast<std::size_t>(y * kCols)];
		/*
		 * A row's magnitudes and bin positions first, in a loop of selects the compiler
		 * vectorises (std::atan2 a pixel was most of describe()'s time), then their votes.
		 * Central differences, the border replicated. Unsigned: the gradient turned into
		 * the upper half-plane, so dark-on-light and light-on-dark text read alike; its
		 * angle there from a minimax polynomial of the arctangent on [0, 1] (error under
		 * 1e-5 rad; the bins are 20 degrees wide).
		 */
		for (int x = 0; x < kCols; ++x) {
			const float rawX = row[x + 1 < kCols ? x + 1 : kCols - 1] - row[x > 0 ? x - 1 : 0], rawY = down[x] - up[x];
			const float gx = rawY < 0.0f ? -rawX : rawX, gy = std::abs(rawY);
			const float ax = std::abs(gx);
			const float a = std::min(ax, gy) / std::max(std::max(ax, gy), 1e-20f);
			const float s = a * a;
			float r = ((-0.0464964749f * s + 0.15931422f) * s - 0.327622764f) * s * a + a;
			r = gy > ax ? 0.5f * kPi - r : r;
			r = gx < 0.0f ? kPi - r : r;
			magnitude[x] = std::sqrt(gx * gx + gy * gy);
			position[x] = r * kBinsPerRadian - 0.5f;
		}
		float *cellRow = &cells_[static_cast<std::size_t>((y / kCell) * kCellCols * kBins)];
		for (int x = 0; x < kCols; ++x) {
			/* Shared linearly between the two nearest bins' centres, wrapping at pi. */
			const float lower = std::floor(position[x]);
			const float share = position[x] - lower;
			const int b0 = (static_cast<int>(lower) + kBins) % kBins, b1 = b0 + 1 < kBins ? b0 + 1 : 0;
			float *cell = cellRow + (x / kCell) * kBins;
			cell[b0] += magnitude[x] * (1.0f - share);
			cell[b1] += magnitude[x] * share;
		}
	}
	for (int by = 0; by < kBlockRows; ++by)
		for (int bx = 0; bx < kBlockCols; ++bx) {
			float *block = &features_[static_cast<std::size_t>(by * kBlockCols + bx) * kBlockFeatures];
			for (int k = 0; k < 4; ++k) {
				const float *cell = &cells_[static_cast<std::size_t>(((by + k / 2) * kCellCols + bx + k % 2) * kBins)];
				std::copy_n(cell, kBins, block + k * kBins);
			}
			/* L2, clipped at 0.2, L2 again: one strong edge does not drown the block's others. */
			for (int pass = 0; pass < 2; ++pass) {
				float sum = 0.0f;
				for (std::size_t i = 0; i < kBlockFeatures; ++i)
					sum += block[i] * block[i];
				const float scale = 1.0f / std::sqrt(sum + 1e-6f);
				for (std::size_t i = 0; i < kBlockFeatures; ++i)
					block[i] = pass == 0 ? std::min(0.2f, block[i] * scale) : block[i] * scale;
			}
		}
}

bool PlacementVerifier::hasModel(int word) const
{
	return word >= 0 && static_cast<std::size_t>(word) < weights_.size() && !weights_[static_cast<std::size_t>(word)].empty();
}

float PlacementVerifier::logit(int word) const
{
	const std::vector<float> &w = weights_[static_cast<std::size_t>(word)];
	float z = bias_[static_cast<std::size_t>(word)];
	for (std::size_t i = 0; i < w.size(); ++i)
		z += w[i] * features_[i];
	return z;
}

Status PlacementVerifier::setModel(int word, float bias, std::span<const float> weights)
{
	if (word < 0 || static_cast<std::size_t>(word) >= weights_.size())
		return makeError(StatusCode::kInvalidArgument, "verifier: no word ", word);
	if (weights.size() != kFeatures)
		return makeError(StatusCode::kInvalidArgument, "verifier: ", weights.size(), " weights (", kFeatures, " expected)");
	if (!std::isfinite(bias) || !std::all_of(weights.begin(), weights.end(), [](float v) { return std::isfinite(v); }))
		return makeError(StatusCode::kInvalidArgument, "verifier: a weight or the bias is not finite");
	weights_[static_cast<std::size_t>(word)].assign(weights.begin(), weights.end());
	bias_[static_cast<std::size_t>(word)] = bias;
	return Status::ok();
}

std::size_t PlacementVerifier::models() const
{
	return static_cast<std::size_t>(std::count_if(weights_.begin(), weights_.end(), [](const std::vector<float> &w) { return !w.empty(); }));
}

void PlacementVerifier::clear()
{
	for (std::vector<float> &w : weights_)
		w.clear();
	std::fill(bias_.begin(), bias_.end(), 0.0f);
}

} /* namespace wayword::textspot */
