#include <gtest/gtest.h>

#include <cstdint>

#include "wayword/core/arena.h"

namespace wayword {
namespace {

TEST(Arena, HandsOutAlignedDisjointBlocks)
{
	Arena arena(1024);
	Expected<void *> a = arena.allocateBytes(3, 1);
	Expected<void *> b = arena.allocateBytes(16, 64);
	ASSERT_TRUE(a && b);
	EXPECT_EQ(reinterpret_cast<std::uintptr_t>(*b) % 64, 0u);
	EXPECT_GE(static_cast<std::byte *>(*b), static_cast<std::byte *>(*a) + 3);
	EXPECT_LE(arena.used(), 3u + 63u + 16u);
}

TEST(Arena, ArraysAreValueInitialised)
{
	Arena arena(4096);
	Expected<std::span<std::uint32_t>> values = arena.allocateArray<std::uint32_t>(100);
	ASSERT_TRUE(values);
	ASSERT_EQ(values->size(), 100u);
	for (std::uint32_t v : *values)
		EXPECT_EQ(v, 0u);
	(*values)[99] = 7;
	EXPECT_EQ((*values)[99], 7u);
}

TEST(Arena, ExhaustionIsAnErrorNotACrash)
{
	Arena arena(100);
	ASSERT_TRUE(arena.allocateBytes(60, 8));
	Expected<void *> tooMuch = arena.allocateBytes(60, 8);
	ASSERT_FALSE(tooMuch);
	EXPECT_EQ(tooMuch.status().code(), StatusCode::kResourceExhausted);
	EXPECT_NE(tooMuch.status().message().find("memory budget"), std::string::npos);
	Expected<std::span<double>> huge = arena.allocateArray<double>(SIZE_MAX / 4);
	EXPECT_FALSE(huge);
}

TEST(Arena, SealedArenaRefusesAllocation)
{
	Arena arena(256);
	ASSERT_TRUE(arena.allocateBytes(8, 8));
	arena.seal();
	Expected<void *> late = arena.allocateBytes(8, 8);
	ASSERT_FALSE(late);
	EXPECT_EQ(late.status().code(), StatusCode::kFailedPrecondition);
	arena.reset();
	EXPECT_EQ(arena.used(), 0u);
	EXPECT_TRUE(arena.allocateBytes(8, 8));
}

TEST(Arena, RejectsBadAlignment)
{
	Arena arena(256);
	EXPECT_FALSE(arena.allocateBytes(8, 3));
	EXPECT_FALSE(arena.allocateBytes(8, 0));
}

} /* namespace */
} /* namespace wayword */
