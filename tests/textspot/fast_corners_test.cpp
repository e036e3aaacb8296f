#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "wayword/textspot/junction_detector.h"

namespace wayword::textspot {
namespace {

GrayView grayView(const cv::Mat &image) { return GrayView{image.data, image.cols, image.rows, static_cast<int>(image.step)}; }

/*
 * The detector's keypoints are FAST-9 corners as OpenCV defines them (16-pixel circle,
 * nine contiguous pixels all brighter than the centre by more than the threshold or all
 * darker, no non-maximum suppression), counted over the levels inside the JBP margin.
 */
TEST(JunctionDetector, KeypointsAreOpenCvsFast9)
{
	cv::Mat noise(300, 517, CV_8UC1);
	cv::theRNG().state = 7;
	cv::randu(noise, 0, 256);
	cv::Mat blurred;
	cv::GaussianBlur(noise, blurred, cv::Size(0, 0), 1.5);
	cv::Mat text(200, 900, CV_8UC1, cv::Scalar(225));
	cv::putText(text, "FOUR SCORE AND SEVEN", cv::Point(20, 120), cv::FONT_HERSHEY_DUPLEX, 2.4, cv::Scalar(30), 4, cv::LINE_AA);
	std::uint64_t total = 0;
	for (const cv::Mat *image : {&blurred, &text})
		for (const int threshold : {5, 20, 60}) {
			JunctionDetectorConfig config;
			config.max_width = 1280, config.max_height = 400;
			config.fast_threshold = threshold;
			config.max_keypoints = 300 * 900; /* every pixel: none dropped */
			JunctionDetector detector(config);
			ASSERT_TRUE(detector.detect(grayView(*image)));
			const int margin = std::max(3, JunctionEncoder(config.jbp).margin());
			std::uint64_t expected = 0;
			for (int level = 0; level < detector.pyramid().levels(); ++level) {
				const GrayView &g = detector.pyramid().level(level);
				if (g.width <= 2 * margin || g.height <= 2 * margin)
					break;
				const cv::Mat levelImage(g.height, g.width, CV_8UC1, const_cast<std::uint8_t *>(g.data), static_cast<std::size_t>(g.stride));
				std::vector<cv::KeyPoint> corners;
				cv::FAST(levelImage, corners, threshold, false, cv::FastFeatureDetector::TYPE_9_16);
				for (const cv::KeyPoint &k : corners) {
					const int x = static_cast<int>(k.pt.x), y = static_cast<int>(k.pt.y);
					if (x >= margin && x < g.width - margin && y >= margin && y < g.height - margin)
						++expected;
				}
			}
			EXPECT_EQ(detector.lastStats().dropped_keypoints, 0u);
			EXPECT_EQ(detector.lastStats().keypoints, expected) << "threshold " << threshold << ", image " << image->cols << " x " << image->rows;
			total += expected;
		}
	EXPECT_GT(total, 10000u);
}

} /* namespace */
} /* namespace wayword::textspot */
