#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "allocation_counter.h"
#include "wayword/hal/frame_pool.h"

namespace wayword::hal {
namespace {

TEST(FramePool, RejectsBadSizes)
{
	EXPECT_FALSE(FramePool::create(0, 100));
	EXPECT_FALSE(FramePool::create(4, 0));
}

TEST(FramePool, ExhaustionIsCountedAndRecovers)
{
	auto pool = std::move(*FramePool::create(2, 64));
	FrameRef a = pool->acquire();
	FrameRef b = pool->acquire();
	ASSERT_TRUE(a && b);
	EXPECT_NE(a.data(), b.data());
	EXPECT_EQ(a.size(), 64u);
	FrameRef c = pool->acquire();
	EXPECT_FALSE(c);
	EXPECT_EQ(pool->exhausted(), 1u);
	a.reset();
	EXPECT_EQ(pool->available(), 1u);
	EXPECT_TRUE(pool->acquire());
}

TEST(FramePool, SharedReferencesReleaseOnLastCopy)
{
	auto pool = std::move(*FramePool::create(1, 16));
	FrameRef a = pool->acquire();
	a.data()[0] = 42;
	FrameRef b = a;
	FrameRef c;
	c = b;
	EXPECT_EQ(c.data()[0], 42);
	a.reset();
	b = FrameRef();
	EXPECT_EQ(pool->available(), 0u);
	FrameRef d = std::move(c);
	EXPECT_FALSE(c);
	d.reset();
	EXPECT_EQ(pool->available(), 1u);
}

TEST(FramePool, AcquireAndReleaseAllocateNothing)
{
	auto pool = std::move(*FramePool::create(4, 1024));
	test::AllocationScope scope;
	for (int i = 0; i < 1000; ++i) {
		FrameRef a = pool->acquire();
		FrameRef b = a;
		ASSERT_TRUE(b);
	}
	EXPECT_EQ(scope.allocations(), 0u);
}

TEST(FramePool, ConcurrentAcquireReleaseKeepsEveryBuffer)
{
	auto pool = std::move(*FramePool::create(8, 32));
	std::vector<std::thread> threads;
	for (int t = 0; t < 4; ++t) {
		threads.emplace_back([&pool, t] {
			for (int i = 0; i < 20000; ++i) {
				FrameRef ref = pool->acquire();
				if (ref)
					ref.data()[0] = static_cast<std::uint8_t>(t);
			}
		});
	}
	for (std::thread &thread : threads)
		thread.join();
	EXPECT_EQ(pool->available(), 8u);
	/* Every buffer can be taken once more: none was lost or handed out twice. */
	std::vector<FrameRef> all;
	for (int i = 0; i < 8; ++i) {
		all.push_back(pool->acquire());
		ASSERT_TRUE(all.back());
	}
	for (std::size_t i = 0; i < all.size(); ++i)
		for (std::size_t j = i + 1; j < all.size(); ++j)
			EXPECT_NE(all[i].data(), all[j].data());
}

} /* namespace */
} /* namespace wayword::hal */
