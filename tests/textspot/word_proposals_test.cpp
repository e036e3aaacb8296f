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
