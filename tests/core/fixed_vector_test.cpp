#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "allocation_counter.h"
#include "wayword/core/fixed_vector.h"

namespace wayword {
namespace {

TEST(FixedVector, RefusesPastCapacity)
{
	FixedVector<int> values(3);
	EXPECT_TRUE(values.push_back(1));
	EXPECT_TRUE(values.push_back(2));
	EXPECT_TRUE(values.emplace_back(3));
	EXPECT_TRUE(values.full());
	EXPECT_FALSE(values.push_back(4));
	ASSERT_EQ(values.size(), 3u);
	EXPECT_EQ(values[2], 3);
	int sum = 0;
	for (int v : values)
		sum += v;
	EXPECT_EQ(sum, 6);
}

TEST(FixedVector, DestroysElements)
{
	auto counter = std::make_shared<int>(0);
	{
		FixedVector<std::shared_ptr<int>> values(4);
		ASSERT_TRUE(values.push_back(counter));
		ASSERT_TRUE(values.push_back(counter));
		EXPECT_EQ(counter.use_count(), 3);
		values.pop_back();
		EXPECT_EQ(counter.use_count(), 2);
	}
	EXPECT_EQ(counter.use_count(), 1);
}

TEST(FixedVector, MoveTransfersStorage)
{
	FixedVector<std::string> a(2);
	ASSERT_TRUE(a.push_back("sign"));
	FixedVector<std::string> b(std::move(a));
	EXPECT_EQ(b.size(), 1u);
	EXPECT_EQ(b[0], "sign");
	EXPECT_EQ(a.capacity(), 0u);
}

TEST(FixedVector, FillAndClearAllocateNothing)
{
	FixedVector<int> values(1000);
	test::AllocationScope scope;
	for (int round = 0; round < 10; ++round) {
		values.clear();
		for (int i = 0; i < 1000; ++i)
			ASSERT_TRUE(values.push_back(i));
	}
	EXPECT_EQ(scope.allocations(), 0u);
}

} /* namespace */
} /* namespace wayword */
