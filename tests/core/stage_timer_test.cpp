#include <gtest/gtest.h>

#include "allocation_counter.h"
#include "wayword/core/stage_timer.h"

namespace wayword {
namespace {

TEST(StageTimer, EmptySummaryIsZero)
{
	StageTimer timer("spot");
	TimingSummary summary = timer.summary();
	EXPECT_EQ(summary.count, 0u);
	EXPECT_EQ(summary.max_ms, 0.0);
}

TEST(StageTimer, MedianP99MaxOfKnownSamples)
{
	StageTimer timer("spot", 1000);
	/* 1..100 ms */
	for (int ms = 100; ms >= 1; --ms)
		timer.record(fromMilliseconds(ms));
	TimingSummary summary = timer.summary();
	EXPECT_EQ(summary.count, 100u);
	EXPECT_DOUBLE_EQ(summary.median_ms, 50.0);
	EXPECT_DOUBLE_EQ(summary.p99_ms, 99.0);
	EXPECT_DOUBLE_EQ(summary.max_ms, 100.0);
	EXPECT_DOUBLE_EQ(summary.mean_ms, 50.5);
}

TEST(StageTimer, WindowKeepsRecentSamplesButMaxIsGlobal)
{
	StageTimer timer("map", 10);
	timer.record(fromMilliseconds(500));
	for (int i = 0; i < 10; ++i)
		timer.record(fromMilliseconds(2));
	TimingSummary summary = timer.summary();
	EXPECT_EQ(summary.count, 11u);
	EXPECT_DOUBLE_EQ(summary.median_ms, 2.0);
	EXPECT_DOUBLE_EQ(summary.p99_ms, 2.0);
	EXPECT_DOUBLE_EQ(summary.max_ms, 500.0);
}

TEST(StageTimer, RecordAndSummaryAllocateNothing)
{
	StageTimer timer("spot", 256);
	test::AllocationScope scope;
	for (int i = 0; i < 1000; ++i) {
		StageTimer::Scope timed(timer);
	}
	TimingSummary summary = timer.summary();
	EXPECT_EQ(summary.count, 1000u);
	EXPECT_EQ(scope.allocations(), 0u);
}

} /* namespace */
} /* namespace wayword */
