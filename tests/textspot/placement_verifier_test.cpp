#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <random>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "allocation_counter.h"
#include "wayword/textspot/placement_verifier.h"
#include "wayword/textspot/verifier_training.h"

namespace wayword::textspot {
namespace {

/* A 30 px crop of strokes on a plate: vertical bars (letters' stems) or horizontal ones, at a random offset, with noise. */
cv::Mat strokes(bool vertical, std::mt19937 &random, int width = 160)
{
	cv::Mat gray(30, width, CV_8UC1, cv::Scalar(205));
	const int offset = std::uniform_int_distribution<int>(0, 6)(random);
	if (vertical)
		for (int x = 6 + offset; x + 4 < width; x += 14)
			cv::rectangle(gray, cv::Rect(x, 6, 4, 18), cv::Scalar(45), cv::FILLED);
	else
		for (int y = 5 + offset / 2; y + 3 < 26; y += 8)
			cv::rectangle(gray, cv::Rect(6, y, width - 12, 3), cv::Scalar(45), cv::FILLED);
	cv::Mat noise(gray.size(), CV_16SC1);
	cv::randn(noise, 0, 10);
	cv::Mat noisy;
	gray.convertTo(noisy, CV_16SC1);
	noisy += noise;
	noisy.convertTo(gray, CV_8UC1);
	return gray;
}

std::vector<float> featuresOf(PlacementVerifier &verifier, const cv::Mat &crop, float from = 0.0f, float to = 1.0f)
{
	EXPECT_TRUE(verifier.describe(crop, from, to));
	return {verifier.features().begin(), verifier.features().end()};
}

TEST(PlacementVerifier, FeaturesAreBlocksOfUnitLength)
{
	PlacementVerifier verifier(1, 64, 512);
	std::mt19937 random(3);
	const std::vector<float> f = featuresOf(verifier, strokes(true, random));
	ASSERT_EQ(f.size(), PlacementVerifier::kFeatures);
	for (std::size_t b = 0; b < f.size(); b += PlacementVerifier::kBlockFeatures) {
		float sum = 0.0f;
		for (std::size_t i = b; i < b + PlacementVerifier::kBlockFeatures; ++i) {
			EXPECT_GE(f[i], 0.0f);
			EXPECT_LE(f[i], 1.0f);
			sum += f[i] * f[i];
		}
		/* Every block of a noisy crop holds gradients: normalised to one (clipping then renormalising keeps it one). */
		EXPECT_NEAR(std::sqrt(sum), 1.0f, 1e-3f) << "block " << b / PlacementVerifier::kBlockFeatures;
	}
}

TEST(PlacementVerifier, ReadsDarkAndLightTextAlike)
{
	PlacementVerifier verifier(1, 64, 512);
	std::mt19937 random(5);
	const cv::Mat dark = strokes(true, random);
	cv::Mat light;
	cv::bitwise_not(dark, light);
	const std::vector<float> a = featuresOf(verifier, dark, 0.1f, 0.9f), b = featuresOf(verifier, light, 0.1f, 0.9f);
	for (std::size_t i = 0; i < a.size(); ++i)
		ASSERT_NEAR(a[i], b[i], 1e-4f) << i;
}

TEST(PlacementVerifier, DescribesOnlyThePlacedColumns)
{
	PlacementVerifier verifier(1, 64, 512);
	std::mt19937 random(7);
	cv::Mat both;
	cv::hconcat(strokes(true, random), strokes(false, random), both);
	const std::vector<float> left = featuresOf(verifier, both, 0.0f, 0.5f), right = featuresOf(verifier, both, 0.5f, 1.0f);
	/* Stems vote for the horizontal gradient's bins (0 and 8, around 0 and 180 degrees), rails for 90 degrees (bin 4). */
	const auto share = [](const std::vector<float> &f, int bin) {
		float in = 0.0f, all = 0.0f;
		for (std::size_t i = 0; i < f.size(); ++i) {
			all += f[i];
			in += static_cast<int>(i % PlacementVerifier::kBins) == bin ? f[i] : 0.0f;
		}
		return in / all;
	};
	EXPECT_GT(share(left, 0) + share(left, 8), 2.0f * (share(right, 0) + share(right, 8)));
	EXPECT_GT(share(right, 4), 2.0f * share(left, 4));
}

TEST(PlacementVerifier, RefusesWhatItCannotDescribe)
{
	PlacementVerifier verifier(1, 40, 200);
	std::mt19937 random(9);
	const std::vector<float> before = featuresOf(verifier, strokes(true, random));
	cv::Mat colour(30, 100, CV_8UC3, cv::Scalar(1, 2, 3));
	EXPECT_FALSE(verifier.describe(cv::Mat(), 0.0f, 1.0f));
	EXPECT_FALSE(verifier.describe(colour, 0.0f, 1.0f));
	EXPECT_FALSE(verifier.describe(cv::Mat(30, 201, CV_8UC1, cv::Scalar(9)), 0.0f, 1.0f)) << "wider than the buffers";
	EXPECT_FALSE(verifier.describe(cv::Mat(41, 100, CV_8UC1, cv::Scalar(9)), 0.0f, 1.0f)) << "taller than the buffers";
	EXPECT_FALSE(verifier.describe(strokes(false, random), 0.6f, 0.6f)) << "an empty placement";
	const std::vector<float> after(verifier.features().begin(), verifier.features().end());
	EXPECT_EQ(before, after);
}

TEST(PlacementVerifier, ModelsAreCheckedAndScoreTheirLogit)
{
	PlacementVerifier verifier(2, 64, 512);
	std::mt19937 random(11);
	(void)featuresOf(verifier, strokes(true, random));
	EXPECT_FALSE(verifier.hasModel(0));
	EXPECT_FALSE(verifier.setModel(0, 0.0f, std::vector<float>(10, 1.0f)));
	std::vector<float> weights(PlacementVerifier::kFeatures, 0.5f);
	weights[3] = std::nanf("");
	EXPECT_FALSE(verifier.setModel(0, 0.0f, weights));
	EXPECT_FALSE(verifier.setModel(2, 0.0f, std::vector<float>(PlacementVerifier::kFeatures, 0.5f))) << "no such word";
	EXPECT_FALSE(verifier.hasModel(0));
	weights[3] = 0.5f;
	ASSERT_TRUE(verifier.setModel(1, -2.0f, weights));
	EXPECT_TRUE(verifier.hasModel(1));
	EXPECT_EQ(verifier.models(), 1u);
	const float sum = std::accumulate(verifier.features().begin(), verifier.features().end(), 0.0f);
	EXPECT_NEAR(verifier.logit(1), -2.0f + 0.5f * sum, 1e-3f);
	verifier.clear();
	EXPECT_EQ(verifier.models(), 0u);
}

TEST(PlacementVerifier, DescribingAllocatesNothing)
{
	PlacementVerifier verifier(1, 64, 512);
	ASSERT_TRUE(verifier.setModel(0, 0.0f, std::vector<float>(PlacementVerifier::kFeatures, 0.1f)));
	std::mt19937 random(13);
	const cv::Mat narrow = strokes(true, random, 60), wide = strokes(false, random, 400);
	float sum = 0.0f;
	wayword::test::AllocationScope scope;
	for (int round = 0; round < 3; ++round) {
		sum += verifier.describe(narrow, 0.1f, 0.8f) ? verifier.logit(0) : 0.0f;
		sum += verifier.describe(wide, 0.0f, 1.0f) ? verifier.logit(0) : 0.0f;
	}
	EXPECT_EQ(scope.allocations(), 0u);
	EXPECT_GT(sum, 0.0f);
}

TEST(VerifierTrainer, LearnsToTellTwoKindsOfPlacementApart)
{
	PlacementVerifier verifier(1, 64, 512);
	VerifierTrainer trainer(1);
	std::mt19937 random(17);
	for (int i = 0; i < 200; ++i) {
		const bool positive = i % 2 == 0;
		(void)featuresOf(verifier, strokes(positive, random));
		trainer.add(0, verifier.features(), positive);
	}
	ASSERT_EQ(trainer.fit(verifier), 1u);
	ASSERT_TRUE(verifier.hasModel(0));
	int right = 0;
	for (int i = 0; i < 100; ++i) {
		const bool positive = i % 2 == 0;
		(void)featuresOf(verifier, strokes(positive, random));
		right += (verifier.logit(0) > 0.0f) == positive;
	}
	EXPECT_GE(right, 98);
}

TEST(VerifierTrainer, KeepsAUniformSampleUpToItsCapAndFitsOnlyWordsWithBothClasses)
{
	VerifierFit fit;
	fit.max_examples = 10;
	fit.min_examples = 5;
	VerifierTrainer trainer(3, fit);
	PlacementVerifier verifier(3, 64, 512);
	std::mt19937 random(19);
	for (int i = 0; i < 100; ++i) {
		(void)featuresOf(verifier, strokes(i % 2 == 0, random));
		trainer.add(0, verifier.features(), i % 2 == 0);
		if (i < 30)
			trainer.add(1, verifier.features(), true); /* one class only */
	}
	trainer.add(2, std::vector<float>(3, 0.0f), true); /* the wrong length: not an example */
	trainer.add(7, verifier.features(), true);          /* no such word */
	EXPECT_EQ(trainer.kept(0, true), 10u);
	EXPECT_EQ(trainer.kept(0, false), 10u);
	EXPECT_EQ(trainer.seen(0, true), 50u);
	EXPECT_EQ(trainer.seen(1, true), 30u);
	EXPECT_EQ(trainer.kept(2, true), 0u);
	EXPECT_EQ(trainer.fit(verifier), 1u);
	EXPECT_TRUE(verifier.hasModel(0));
	EXPECT_FALSE(verifier.hasModel(1));
	EXPECT_FALSE(verifier.hasModel(2));
}

TEST(VerifierTrainer, FitsTheSameModelFromTheSameExamples)
{
	PlacementVerifier verifier(1, 64, 512), again(1, 64, 512);
	VerifierTrainer a(1), b(1);
	std::mt19937 random(23);
	for (int i = 0; i < 60; ++i) {
		(void)featuresOf(verifier, strokes(i % 3 == 0, random));
		a.add(0, verifier.features(), i % 3 == 0);
		b.add(0, verifier.features(), i % 3 == 0);
	}
	ASSERT_EQ(a.fit(verifier), 1u);
	ASSERT_EQ(b.fit(again), 1u);
	EXPECT_EQ(verifier.bias(0), again.bias(0));
	EXPECT_TRUE(std::equal(verifier.weights(0).begin(), verifier.weights(0).end(), again.weights(0).begin()));
}

} /* namespace */
} /* namespace wayword::textspot */
