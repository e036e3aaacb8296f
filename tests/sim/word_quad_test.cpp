#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "sim_test_support.h"

namespace wayword::hal::sim {
namespace {

/*
 * Every words.txt quad must sit on the word's pixels. In ideal frames, the inked
 * pixels of the word's plate (found through the surface-id image and the ink colour)
 * are mapped through the homography that takes the quad to an upright rectangle of
 * the same size: there they must span the rectangle, within 2.5 pixels per side.
 * (Axis-aligned boxes would not do: a quad seen at an angle has sloping edges.)
 */
TEST(SimWords, QuadsMatchTheRenderedWordPixels)
{
	auto source = std::move(*SimSource::open(test::shortSession(20.0, true)));
	const World &world = source->world();
	Sample sample;
	std::size_t seen = 0;
	int checked = 0, strict = 0;
	while (source->next(sample).isOk()) {
		const auto *rgb = std::get_if<RgbFrame>(&sample);
		if (!rgb)
			continue;
		const cv::Mat image(rgb->height, rgb->width, CV_8UC3, rgb->buffer.data());
		cv::Mat gray;
		cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
		const cv::Mat &ids = source->lastSurfaceIds();
		const std::vector<WordTruth> &words = source->words();
		for (; seen < words.size(); ++seen) {
			const WordTruth &word = words[seen];
			ASSERT_EQ(word.timestamp, rgb->timestamp);
			std::vector<cv::Point2f> quad;
			for (int k = 0; k < 4; ++k)
				quad.emplace_back(static_cast<float>(word.quad[static_cast<std::size_t>(2 * k)]),
						  static_cast<float>(word.quad[static_cast<std::size_t>(2 * k + 1)]));
			const cv::Rect2f box = cv::boundingRect(quad);
			/* Anti-aliasing and mip filtering dominate tiny or edge-on words. */
			if (box.height < 20.0f || box.width < 12.0f * static_cast<float>(word.text.size()))
				continue;
			const WordBox *truth = nullptr;
			for (const WordBox &w : world.words())
				if (w.text == word.text)
					truth = &w;
			ASSERT_NE(truth, nullptr);
			const bool lightOnDark = world.scene().signs[static_cast<std::size_t>(truth->sign)].style == SignStyle::kLightOnDark;
			/* The plate without its rim, where colours blend with the wall. */
			cv::Mat plate;
			cv::erode(ids == truth->surface, plate, cv::Mat::ones(5, 5, CV_8U));
			std::vector<cv::Point> ink;
			for (int v = 0; v < ids.rows; ++v)
				for (int u = 0; u < ids.cols; ++u) {
					if (!plate.at<std::uint8_t>(v, u))
						continue;
					const int g = gray.at<std::uint8_t>(v, u);
					/* Half way between plate and ink colours: thin tips count as ink. */
					if (lightOnDark ? g > 145 : g < 135)
						ink.emplace_back(u, v);
				}
			ASSERT_FALSE(ink.empty()) << word.text << " at " << box << (lightOnDark ? " light on dark" : " dark on light")
						  << ", plate pixels " << cv::countNonZero(ids == truth->surface);
			const float w = static_cast<float>(cv::norm(quad[1] - quad[0]));
			const float h = static_cast<float>(cv::norm(quad[3] - quad[0]));
			const std::vector<cv::Point2f> upright = {{0, 0}, {w, 0}, {w, h}, {0, h}};
			const cv::Mat H = cv::getPerspectiveTransform(quad, upright);
			std::vector<cv::Point2f> inkF(ink.begin(), ink.end()), rectified;
			cv::perspectiveTransform(inkF, rectified, H);
			float left = 1e9f, top = 1e9f, right = -1e9f, bottom = -1e9f;
			for (const cv::Point2f &p : rectified) {
				left = std::min(left, p.x);
				top = std::min(top, p.y);
				right = std::max(right, p.x);
				bottom = std::max(bottom, p.y);
			}
			/*
			 * On small words a stroke tip thinner than a pixel (the arms of T and Y)
			 * is resampled below half contrast and escapes the ink threshold, so the
			 * strict bound applies to words at least 40 px tall.
			 */
			const bool large = box.height >= 40.0f;
			const float tolerance = large ? 2.5f : 6.0f;
			strict += large;
			EXPECT_NEAR(left, 0.0f, tolerance) << word.text << " at " << box;
			EXPECT_NEAR(top, 0.0f, tolerance) << word.text << " at " << box;
			EXPECT_NEAR(right, w, tolerance) << word.text << " at " << box;
			EXPECT_NEAR(bottom, h, tolerance) << word.text << " at " << box;
			++checked;
		}
	}
	EXPECT_GT(checked, 20) << "the first 20 s should show many lexicon words at readable sizes";
	EXPECT_GT(strict, 10);
}

TEST(SimWords, OnlyLexiconWordsFullyInsideTheImage)
{
	auto source = std::move(*SimSource::open(test::shortSession(10.0, false)));
	Sample sample;
	while (source->next(sample).isOk()) {
	}
	const std::vector<std::string> &lexicon = gettysburgLexicon();
	ASSERT_FALSE(source->words().empty());
	for (const WordTruth &word : source->words()) {
		EXPECT_NE(std::find(lexicon.begin(), lexicon.end(), word.text), lexicon.end()) << word.text;
		for (std::size_t i = 0; i < 4; ++i) {
			EXPECT_GE(word.quad[2 * i], 0.0);
			EXPECT_LE(word.quad[2 * i], 1279.0);
			EXPECT_GE(word.quad[2 * i + 1], 0.0);
			EXPECT_LE(word.quad[2 * i + 1], 719.0);
		}
	}
}

} /* namespace */
} /* namespace wayword::hal::sim */
