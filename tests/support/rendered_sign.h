#pragma once
// A wall with one plate of text, drawn with OpenCV's Hershey face and noise, and its
// text box: for tests of the sign readers (textspot::SignReader) and the tracker.

#include <array>
#include <random>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "wayword/textspot/placement_verifier.h"
#include "wayword/textspot/sign_reader.h"
#include "wayword/textspot/verifier_training.h"

namespace wayword::test {

/* `text` (capitals, about 22 px tall) on a light plate whose text box's top-left is at (x, y), on a grey wall; `quad` its text box. */
inline cv::Mat wallWithSign(const std::string &text, int x, int y, cv::Size frame, std::mt19937 &random, std::array<float, 8> &quad)
{
	cv::Mat gray(frame, CV_8UC1, cv::Scalar(150));
	int baseline = 0;
	const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_DUPLEX, 1.0, 2, &baseline);
	cv::rectangle(gray, cv::Rect(x - 6, y - 6, size.width + 12, size.height + 12), cv::Scalar(230), cv::FILLED);
	cv::putText(gray, text, cv::Point(x, y + size.height), cv::FONT_HERSHEY_DUPLEX, 1.0, cv::Scalar(30), 2, cv::LINE_AA);
	cv::Mat noise(gray.size(), CV_16SC1), noisy;
	cv::RNG(random()).fill(noise, cv::RNG::NORMAL, 0, 6);
	gray.convertTo(noisy, CV_16SC1);
	noisy += noise;
	noisy.convertTo(gray, CV_8UC1);
	const float x0 = static_cast<float>(x) - 2.0f, y0 = static_cast<float>(y) - 2.0f;
	const float x1 = static_cast<float>(x + size.width) + 2.0f, y1 = static_cast<float>(y + size.height) + 2.0f;
	quad = {x0, y0, x1, y0, x1, y1, x0, y1};
	return gray;
}

/*
 * Sign readers of `words` learned as `wayword train` learns them: each word's quad on
 * walls at random places is an example of it and a counter-example of the others, and
 * the quad moved beside it (part of it, the wall) a counter-example of all.
 */
inline textspot::PlacementVerifier trainedSignReaders(const std::vector<std::string> &words, cv::Size frame)
{
	textspot::VerifierFit fit;
	fit.epochs = 30;
	textspot::VerifierTrainer trainer(words.size(), fit);
	textspot::PlacementVerifier describer(words.size(), 1, 1);
	std::mt19937 random(5);
	std::uniform_int_distribution<int> across(60, frame.width - 240), up(20, frame.height - 60);
	for (int n = 0; n < 60; ++n)
		for (std::size_t w = 0; w < words.size(); ++w) {
			std::array<float, 8> quad{};
			const cv::Mat gray = wallWithSign(words[w], across(random), up(random), frame, random, quad);
			const auto add = [&](int word) {
				for (std::size_t k = 0; k < words.size(); ++k)
					trainer.add(static_cast<int>(k), describer.features(), static_cast<int>(k) == word);
			};
			if (describer.describeQuad(gray, quad))
				add(static_cast<int>(w));
			const float width = quad[2] - quad[0];
			for (const float side : {-0.7f, 0.7f, 2.5f})
				if (describer.describeQuad(gray, textspot::movedQuad(quad, side * width, 0.0f)))
					add(-1);
		}
	textspot::PlacementVerifier readers(words.size(), 1, 1);
	trainer.fit(readers);
	return readers;
}

} /* namespace wayword::test */
