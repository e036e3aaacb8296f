#include "wayword/core/clock.h"

#include <thread>

namespace wayword {

void sleepUntil(Timestamp deadline)
{
	/*
	 * sleep_until on steady_clock maps onto clock_nanosleep(CLOCK_MONOTONIC,
	 * TIMER_ABSTIME), so repeated calls do not accumulate drift.
	 */
	std::this_thread::sleep_until(std::chrono::steady_clock::time_point(
		std::chrono::nanoseconds(deadline)));
}

} /* namespace wayword */
