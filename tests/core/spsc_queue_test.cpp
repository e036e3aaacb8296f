#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <thread>
#include <vector>

#include "allocation_counter.h"
#include "wayword/core/spsc_queue.h"

namespace wayword {
namespace {

std::unique_ptr<SpscQueue<int>> makeQueue(std::size_t capacity, OverflowPolicy policy)
{
	auto queue = SpscQueue<int>::create(capacity, policy);
	EXPECT_TRUE(queue);
	return std::move(*queue);
}

TEST(SpscQueue, RejectsZeroCapacity)
{
	auto queue = SpscQueue<int>::create(0, OverflowPolicy::kDropOldest);
	ASSERT_FALSE(queue);
	EXPECT_EQ(queue.status().code(), StatusCode::kInvalidArgument);
}

TEST(SpscQueue, FifoOrder)
{
	auto queue = makeQueue(4, OverflowPolicy::kDropOldest);
	for (int i = 0; i < 4; ++i)
		EXPECT_EQ(queue->push(i), PushResult::kPushed);
	EXPECT_EQ(queue->sizeApprox(), 4u);
	int value = -1;
	for (int i = 0; i < 4; ++i) {
		ASSERT_TRUE(queue->tryPop(value));
		EXPECT_EQ(value, i);
	}
	EXPECT_FALSE(queue->tryPop(value));
}

TEST(SpscQueue, DropOldestKeepsNewestAndCounts)
{
	auto queue = makeQueue(3, OverflowPolicy::kDropOldest);
	for (int i = 0; i < 10; ++i)
		queue->push(i);
	EXPECT_EQ(queue->dropped(), 7u);
	EXPECT_EQ(queue->pushed(), 10u);
	int value = -1;
	for (int expected : {7, 8, 9}) {
		ASSERT_TRUE(queue->tryPop(value));
		EXPECT_EQ(value, expected);
	}
	EXPECT_FALSE(queue->tryPop(value));
	EXPECT_EQ(queue->popped(), 3u);
}

TEST(SpscQueue, RejectNewestKeepsOldestAndCounts)
{
	auto queue = makeQueue(2, OverflowPolicy::kRejectNewest);
	EXPECT_EQ(queue->push(1), PushResult::kPushed);
	EXPECT_EQ(queue->push(2), PushResult::kPushed);
	EXPECT_EQ(queue->push(3), PushResult::kRejected);
	EXPECT_EQ(queue->rejected(), 1u);
	int value = 0;
	ASSERT_TRUE(queue->tryPop(value));
	EXPECT_EQ(value, 1);
}

TEST(SpscQueue, DroppedElementIsReleasedAtOnce)
{
	auto queue = SpscQueue<std::shared_ptr<int>>::create(1, OverflowPolicy::kDropOldest);
	ASSERT_TRUE(queue);
	auto first = std::make_shared<int>(1);
	(*queue)->push(first);
	EXPECT_EQ(first.use_count(), 2);
	EXPECT_EQ((*queue)->push(std::make_shared<int>(2)), PushResult::kPushedDroppedOldest);
	/* A pooled frame must go back to its pool when dropped, not when overwritten. */
	EXPECT_EQ(first.use_count(), 1);
}

TEST(SpscQueue, PopWaitTimesOutAndSeesClose)
{
	auto queue = makeQueue(2, OverflowPolicy::kDropOldest);
	int value = 0;
	EXPECT_EQ(queue->popWait(value, 1'000'000), PopResult::kTimeout);
	queue->push(5);
	queue->close();
	EXPECT_EQ(queue->popWait(value, 1'000'000), PopResult::kPopped);
	EXPECT_EQ(value, 5);
	EXPECT_EQ(queue->popWait(value, 1'000'000), PopResult::kClosed);
}

TEST(SpscQueue, PushAndPopAllocateNothing)
{
	auto queue = makeQueue(8, OverflowPolicy::kDropOldest);
	int value = 0;
	test::AllocationScope scope;
	for (int i = 0; i < 10000; ++i) {
		queue->push(i);
		if (i % 3 == 0)
			(void)queue->tryPop(value);
	}
	EXPECT_EQ(scope.allocations(), 0u);
}

/*
 * Two threads, the consumer slower than the producer so that drops happen. Every
 * element carries a sequence number: the consumer must see strictly increasing
 * numbers (FIFO, nothing duplicated), and pops + drops must account for every push.
 */
TEST(SpscQueue, TwoThreadsWithDropsLoseNothingUncounted)
{
	struct Item {
		std::uint64_t sequence = 0;
		std::uint64_t check = 0; /* sequence * 3 + 1: detects torn elements */
	};
	auto created = SpscQueue<Item>::create(16, OverflowPolicy::kDropOldest);
	ASSERT_TRUE(created);
	SpscQueue<Item> &queue = **created;
	constexpr std::uint64_t kCount = 200000;

	std::atomic<bool> torn{false};
	std::atomic<bool> outOfOrder{false};
	std::uint64_t received = 0;
	std::thread consumer([&] {
		Item item;
		std::uint64_t last = 0;
		bool first = true;
		for (;;) {
			PopResult result = queue.popWait(item, 2'000'000'000);
			if (result == PopResult::kClosed)
				break;
			if (result != PopResult::kPopped)
				continue;
			if (item.check != item.sequence * 3 + 1)
				torn = true;
			if (!first && item.sequence <= last)
				outOfOrder = true;
			first = false;
			last = item.sequence;
			++received;
			if (received % 64 == 0)
				std::this_thread::yield(); /* fall behind now and then */
		}
	});
	for (std::uint64_t i = 0; i < kCount; ++i)
		queue.push(Item{i, i * 3 + 1});
	queue.close();
	consumer.join();

	EXPECT_FALSE(torn);
	EXPECT_FALSE(outOfOrder);
	EXPECT_EQ(queue.pushed(), kCount);
	EXPECT_EQ(received, queue.popped());
	EXPECT_EQ(queue.popped() + queue.dropped(), kCount);
}

TEST(SpscQueue, TwoThreadsRejectNewestDeliversInOrder)
{
	auto queue = makeQueue(4, OverflowPolicy::kRejectNewest);
	constexpr int kCount = 50000;
	std::vector<int> received;
	received.reserve(kCount);
	std::thread consumer([&] {
		int value = 0;
		while (queue->popWait(value, 2'000'000'000) != PopResult::kClosed)
			received.push_back(value);
	});
	for (int i = 0; i < kCount; ++i) {
		while (queue->push(i) == PushResult::kRejected)
			std::this_thread::yield();
	}
	queue->close();
	consumer.join();
	ASSERT_EQ(received.size(), static_cast<std::size_t>(kCount));
	for (int i = 0; i < kCount; ++i)
		ASSERT_EQ(received[static_cast<std::size_t>(i)], i);
}

} /* namespace */
} /* namespace wayword */
