#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "allocation_counter.h"
#include "wayword/textspot/word_proposals.h"

namespace wayword::textspot {
namespace {

GrayView view(const cv::Mat &image)
{
	return GrayView{image.data, image.cols, image.rows, static_cast<int>(image.step)};
}

/* A frame with one word about `height` px tall at (x, baseline). */
cv::Mat frame(const char *text, int x, int baseline, double scale, cv::Rect &box)
{
	cv::Mat image(360, 640, CV_8UC1, cv::Scalar(200));
	int base = 0;
	const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_DUPLEX, scale, 4, &base);
	cv::putText(image, text, cv::Point(x, baseline), cv::FONT_HERSHEY_DUPLEX, scale, cv::Scalar(30), 4, cv::LINE_AA);
	box = cv::Rect(x, baseline - size.height, size.width, size.height);
	return image;
}

float iou(const Proposal &p, const cv::Rect &r)
{
	const float x0 = std::max(p.x, static_cast<float>(r.x)), y0 = std::max(p.y, static_cast<float>(r.y));
	const float x1 = std::min(p.x + p.width, static_cast<float>(r.x + r.width));
	const float y1 = std::min(p.y + p.height, static_cast<float>(r.y + r.height));
	if (x1 <= x0 || y1 <= y0)
		return 0.0f;
	const float inter = (x1 - x0) * (y1 - y0);
	return inter / (p.width * p.height + static_cast<float>(r.area()) - inter);
}

struct Spotter {
	JunctionDetector detector;
	WordProposer proposer;
	static JunctionDetectorConfig config()
	{
		JunctionDetectorConfig c;
		c.max_width = 640, c.max_height = 360;
		return c;
	}
	Spotter(const std::vector<std::string> &lexicon)
		: detector(config()),
		  proposer(ProposalConfig{}, lexicon, 640, 360, 4)
	{
	}
	void run(const cv::Mat &image)
	{
		ASSERT_TRUE(detector.detect(view(image)));
		proposer.propose(detector.junctions(), image.cols, image.rows);
	}
};

TEST(WordProposer, FramesAWordOfTheLexicon)
{
	Spotter spotter({"EXIT", "LIBERTY", "NATION"});
	for (const double scale : {1.0, 1.6, 2.4}) {
		cv::Rect box;
		const cv::Mat image = frame("NATION", 120, 200, scale, box);
		spotter.run(image);
		const auto proposals = spotter.proposer.proposals();
		ASSERT_FALSE(proposals.empty()) << "scale " << scale;
		float best = 0.0f;
		for (const Proposal &p : proposals)
			best = std::max(best, iou(p, box));
		EXPECT_GE(best, 0.5f) << "scale " << scale << ", text " << box.height << " px tall";
		EXPECT_LE(proposals.size(), 60u);
	}
}

TEST(WordProposer, ProposesNothingOnAnEmptyWall)
{
	Spotter spotter({"EXIT", "LIBERTY"});
	cv::Mat wall(360, 640, CV_8UC1, cv::Scalar(180));
	cv::line(wall, cv::Point(300, 0), cv::Point(300, 359), cv::Scalar(120), 3); /* a door frame */
	spotter.run(wall);
	EXPECT_EQ(spotter.proposer.proposals().size(), 0u);
}

TEST(WordProposer, AspectFollowsTheLetters)
{
	EXPECT_LT(WordProposer::aspectOf("III"), WordProposer::aspectOf("MMM"));
	EXPECT_NEAR(WordProposer::aspectOf("EXIT"), 0.62f + 0.72f + 0.30f + 0.62f + 3 * 0.06f, 1e-5f);
}

/*
 * Skipping the windows that cannot reach C1's count gives the same stats and
 * proposals as testing every one: random junctions, sparse and dense, clustered in
 * lines of "words", on every level.
 */
TEST(WordProposer, SkippingSparseWindowsChangesNothing)
{
	const std::vector<std::string> lexicon = {"EXIT", "LIBERTY", "NATION", "FOUR", "SCORE", "OF", "PROPOSITION"};
	ProposalConfig plain;
	plain.skip_sparse = false;
	WordProposer fast(ProposalConfig{}, lexicon, 1280, 720, 4), slow(plain, lexicon, 1280, 720, 4);
	cv::RNG random(11);
	std::uint64_t passed = 0;
	for (const int count : {0, 5, 60, 400, 3000}) {
		std::vector<Junction> junctions(static_cast<std::size_t>(count));
		for (Junction &j : junctions) {
			/* Half of them on a few text lines, the rest anywhere. */
			const bool onLine = random.uniform(0, 2) == 0;
			j.x = random.uniform(0.0f, 1279.0f);
			j.y = onLine ? static_cast<float>(100 * random.uniform(1, 7)) + random.uniform(0.0f, 30.0f) : random.uniform(0.0f, 719.0f);
			j.level = static_cast<std::uint8_t>(random.uniform(0, 4));
			j.code.segments = 1;
			j.code.vertical = static_cast<std::uint8_t>(random.uniform(0, 4));
		}
		fast.propose(junctions, 1280, 720);
		slow.propose(junctions, 1280, 720);
		const ProposalStats &a = fast.lastStats(), &b = slow.lastStats();
		ASSERT_EQ(a.windows, b.windows) << count << " junctions";
		ASSERT_EQ(a.passed_count, b.passed_count) << count << " junctions";
		ASSERT_EQ(a.passed_oriented, b.passed_oriented);
		ASSERT_EQ(a.candidates, b.candidates);
		ASSERT_EQ(fast.proposals().size(), slow.proposals().size());
		for (std::size_t i = 0; i < fast.proposals().size(); ++i) {
			EXPECT_EQ(fast.proposals()[i].x, slow.proposals()[i].x);
			EXPECT_EQ(fast.proposals()[i].y, slow.proposals()[i].y);
			EXPECT_EQ(fast.proposals()[i].width, slow.proposals()[i].width);
			EXPECT_EQ(fast.proposals()[i].word, slow.proposals()[i].word);
		}
		passed += a.passed_count;
	}
	EXPECT_GT(passed, 1000u);
}

TEST(WordProposer, ProposeAllocatesNothing)
{
	Spotter spotter({"EXIT", "LIBERTY", "NATION", "FOUR", "SCORE"});
	cv::Rect box;
	const cv::Mat image = frame("LIBERTY", 60, 220, 1.8, box);
	spotter.run(image);
	test::AllocationScope scope;
	for (int i = 0; i < 3; ++i)
		spotter.run(image);
	EXPECT_EQ(scope.allocations(), 0u);
	EXPECT_GT(spotter.proposer.lastStats().windows, 0u);
}

} /* namespace */
} /* namespace wayword::textspot */
