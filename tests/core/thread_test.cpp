#include <gtest/gtest.h>

#include <pthread.h>
#include <sched.h>

#include <atomic>

#include "wayword/core/thread.h"

namespace wayword {
namespace {

TEST(Thread, FormatsCoreLists)
{
	EXPECT_EQ(formatCoreList({0, 1, 2, 3, 6}), "0-3,6");
	EXPECT_EQ(formatCoreList({1}), "1");
	EXPECT_EQ(formatCoreList({}), "none");
}

TEST(Thread, RunsPinnedOnTheRequestedCore)
{
	const std::vector<int> cores = availableCores();
	ASSERT_FALSE(cores.empty());
	const int core = cores.back();
	std::atomic<int> seenCpu{-1};
	std::atomic<int> allowedCount{0};
	Expected<PinnedThread> thread = PinnedThread::start({"ww-test", core}, [&] {
		cpu_set_t set;
		CPU_ZERO(&set);
		pthread_getaffinity_np(pthread_self(), sizeof(set), &set);
		allowedCount = CPU_COUNT(&set);
		seenCpu = sched_getcpu();
	});
	ASSERT_TRUE(thread) << thread.status().toString();
	EXPECT_EQ(thread->core(), core);
	thread->join();
	EXPECT_EQ(allowedCount.load(), 1);
	EXPECT_EQ(seenCpu.load(), core);
}

TEST(Thread, MissingCoreIsAClearError)
{
	std::atomic<bool> ran{false};
	Expected<PinnedThread> thread = PinnedThread::start({"ww-missing", 4095}, [&] { ran = true; });
	ASSERT_FALSE(thread);
	EXPECT_EQ(thread.status().code(), StatusCode::kUnavailable);
	EXPECT_NE(thread.status().message().find("core 4095 is not available"), std::string::npos)
		<< thread.status().message();
	EXPECT_NE(thread.status().message().find("ww-missing"), std::string::npos);
	EXPECT_FALSE(ran);
}

TEST(Thread, NegativeCoreOtherThanMinusOneIsRejected)
{
	Expected<PinnedThread> thread = PinnedThread::start({"ww-bad", -5}, [] {});
	ASSERT_FALSE(thread);
	EXPECT_EQ(thread.status().code(), StatusCode::kInvalidArgument);
}

TEST(Thread, UnpinnedThreadRunsAndJoinsOnDestruction)
{
	std::atomic<int> runs{0};
	{
		Expected<PinnedThread> thread = PinnedThread::start({"ww-free", -1}, [&] { ++runs; });
		ASSERT_TRUE(thread);
	}
	EXPECT_EQ(runs.load(), 1);
}

TEST(Thread, PinCurrentThreadChecksTheCore)
{
	EXPECT_EQ(pinCurrentThread(4095).code(), StatusCode::kUnavailable);
}

} /* namespace */
} /* namespace wayword */
