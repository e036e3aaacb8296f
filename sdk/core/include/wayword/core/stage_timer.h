#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "wayword/core/clock.h"

namespace wayword {

/* Timing of one stage, in milliseconds. */
struct TimingSummary {
	std::uint64_t count = 0; /* every sample ever recorded */
	double median_ms = 0.0;  /* over the most recent window */
	double p99_ms = 0.0;     /* over the most recent window */
	double max_ms = 0.0;     /* over every sample ever recorded */
	double mean_ms = 0.0;    /* over every sample ever recorded */
};

/*
 * StageTimer: per-stage latency statistics with fixed memory.
 *
 * Keeps the last `window` durations in a ring (allocated in the constructor) for
 * median and p99, and running count, mean and maximum over all of them, so a
 * session of any length costs the same memory.
 *
 * Thread contract: thread-bound. record() and summary() from the stage's own
 * thread, or summary() after that thread was joined.
 */
class StageTimer
{
public:
	explicit StageTimer(std::string name, std::size_t window = 4096);

	void record(Duration elapsed);

	/* Median/p99 by selection on a scratch copy: no allocation. */
	TimingSummary summary() const;

	const std::string &name() const { return name_; }

	/* Records the time from construction to destruction. */
	class Scope
	{
	public:
		explicit Scope(StageTimer &timer) : timer_(timer), start_(MonotonicClock::now()) {}
		~Scope() { timer_.record(MonotonicClock::now() - start_); }
		Scope(const Scope &) = delete;
		Scope &operator=(const Scope &) = delete;

	private:
		StageTimer &timer_;
		Timestamp start_;
	};

private:
	std::string name_;
	std::size_t window_;
	std::unique_ptr<Duration[]> samples_;
	std::unique_ptr<Duration[]> scratch_;
	std::uint64_t count_ = 0;
	Duration max_ = 0;
	long double total_ = 0.0L;
};

} /* namespace wayword */
