#include <gtest/gtest.h>

#include "wayword/core/status.h"

namespace wayword {
namespace {

Expected<int> parsePositive(int value)
{
	if (value <= 0)
		return makeError(StatusCode::kOutOfRange, "value ", value, " is not positive");
	return value;
}

Status chain(int value)
{
	WAYWORD_RETURN_IF_ERROR(parsePositive(value).status());
	return Status::ok();
}

TEST(Status, OkByDefault)
{
	Status status;
	EXPECT_TRUE(status.isOk());
	EXPECT_EQ(status.toString(), "ok");
}

TEST(Status, ErrorCarriesCodeAndMessage)
{
	Status status = makeError(StatusCode::kParseError, "rgb.txt:", 12, ": bad");
	EXPECT_FALSE(status.isOk());
	EXPECT_EQ(status.code(), StatusCode::kParseError);
	EXPECT_EQ(status.message(), "rgb.txt:12: bad");
	EXPECT_EQ(status.toString(), "parse error: rgb.txt:12: bad");
	status.prepend("replay /tmp/x");
	EXPECT_EQ(status.message(), "replay /tmp/x: rgb.txt:12: bad");
}

TEST(Expected, HoldsValueOrError)
{
	Expected<int> good = parsePositive(3);
	ASSERT_TRUE(good.hasValue());
	EXPECT_EQ(*good, 3);
	Expected<int> bad = parsePositive(-1);
	ASSERT_FALSE(bad.hasValue());
	EXPECT_EQ(bad.status().code(), StatusCode::kOutOfRange);
	EXPECT_NE(bad.status().message().find("-1"), std::string::npos);
}

TEST(Expected, OkStatusWithoutValueBecomesInternalError)
{
	Expected<int> odd{Status::ok()};
	EXPECT_FALSE(odd.hasValue());
	EXPECT_EQ(odd.status().code(), StatusCode::kInternal);
}

TEST(Expected, ReturnIfErrorPropagates)
{
	EXPECT_TRUE(chain(1).isOk());
	EXPECT_EQ(chain(0).code(), StatusCode::kOutOfRange);
}

TEST(ExpectedDeathTest, ValueOfErrorAborts)
{
	Expected<int> bad = parsePositive(0);
	EXPECT_DEATH((void)bad.value(), "holding an error");
}

} /* namespace */
} /* namespace wayword */
