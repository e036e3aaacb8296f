#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "allocation_counter.h"
#include "rendered_sign.h"
#include "wayword/textspot/placement_verifier.h"
#include "wayword/textspot/sign_reader.h"
#include "wayword/textspot/verifier_training.h"

namespace wayword::textspot {
namespace {

constexpr int kWidth = 640, kHeight = 360;

cv::Mat wallWith(const std::string &text, int x, int y, std::mt19937 &random, std::array<float, 8> &quad)
{
	return test::wallWithSign(text, x, y, cv::Size(kWidth, kHeight), random, quad);
}

PlacementVerifier trainedReaders()
{
	return test::trainedSignReaders({"EXIT", "LAB"}, cv::Size(kWidth, kHeight));
}

TEST(PlacementVerifier, AQuadDescribesWhatItsCropDoes)
{
	std::mt19937 random(2);
	std::array<float, 8> quad{};
	const cv::Mat gray = wallWith("EXIT", 100, 80, random, quad);
	PlacementVerifier verifier(1, 64, 256);
	ASSERT_TRUE(verifier.describeQuad(gray, quad));
	const std::vector<float> fromQuad(verifier.features().begin(), verifier.features().end());
	const cv::Rect box(static_cast<int>(quad[0]), static_cast<int>(quad[1]), static_cast<int>(quad[2] - quad[0]), static_cast<int>(quad[5] - quad[1]));
	ASSERT_TRUE(verifier.describe(gray(box).clone(), 0.0f, 1.0f));
	double dot = 0.0, a = 0.0, b = 0.0;
	for (std::size_t i = 0; i < fromQuad.size(); ++i) {
		const double p = fromQuad[i], q = verifier.features()[i];
		dot += p * q, a += p * p, b += q * q;
	}
	/* Bilinear samples against area means of the same box: the same gradients, nearly. */
	EXPECT_GT(dot / std::sqrt(a * b), 0.9);
}

TEST(PlacementVerifier, AQuadOffTheFrameOrFlatIsNotDescribed)
{
	std::mt19937 random(2);
	std::array<float, 8> quad{};
	const cv::Mat gray = wallWith("EXIT", 100, 80, random, quad);
	PlacementVerifier verifier(1, 64, 256);
	EXPECT_FALSE(verifier.describeQuad(gray, movedQuad(quad, -200.0f, 0.0f)));
	EXPECT_FALSE(verifier.describeQuad(gray, {10, 10, 60, 10, 60, 10.5f, 10, 10.5f}));
	EXPECT_FALSE(verifier.describeQuad(cv::Mat(), quad));
	EXPECT_FALSE(verifier.describeQuad(cv::Mat(10, 10, CV_32FC1), quad));
}

TEST(PlacementVerifier, FewerColumnsHoldLessDetailAcross)
{
	std::mt19937 random(2);
	std::array<float, 8> quad{};
	const cv::Mat gray = wallWith("EXIT", 100, 80, random, quad);
	PlacementVerifier verifier(1, 64, 256);
	ASSERT_TRUE(verifier.describeQuad(gray, quad));
	const std::vector<float> full(verifier.features().begin(), verifier.features().end());
	ASSERT_TRUE(verifier.describeQuad(gray, quad, 12));
	double differ = 0.0;
	for (std::size_t i = 0; i < full.size(); ++i)
		differ += static_cast<double>(std::abs(full[i] - verifier.features()[i]));
	EXPECT_GT(differ, 1.0);
}

TEST(SignReader, ReadsItsWordWhereThePredictionIsAFewPixelsOff)
{
	SignReader reader(2);
	ASSERT_TRUE(reader.setModels(trainedReaders()));
	std::mt19937 random(11);
	int read = 0, placedWell = 0;
	for (int n = 0; n < 10; ++n) {
		std::array<float, 8> quad{};
		const cv::Mat gray = wallWith("EXIT", 120 + 30 * n, 100 + 10 * n, random, quad);
		const float height = quadHeight(quad);
		/* Off by a fifth of its height across and a tenth up. */
		const SignReading r = reader.read(gray, movedQuad(quad, 0.2f * height, -0.1f * height), 0);
		read += r.read;
		placedWell += r.read && std::abs(r.quad[0] - quad[0]) < 0.12f * height && std::abs(r.quad[1] - quad[1]) < 0.12f * height;
		EXPECT_GT(r.placements, 10);
		/* The other word's reader, at the same place, does not read it. */
		EXPECT_FALSE(reader.read(gray, quad, 1).read) << n;
	}
	EXPECT_GE(read, 9);
	EXPECT_GE(placedWell, 8);
}

TEST(SignReader, ReadsNothingOnABareWallOrAtTheFramesEdge)
{
	SignReader reader(2);
	ASSERT_TRUE(reader.setModels(trainedReaders()));
	std::mt19937 random(12);
	std::array<float, 8> quad{};
	const cv::Mat gray = wallWith("EXIT", 300, 150, random, quad);
	EXPECT_FALSE(reader.read(gray, movedQuad(quad, -220.0f, 0.0f), 0).read);
	EXPECT_FALSE(reader.read(gray, movedQuad(quad, 0.0f, 120.0f), 0).read);
	/* Past the edge, or nearly at it: no placement is tried. */
	const SignReading edge = reader.read(gray, movedQuad(quad, static_cast<float>(kWidth) - quad[2] - 4.0f, 0.0f), 0);
	EXPECT_FALSE(edge.read);
	EXPECT_EQ(edge.placements, 0);
	/* A word without a reader, one out of the lexicon, and a quad too small are not read either. */
	EXPECT_FALSE(SignReader(2).read(gray, quad, 0).read);
	EXPECT_FALSE(reader.read(gray, quad, 7).read);
	EXPECT_FALSE(reader.read(gray, {300, 150, 320, 150, 320, 160, 300, 160}, 0).read);
}

TEST(SignReader, RefusesModelsOfAnotherLexiconAndReadsWithoutAllocating)
{
	SignReader reader(2);
	EXPECT_FALSE(reader.setModels(PlacementVerifier(3, 1, 1)));
	ASSERT_TRUE(reader.setModels(trainedReaders()));
	EXPECT_EQ(reader.models(), 2u);
	std::mt19937 random(13);
	std::array<float, 8> quad{};
	const cv::Mat gray = wallWith("LAB", 200, 120, random, quad);
	(void)reader.read(gray, quad, 1);
	test::AllocationScope scope;
	const SignReading r = reader.read(gray, movedQuad(quad, 3.0f, 2.0f), 1);
	EXPECT_EQ(scope.allocations(), 0u);
	EXPECT_TRUE(r.read);
}

} /* namespace */
} /* namespace wayword::textspot */
