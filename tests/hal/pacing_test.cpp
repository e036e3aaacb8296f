#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "temp_dir.h"
#include "wayword/hal/replay_source.h"

namespace wayword::hal {
namespace {

/* Wall time to deliver every sample unpaced: what decoding alone costs on this machine. */
Duration unpacedDuration()
{
	ReplayOptions options;
	options.deliver_imu = false;
	Expected<std::unique_ptr<ReplaySource>> source = ReplaySource::open(test::tinyReplayDir(), options);
	if (!source)
		return 0;
	Sample sample;
	const Timestamp start = MonotonicClock::now();
	while ((*source)->next(sample).isOk()) {
	}
	return MonotonicClock::now() - start;
}

/*
 * Pacing: no sample may come before its due time (recording offset / speed). How
 * late one comes depends on the machine: when decoding alone takes more than half
 * of the paced duration (a sanitizer build on a loaded machine at 4x), lateness
 * measures the decoder, not the pacing, and only earliness and completeness are
 * checked. Otherwise lateness is bounded loosely per sample and tightly for the
 * median, which catches drift and missing sleeps.
 */
void checkPacing(double speed)
{
	const Duration decoding = unpacedDuration();
	ReplayOptions options;
	options.speed = speed;
	options.deliver_imu = false; /* keeps the test short: 80 samples over 2 s */
	Expected<std::unique_ptr<ReplaySource>> source = ReplaySource::open(test::tinyReplayDir(), options);
	ASSERT_TRUE(source);
	Sample sample;
	Timestamp wallStart = 0, streamStart = 0, streamEnd = 0;
	Duration worstLate = 0;
	std::vector<Duration> lateness;
	int count = 0;
	for (;;) {
		Status status = (*source)->next(sample);
		const Timestamp now = MonotonicClock::now();
		if (status.code() == StatusCode::kEndOfStream)
			break;
		ASSERT_TRUE(status.isOk());
		const Timestamp t = sampleTimestamp(sample);
		streamEnd = t;
		if (count++ == 0) {
			wallStart = now;
			streamStart = t;
			continue;
		}
		const Duration due = static_cast<Duration>(static_cast<double>(t - streamStart) / speed);
		const Duration actual = now - wallStart;
		EXPECT_GE(actual + 200'000, due) << "sample delivered early"; /* 0.2 ms slack for clock reads */
		worstLate = std::max(worstLate, actual - due);
		lateness.push_back(actual - due);
	}
	EXPECT_EQ(count, 80);
	const Duration paced = static_cast<Duration>(static_cast<double>(streamEnd - streamStart) / speed);
	if (decoding > paced / 2) {
		std::printf("decoding alone takes %.0f ms of the %.0f ms paced: lateness not checked on this machine\n",
			    static_cast<double>(decoding) / 1e6, static_cast<double>(paced) / 1e6);
		return;
	}
	std::nth_element(lateness.begin(), lateness.begin() + static_cast<long>(lateness.size() / 2), lateness.end());
	EXPECT_LT(lateness[lateness.size() / 2], 100'000'000) << "median lateness over 100 ms";
	EXPECT_LT(worstLate, 1'000'000'000) << "a sample came over 1 s late";
}

TEST(ReplayPacing, RealTime) { checkPacing(1.0); }
TEST(ReplayPacing, FourTimesRealTime) { checkPacing(4.0); }

TEST(ReplayPacing, AsFastAsPossibleDoesNotSleep)
{
	ReplayOptions options;
	options.deliver_imu = false;
	Expected<std::unique_ptr<ReplaySource>> source = ReplaySource::open(test::tinyReplayDir(), options);
	ASSERT_TRUE(source);
	const Timestamp start = MonotonicClock::now();
	Sample sample;
	while ((*source)->next(sample).isOk()) {
	}
	/* 2 s of recording; unpaced it must take less. */
	EXPECT_LT(MonotonicClock::now() - start, 2'000'000'000);
}

} /* namespace */
} /* namespace wayword::hal */
