#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "wayword/textspot/rounding.h"

namespace wayword::textspot {
namespace {

/* std::lround's result everywhere the spotter rounds: halves, their neighbours, negatives, large values, random floats. */
TEST(RoundHalfAway, IsStdLroundForFloats)
{
	long compared = 0;
	auto check = [&compared](float v) {
		ASSERT_EQ(roundHalfAway(v), static_cast<int>(std::lround(v))) << v;
		++compared;
	};
	for (int i = -2000; i <= 2000; ++i) {
		const float half = static_cast<float>(i) + 0.5f;
		for (const float v : {static_cast<float>(i), half, std::nextafter(half, 0.0f), std::nextafter(half, 1e9f), std::nextafter(half, -1e9f)})
			check(v);
	}
	for (const float v : {0.0f, -0.0f, 0.49999997f, -0.49999997f, 8388607.5f, 8388608.0f, 16777217.0f, -16777216.0f, 2.1e9f, -2.1e9f})
		check(v);
	std::mt19937 random(3);
	std::uniform_real_distribution<float> any(-5000.0f, 5000.0f);
	for (int i = 0; i < 200000; ++i)
		check(any(random));
	EXPECT_GT(compared, 200000);
}

} /* namespace */
} /* namespace wayword::textspot */
