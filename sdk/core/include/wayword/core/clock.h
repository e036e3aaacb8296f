#pragma once

// Time in Wayword: every sample carries a Timestamp, signed nanoseconds on the
// device's monotonic clock. Integer nanoseconds keep replay round trips exact, where
// double seconds would lose digits after a few hours of uptime.

#include <chrono>
#include <cstdint>

namespace wayword {

using Timestamp = std::int64_t; /* nanoseconds, monotonic device clock */
using Duration = std::int64_t;  /* nanoseconds */

constexpr Duration kNanosecondsPerSecond = 1'000'000'000;

constexpr double toSeconds(Duration ns) { return static_cast<double>(ns) * 1e-9; }
constexpr double toMilliseconds(Duration ns) { return static_cast<double>(ns) * 1e-6; }
constexpr Duration fromMilliseconds(double ms) { return static_cast<Duration>(ms * 1e6); }

/*
 * MonotonicClock: the host's steady clock in Timestamp units.
 *
 * Thread contract: thread-safe (stateless).
 */
class MonotonicClock
{
public:
	static Timestamp now()
	{
		return std::chrono::duration_cast<std::chrono::nanoseconds>(
			       std::chrono::steady_clock::now().time_since_epoch())
			.count();
	}
};

/* Sleeps until the monotonic clock reads at least `deadline`. */
void sleepUntil(Timestamp deadline);

} /* namespace wayword */
