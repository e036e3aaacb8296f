#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "allocation_counter.h"
#include "wayword/textspot/resample_taps.h"

namespace wayword::textspot {
namespace {

/*
 * The tables against the plain formula, output by output: bit for bit where the
 * compiler keeps each product and sum rounded apart (x86-64), within a few units in
 * the last place where it fuses multiply-adds differently in the two (GCC on arm64).
 * Shrinking
 * by whole and fractional factors (the rectifier's 36 rows to the decoder's 30, wide
 * crops to narrow widths), growing, and the same length.
 */
TEST(ResampleTaps, GiveThePlainFormulasValuesExactly)
{
	std::mt19937 random(7);
	std::vector<double> samples(4096);
	for (double &v : samples)
		v = static_cast<double>(random() % 256);
	auto get = [&samples](int k) { return samples[static_cast<std::size_t>(k)]; };
	ResampleTaps taps(4096, 480);
	long compared = 0;
	for (const auto &[n, m] : std::vector<std::pair<int, int>>{{36, 30}, {30, 30}, {29, 30}, {8, 30}, {1, 30}, {4096, 480}, {4096, 8},
								  {480, 479}, {97, 13}, {13, 97}, {300, 200}, {200, 300}, {1, 1}}) {
		ASSERT_TRUE(taps.build(n, m)) << n << " -> " << m;
		EXPECT_EQ(taps.inputs(), n);
		EXPECT_EQ(taps.outputs(), m);
		for (int i = 0; i < m; ++i) {
			const double tapped = taps.apply(get, i), plain = ResampleTaps::sampleAt(get, n, m, i);
#if defined(__x86_64__)
			ASSERT_EQ(tapped, plain) << n << " -> " << m << ", output " << i;
#else
			ASSERT_NEAR(tapped, plain, 1e-12 * std::max(1.0, std::abs(plain))) << n << " -> " << m << ", output " << i;
#endif
			++compared;
			for (int t = taps.firstTap(i); t < taps.endTap(i); ++t)
				ASSERT_TRUE(taps.source(t) >= 0 && taps.source(t) < n);
		}
	}
	EXPECT_GT(compared, 1000);
}

/*
 * The single-precision unit weights the decoder applies: each output's sum to 1, and
 * values within a hundredth of a level of the plain formula on 8-bit samples (the
 * crop is rounded to levels after).
 */
TEST(ResampleTaps, UnitWeightsGiveThePlainValuesToAHundredthOfALevel)
{
	std::mt19937 random(11);
	std::vector<float> samples(4096);
	for (float &v : samples)
		v = static_cast<float>(random() % 256);
	ResampleTaps taps(4096, 480);
	for (const auto &[n, m] : std::vector<std::pair<int, int>>{{36, 30}, {30, 30}, {29, 30}, {8, 30}, {1, 30}, {4096, 480}, {480, 479}, {97, 13}, {13, 97}}) {
		ASSERT_TRUE(taps.build(n, m)) << n << " -> " << m;
		for (int i = 0; i < m; ++i) {
			float total = 0.0f;
			for (int t = taps.firstTap(i); t < taps.endTap(i); ++t)
				total += taps.unitWeight(t);
			ASSERT_NEAR(total, 1.0f, 1e-5f) << n << " -> " << m << ", output " << i;
			const float unit = taps.applyUnit([&samples](int k) { return samples[static_cast<std::size_t>(k)]; }, i);
			const double plain = ResampleTaps::sampleAt([&samples](int k) { return static_cast<double>(samples[static_cast<std::size_t>(k)]); }, n, m, i);
			ASSERT_NEAR(unit, plain, 0.01) << n << " -> " << m << ", output " << i;
		}
	}
}

TEST(ResampleTaps, RefuseWhatExceedsTheirCapacityAndBuildWithoutAllocating)
{
	ResampleTaps taps(100, 30);
	EXPECT_FALSE(taps.build(101, 30));
	EXPECT_FALSE(taps.build(100, 31));
	EXPECT_FALSE(taps.build(0, 30));
	EXPECT_FALSE(taps.build(100, 0));
	test::AllocationScope scope;
	for (int n = 1; n <= 100; ++n)
		for (int m = 1; m <= 30; ++m)
			ASSERT_TRUE(taps.build(n, m));
	EXPECT_EQ(scope.allocations(), 0u);
}

} /* namespace */
} /* namespace wayword::textspot */
