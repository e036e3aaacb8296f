#include "wayword/textspot/placement_verifier.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace wayword::textspot {

PlacementVerifier::PlacementVerifier(std::size_t words, int max_rows, int max_cols)
    : maxRows_(std::max(1, max_rows)), maxCols_(std::max(1, max_cols)), rowTaps_(maxRows_, kRows), columnTaps_(maxCols_, kCols),
      rows_(static_cast<std::size_t>(maxCols_)), placed_(static_cast<std::size_t>(kRows) * kCols),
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
