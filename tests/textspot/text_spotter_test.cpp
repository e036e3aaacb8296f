#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "allocation_counter.h"
#include "wayword/textspot/text_spotter.h"

using namespace wayword;

/* Junctions, word windows and the junction decoder on real frames: no heap after the first. */
TEST(TextSpotter, NoAllocationsPerFrame)
{
	/* Signs of several sizes on a noisy wall, moving a little from frame to frame. */
	std::vector<cv::Mat> frames;
	cv::RNG rng(3);
	for (int i = 0; i < 4; ++i) {
		cv::Mat frame(720, 1280, CV_8UC1);
		rng.fill(frame, cv::RNG::NORMAL, 150, 12);
		const char *words[] = {"FOUR", "SCORE", "AND", "SEVEN", "YEARS", "AGO"};
		for (int w = 0; w < 6; ++w)
			cv::putText(frame, words[w], cv::Point(60 + 200 * (w % 3) + 7 * i, 150 + 220 * (w / 3)), cv::FONT_HERSHEY_DUPLEX,
				    1.2 + 0.5 * w, cv::Scalar(30), 3 + w / 2, cv::LINE_AA);
		frames.push_back(frame);
	}
	textspot::TextSpotter spotter({"FOUR", "SCORE", "AND", "SEVEN", "YEARS", "AGO"});
	ASSERT_TRUE(spotter.spot(frames[0]));
	std::uint64_t proposals = 0, allocations = 0;
	for (std::size_t i = 1; i < frames.size(); ++i) {
		test::AllocationScope scope;
		ASSERT_TRUE(spotter.spot(frames[i]));
		allocations += scope.allocations();
		proposals += spotter.proposer().proposals().size();
	}
	EXPECT_GT(proposals, 0u); /* the decoder did run */
	EXPECT_EQ(allocations, 0u);
}

TEST(TextSpotter, RefusesFramesItWasNotSizedFor)
{
	textspot::TextSpotter spotter({"FOUR"});
	EXPECT_FALSE(spotter.spot(cv::Mat()));
	EXPECT_FALSE(spotter.spot(cv::Mat(800, 1400, CV_8UC1, cv::Scalar(128))));
	EXPECT_FALSE(spotter.spot(cv::Mat(100, 100, CV_8UC3, cv::Scalar(128, 128, 128))));
}

#ifdef WAYWORD_HAVE_RECTIFIER
/* Proposals from extremal regions (Algorithm 2) instead of junction windows: they find the signs and allocate nothing per frame. */
TEST(TextSpotter, RegionProposalsFindSignsWithoutAllocating)
{
	std::vector<cv::Mat> frames;
	cv::RNG rng(4);
	for (int i = 0; i < 3; ++i) {
		cv::Mat frame(720, 1280, CV_8UC1);
		rng.fill(frame, cv::RNG::NORMAL, 190, 4);
		cv::putText(frame, "SEVEN", cv::Point(200 + 9 * i, 300), cv::FONT_HERSHEY_DUPLEX, 2.4, cv::Scalar(30), 5, cv::LINE_AA);
		cv::putText(frame, "YEARS", cv::Point(700, 520 - 5 * i), cv::FONT_HERSHEY_DUPLEX, 1.8, cv::Scalar(30), 4, cv::LINE_AA);
		frames.push_back(frame);
	}
	textspot::SpotterConfig config;
	config.source = textspot::ProposalSource::kRegions;
	textspot::TextSpotter spotter({"SEVEN", "YEARS", "AGO"}, config);
	ASSERT_NE(spotter.regions(), nullptr);
	ASSERT_TRUE(spotter.spot(frames[0]));
	std::uint64_t allocations = 0;
	for (std::size_t i = 1; i < frames.size(); ++i) {
		test::AllocationScope scope;
		ASSERT_TRUE(spotter.spot(frames[i]));
		allocations += scope.allocations();
		EXPECT_GE(spotter.windows().size(), 2u);
		EXPECT_EQ(spotter.junctions().lastStats().keypoints, 0u) << "no junctions on this path";
	}
	EXPECT_EQ(allocations, 0u);
}
#endif

TEST(TextSpotter, ProposalSourcesByName)
{
	textspot::ProposalSource source = textspot::ProposalSource::kJunctions;
	for (const textspot::ProposalSource s : {textspot::ProposalSource::kRegions, textspot::ProposalSource::kBoth, textspot::ProposalSource::kJunctions}) {
		EXPECT_TRUE(textspot::parseProposalSource(textspot::proposalSourceName(s), source));
		EXPECT_EQ(source, s);
	}
	EXPECT_FALSE(textspot::parseProposalSource("windows", source));
	EXPECT_FALSE(textspot::parseProposalSource("", source));
	EXPECT_EQ(source, textspot::ProposalSource::kJunctions) << "untouched on failure";
}
