#include "wayword/textspot/resample_taps.h"

namespace wayword::textspot {

ResampleTaps::ResampleTaps(int max_inputs, int max_outputs) : maxInputs_(std::max(1, max_inputs)), maxOutputs_(std::max(1, max_outputs))
{
	first_.resize(static_cast<std::size_t>(maxOutputs_) + 1);
	const std::size_t taps = static_cast<std::size_t>(maxInputs_) + 2 * static_cast<std::size_t>(maxOutputs_);
	source_.resize(taps);
	weight_.resize(taps);
	unit_.resize(taps);
	divisor_.resize(static_cast<std::size_t>(maxOutputs_));
}

bool ResampleTaps::build(int n, int m)
{
	if (n < 1 || m < 1 || n > maxInputs_ || m > maxOutputs_)
		return false;
	n_ = n, m_ = m;
	/* The terms of sampleAt(), one by one: apply() then sums them in the same order. */
	const double scale = static_cast<double>(n) / m;
	int tap = 0;
	for (int i = 0; i < m; ++i) {
		first_[static_cast<std::size_t>(i)] = tap;
		if (scale >= 1.0) {
			const double a = i * scale, b = std::min<double>((i + 1) * scale, n);
			for (int k = static_cast<int>(a); k < b; ++k, ++tap) {
				source_[static_cast<std::size_t>(tap)] = k;
				weight_[static_cast<std::size_t>(tap)] = std::min<double>(k + 1, b) - std::max<double>(k, a);
			}
			divisor_[static_cast<std::size_t>(i)] = b - a;
		} else {
			const double x = std::clamp((i + 0.5) * scale - 0.5, 0.0, static_cast<double>(n - 1));
			const int k = static_cast<int>(x);
			const double f = x - k;
			source_[static_cast<std::size_t>(tap)] = k;
			weight_[static_cast<std::size_t>(tap++)] = 1.0 - f;
			source_[static_cast<std::size_t>(tap)] = std::min(k + 1, n - 1);
			weight_[static_cast<std::size_t>(tap++)] = f;
			divisor_[static_cast<std::size_t>(i)] = 1.0;
		}
	}
	first_[static_cast<std::size_t>(m)] = tap;
	for (int i = 0; i < m; ++i)
		for (int t = first_[static_cast<std::size_t>(i)]; t < first_[static_cast<std::size_t>(i) + 1]; ++t)
			unit_[static_cast<std::size_t>(t)] = static_cast<float>(weight_[static_cast<std::size_t>(t)] / divisor_[static_cast<std::size_t>(i)]);
	return true;
}

} /* namespace wayword::textspot */
