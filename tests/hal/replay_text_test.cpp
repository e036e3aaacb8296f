#include <gtest/gtest.h>

#include "wayword/hal/replay_text.h"

namespace wayword::hal::replay_text {
namespace {

TEST(ReplayText, TimestampsParseExactly)
{
	Timestamp t = 0;
	ASSERT_TRUE(parseTimestamp("1305031102.175304", t));
	EXPECT_EQ(t, 1305031102175304000);
	ASSERT_TRUE(parseTimestamp("12", t));
	EXPECT_EQ(t, 12'000'000'000);
	ASSERT_TRUE(parseTimestamp("0.000000001", t));
	EXPECT_EQ(t, 1);
	ASSERT_TRUE(parseTimestamp("-1.5", t));
	EXPECT_EQ(t, -1'500'000'000);
	ASSERT_TRUE(parseTimestamp("1.5e3", t));
	EXPECT_EQ(t, 1'500'000'000'000);
	ASSERT_TRUE(parseTimestamp("1.0000000005", t)); /* the 10th decimal rounds */
	EXPECT_EQ(t, 1'000'000'001);
}

TEST(ReplayText, TimestampsRejectGarbage)
{
	Timestamp t = 0;
	for (const char *bad : {"", "abc", "1.2.3", "12x", ".", "-", "nan", "inf", "1e999"})
		EXPECT_FALSE(parseTimestamp(bad, t)) << bad;
}

TEST(ReplayText, TimestampFormatRoundTrips)
{
	EXPECT_EQ(formatTimestamp(1305031102175304000), "1305031102.175304");
	EXPECT_EQ(formatTimestamp(1'000'000'001), "1.000000001");
	EXPECT_EQ(formatTimestamp(-1'500'000'000), "-1.500000");
	for (Timestamp t : {Timestamp{0}, Timestamp{1}, Timestamp{999'999'999}, Timestamp{1305031102175304123}}) {
		Timestamp back = -7;
		ASSERT_TRUE(parseTimestamp(formatTimestamp(t), back));
		EXPECT_EQ(back, t);
	}
}

TEST(ReplayText, NumbersAreFiniteAndRoundTrip)
{
	double v = 0;
	EXPECT_TRUE(parseFiniteDouble("-0.25", v));
	EXPECT_EQ(v, -0.25);
	EXPECT_TRUE(parseFiniteDouble("+3", v));
	EXPECT_EQ(v, 3.0);
	for (const char *bad : {"", "nan", "inf", "-inf", "1,5", "2x", "--1"})
		EXPECT_FALSE(parseFiniteDouble(bad, v)) << bad;
	for (double x : {0.1, 1.0 / 3.0, -9.80665, 1e-300, 12345.678901234}) {
		double back = 0;
		ASSERT_TRUE(parseFiniteDouble(formatDouble(x), back));
		EXPECT_EQ(back, x);
	}
}

TEST(ReplayText, FieldsAndLines)
{
	std::array<std::string_view, 4> fields;
	EXPECT_EQ(splitFields("  1.0\t rgb/a.png  \r", fields), 2u);
	EXPECT_EQ(fields[1], "rgb/a.png");
	EXPECT_EQ(splitFields("a b c d e f", fields), 6u);

	LineCursor cursor("# header\n\n1 a\n  # indented comment\n2 b");
	std::string_view line;
	int number = 0;
	ASSERT_TRUE(cursor.next(line, number));
	EXPECT_EQ(line, "1 a");
	EXPECT_EQ(number, 3);
	ASSERT_TRUE(cursor.next(line, number));
	EXPECT_EQ(line, "2 b");
	EXPECT_EQ(number, 5);
	EXPECT_FALSE(cursor.next(line, number));
}

TEST(ReplayText, TextTokensWriteSpacesAsUnderscores)
{
	EXPECT_EQ(tokenOfText("ROOM 213"), "ROOM_213");
	EXPECT_EQ(tokenOfText("NO\tSMOKING"), "NO_SMOKING");
	EXPECT_EQ(textOfToken("ROOM_213"), "ROOM 213");
	EXPECT_EQ(textOfToken(tokenOfText("EXIT")), "EXIT");
}

} /* namespace */
} /* namespace wayword::hal::replay_text */
