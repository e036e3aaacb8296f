#include "wayword/core/stage_timer.h"

#include <algorithm>

namespace wayword {

StageTimer::StageTimer(std::string name, std::size_t window)
	: name_(std::move(name)), window_(std::max<std::size_t>(window, 1)),
	  samples_(new Duration[window_]), scratch_(new Duration[window_])
{
}

void StageTimer::record(Duration elapsed)
{
	samples_[count_ % window_] = elapsed;
	++count_;
	max_ = std::max(max_, elapsed);
	total_ += static_cast<long double>(elapsed);
}

TimingSummary StageTimer::summary() const
{
	TimingSummary result;
	result.count = count_;
	if (count_ == 0)
		return result;

	const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(count_, window_));
	Duration *first = scratch_.get();
	std::copy(samples_.get(), samples_.get() + n, first);

	/* Nearest-rank percentiles: the value at rank ceil(p * n). */
	auto rank = [n](double p) {
		std::size_t r = static_cast<std::size_t>(p * static_cast<double>(n) + 0.999999);
		return std::clamp<std::size_t>(r, 1, n) - 1;
	};
	const std::size_t medianRank = rank(0.5);
	std::nth_element(first, first + medianRank, first + n);
	result.median_ms = toMilliseconds(first[medianRank]);
	const std::size_t p99Rank = rank(0.99);
	std::nth_element(first, first + p99Rank, first + n);
	result.p99_ms = toMilliseconds(first[p99Rank]);

	result.max_ms = toMilliseconds(max_);
	result.mean_ms = static_cast<double>(total_ / static_cast<long double>(count_)) * 1e-6;
	return result;
}

} /* namespace wayword */
