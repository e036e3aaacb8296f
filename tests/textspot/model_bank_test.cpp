#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "allocation_counter.h"
#include "sparse_descriptor.h"
#include "wayword/textspot/model_bank.h"

using namespace wayword::textspot;

namespace {

float bruteForceBest(const std::vector<std::vector<float>> &models, const std::vector<float> &query)
{
	float best = 0.0f;
	for (const auto &m : models) {
		double dot = 0.0;
		for (std::size_t i = 0; i < m.size(); ++i)
			dot += static_cast<double>(m[i]) * static_cast<double>(query[i]);
		best = std::max(best, static_cast<float>(dot));
	}
	return best;
}

} /* namespace */

TEST(ModelBank, FindsTheBestDotProductOfAnyModel)
{
	std::mt19937 random(7);
	const std::size_t dims = 5 * 54;
	ModelBank bank(dims);
	std::vector<std::vector<float>> models;
	for (int m = 0; m < 300; ++m) {
		models.push_back(wayword::test::sparseUnitDescriptor(random, dims));
		bank.add(models.back());
	}
	EXPECT_TRUE(bank.stale());
	bank.pack();
	EXPECT_FALSE(bank.stale());
	ASSERT_EQ(bank.size(), 300u);
	for (int q = 0; q < 50; ++q) {
		const std::vector<float> query = wayword::test::sparseUnitDescriptor(random, dims);
		EXPECT_NEAR(bank.best(query.data()), bruteForceBest(models, query), 1e-5f);
	}
	/* A model's own descriptor is its best match: a dot product of one. */
	EXPECT_NEAR(bank.best(models[123].data()), 1.0f, 1e-5f);
	/* Models are kept as they were added, and their sum is the sum of what was added. */
	std::vector<float> back(dims);
	bank.model(42, back);
	EXPECT_EQ(back, models[42]);
	bank.model(299, back);
	EXPECT_EQ(back, models[299]);
	std::vector<float> sum(dims, 0.0f), expected(dims, 0.0f);
	bank.addTo(sum);
	for (const auto &m : models)
		for (std::size_t i = 0; i < dims; ++i)
			expected[i] += m[i];
	for (std::size_t i = 0; i < dims; ++i)
		EXPECT_NEAR(sum[i], expected[i], 1e-4f);
}

TEST(ModelBank, AModelAddedLaterCountsOnceThePackIsRedone)
{
	std::mt19937 random(11);
	const std::size_t dims = 3 * 54;
	ModelBank bank(dims);
	bank.add(wayword::test::sparseUnitDescriptor(random, dims));
	bank.pack();
	const std::vector<float> later = wayword::test::sparseUnitDescriptor(random, dims);
	const float before = bank.best(later.data());
	bank.add(later);
	EXPECT_TRUE(bank.stale());
	/* Waiting models read back and count towards the mean before the pack too. */
	EXPECT_EQ(bank.size(), 2u);
	std::vector<float> back(dims);
	bank.model(1, back);
	EXPECT_EQ(back, later);
	bank.pack();
	EXPECT_NEAR(bank.best(later.data()), 1.0f, 1e-5f);
	EXPECT_LT(before, 0.99f);
	bank.model(1, back);
	EXPECT_EQ(back, later);
	/* A block filled across packs: 40 models, packed after each, score as brute force does. */
	ModelBank grown(dims);
	std::vector<std::vector<float>> models;
	for (int m = 0; m < 40; ++m) {
		models.push_back(wayword::test::sparseUnitDescriptor(random, dims));
		grown.add(models.back());
		grown.pack();
	}
	for (int q = 0; q < 10; ++q) {
		const std::vector<float> query = wayword::test::sparseUnitDescriptor(random, dims);
		EXPECT_NEAR(grown.best(query.data()), bruteForceBest(models, query), 1e-5f);
	}
}

TEST(ModelBank, AnEmptyBankOrAnEmptyQueryScoresZero)
{
	const std::vector<float> query(54, 0.5f), none(54, 0.0f);
	/* Never packed and empty: not stale, and nothing to score. */
	ModelBank never(54);
	EXPECT_FALSE(never.stale());
	EXPECT_EQ(never.best(query.data()), 0.0f);
	ModelBank bank(54);
	bank.pack();
	EXPECT_EQ(bank.best(query.data()), 0.0f);
	bank.add(query);
	bank.pack();
	EXPECT_EQ(bank.best(none.data()), 0.0f);
	bank.clear();
	EXPECT_TRUE(bank.empty());
	EXPECT_FALSE(bank.stale());
	EXPECT_EQ(bank.best(query.data()), 0.0f);
}

TEST(ModelBank, ScoringAllocatesNothing)
{
	std::mt19937 random(3);
	const std::size_t dims = 7 * 54;
	ModelBank bank(dims);
	for (int m = 0; m < 200; ++m)
		bank.add(wayword::test::sparseUnitDescriptor(random, dims));
	bank.pack();
	const std::vector<float> query = wayword::test::sparseUnitDescriptor(random, dims);
	float sum = 0.0f;
	wayword::test::AllocationScope scope;
	for (int k = 0; k < 100; ++k)
		sum += bank.best(query.data());
	EXPECT_EQ(scope.allocations(), 0u);
	EXPECT_GT(sum, 0.0f);
}

namespace {

/* `centre` moved a little towards a random descriptor, unit length: one more view of the same plate. */
std::vector<float> nearby(std::mt19937 &random, const std::vector<float> &centre, float noise)
{
	std::vector<float> v = wayword::test::sparseUnitDescriptor(random, centre.size());
	double norm = 0.0;
	for (std::size_t i = 0; i < v.size(); ++i) {
		v[i] = centre[i] + noise * v[i];
		norm += static_cast<double>(v[i]) * static_cast<double>(v[i]);
	}
	for (float &x : v)
		x = static_cast<float>(static_cast<double>(x) / std::sqrt(norm));
	return v;
}

} /* namespace */

TEST(ModelBank, CondensingKeepsAModelOfEachGroupNotTheFirstOnes)
{
	std::mt19937 random(5);
	const std::size_t dims = 4 * 54;
	/* Five groups of twelve views each, added group by group: the first five models are all of the first group. */
	std::vector<std::vector<float>> centres, models;
	ModelBank bank(dims);
	for (int g = 0; g < 5; ++g) {
		centres.push_back(wayword::test::sparseUnitDescriptor(random, dims));
		for (int k = 0; k < 12; ++k) {
			models.push_back(nearby(random, centres.back(), 0.15f));
			bank.add(models.back());
		}
	}
	ModelBank firstFive(dims);
	for (int m = 0; m < 5; ++m)
		firstFive.add(models[static_cast<std::size_t>(m)]);
	firstFive.pack();
	EXPECT_EQ(bank.condense(5), 55u);
	ASSERT_EQ(bank.size(), 5u);
	EXPECT_FALSE(bank.stale());
	/* Every group has a model left that stands in for its views; the file's first five stand in for one group only. */
	int coveredByFirst = 0;
	for (const auto &centre : centres) {
		EXPECT_GT(bank.best(centre.data()), 0.95f);
		coveredByFirst += firstFive.best(centre.data()) > 0.95f;
	}
	EXPECT_EQ(coveredByFirst, 1);
	/* The models kept are models that were added, in the order they were added. */
	std::vector<float> kept(dims);
	std::size_t after = 0;
	for (std::size_t m = 0; m < bank.size(); ++m) {
		bank.model(m, kept);
		const auto found = std::find(models.begin(), models.end(), kept);
		ASSERT_NE(found, models.end()) << "model " << m;
		const std::size_t at = static_cast<std::size_t>(found - models.begin());
		EXPECT_GE(at, after);
		after = at + 1;
	}
}

TEST(ModelBank, CondensingKeepsThePinnedModelsAndLeavesASmallBankAlone)
{
	std::mt19937 random(9);
	const std::size_t dims = 3 * 54;
	ModelBank bank(dims);
	std::vector<std::vector<float>> models;
	const std::vector<float> centre = wayword::test::sparseUnitDescriptor(random, dims);
	for (int m = 0; m < 20; ++m) {
		models.push_back(nearby(random, centre, 0.1f));
		bank.add(models.back());
	}
	/* Not over the cap (models waiting since add() included): nothing goes. */
	EXPECT_EQ(bank.condense(20), 0u);
	ASSERT_EQ(bank.size(), 20u);
	/* Three pinned and two chosen: the pinned ones stay first, as they were. */
	EXPECT_EQ(bank.condense(5, 3), 15u);
	ASSERT_EQ(bank.size(), 5u);
	std::vector<float> back(dims);
	for (std::size_t m = 0; m < 3; ++m) {
		bank.model(m, back);
		EXPECT_EQ(back, models[m]);
	}
	/* More pinned than kept: the pinned ones all stay. */
	EXPECT_EQ(bank.condense(1, 4), 1u);
	EXPECT_EQ(bank.size(), 4u);
	/* Kept none: the bank is empty and scores zero. */
	EXPECT_EQ(bank.condense(0), 4u);
	EXPECT_TRUE(bank.empty());
	EXPECT_EQ(bank.best(centre.data()), 0.0f);
}
