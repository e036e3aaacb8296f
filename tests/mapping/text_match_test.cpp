#include <gtest/gtest.h>

#include "wayword/mapping/text_match.h"

using namespace wayword::mapping;

TEST(TextMatch, RoomNumbersDecide)
{
	EXPECT_EQ(roomNumber("ROOM 213"), "213");
	EXPECT_EQ(roomNumber("LAB 32-D"), "32");
	EXPECT_EQ(roomNumber("EXIT"), "");
	/* The second paper: a room number that agrees is a match, one that differs is not. */
	EXPECT_TRUE(textsMatch("ROOM 213", "R0OM 213"));
	EXPECT_TRUE(textsMatch("213", "Room 213 Office"));
	EXPECT_FALSE(textsMatch("ROOM 213", "ROOM 214"));
}

TEST(TextMatch, LongestCommonSubsequenceCoverage)
{
	EXPECT_EQ(longestCommonSubsequence("abcde", "ace"), 3);
	EXPECT_EQ(longestCommonSubsequence("", "abc"), 0);
	/* Case and white space do not count. */
	EXPECT_DOUBLE_EQ(lcsCoverage("No Smoking", "NOSMOKING"), 1.0);
	EXPECT_TRUE(textsMatch("CONFERENCE", "C0NFERENCE"));   /* 9 of 10 */
	EXPECT_TRUE(textsMatch("ELEVATOR", "ELEVAT"));         /* 6 of 8 */
	EXPECT_FALSE(textsMatch("ELEVATOR", "EXIT"));          /* 2 of 8 */
	EXPECT_FALSE(textsMatch("", ""));
}

TEST(TextMatch, LongStringsAreCut)
{
	const std::string a(200, 'a'), b(200, 'a');
	EXPECT_EQ(longestCommonSubsequence(a, b), kMaxMatchLength);
	EXPECT_TRUE(textsMatch(a, b));
}
