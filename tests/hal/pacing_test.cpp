#include <gtest/gtest.h>

#include "temp_dir.h"
#include "wayword/hal/replay_source.h"

namespace wayword::hal {
namespace {

/*
 * Pacing: no sample may come before its due time (recording offset / speed); how
 * late it comes depends on the machine, so only a loose bound is asserted there.
 */
void checkPacing(double speed)
{
	ReplayOptions options;
	options.speed = speed;
	options.deliver_imu = false; /* keeps the test short: 80 samples over 2 s */
	Expected<std::unique_ptr<ReplaySource>> source = ReplaySource::open(test::tinyReplayDir(), options);
	ASSERT_TRUE(source);
	Sample sample;
	Timestamp wallStart = 0, streamStart = 0;
	Duration worstLate = 0;
	int count = 0;
	for (;;) {
		Status status = (*source)->next(sample);
		const Timestamp now = MonotonicClock::now();
		if (status.code() == StatusCode::kEndOfStream)
			break;
		ASSERT_TRUE(status.isOk());
		const Timestamp t = sampleTimestamp(sample);
		if (count++ == 0) {
			wallStart = now;
			streamStart = t;
			continue;
		}
		const Duration due = static_cast<Duration>(static_cast<double>(t - streamStart) / speed);
		const Duration actual = now - wallStart;
		EXPECT_GE(actual + 200'000, due) << "sample delivered early"; /* 0.2 ms slack for clock reads */
		worstLate = std::max(worstLate, actual - due);
	}
	EXPECT_EQ(count, 80);
	EXPECT_LT(worstLate, 250'000'000) << "a sample came over 250 ms late";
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
