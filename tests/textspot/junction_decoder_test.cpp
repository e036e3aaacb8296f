#include <gtest/gtest.h>

#include <filesystem>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "shared_data.h"
#include "wayword/textspot/junction_decoder.h"

namespace wayword::textspot {
namespace {

const std::vector<std::string> kLexicon = {"FOUR", "SCORE", "AND", "SEVEN", "YEARS", "AGO", "OUR", "FATHERS", "THIS", "THE"};

cv::Mat render(const std::string &text, int font, int thickness)
{
	int base = 0;
	const cv::Size size = cv::getTextSize(text, font, 1.5, thickness, &base);
	cv::Mat canvas(size.height + 12, size.width + 12, CV_8UC1, cv::Scalar(215));
	cv::putText(canvas, text, cv::Point(6, size.height + 6), font, 1.5, cv::Scalar(35), thickness, cv::LINE_AA);
	return canvas;
}

TEST(JunctionDecoder, ReadsWordsOfAFaceItLearned)
{
	JunctionDecoder decoder(kLexicon);
	for (std::size_t w = 0; w < kLexicon.size(); ++w)
		ASSERT_TRUE(decoder.learn(render(kLexicon[w], cv::FONT_HERSHEY_DUPLEX, 3), static_cast<int>(w)));
	int correct = 0;
	for (std::size_t w = 0; w < kLexicon.size(); ++w) {
		/* Another weight of the face, another size. */
		const Decoded d = decoder.decode(render(kLexicon[w], cv::FONT_HERSHEY_DUPLEX, 4));
		correct += d.best == static_cast<int>(w);
		if (d.word >= 0) {
			EXPECT_EQ(d.word, static_cast<int>(w)) << kLexicon[w] << " read as " << kLexicon[static_cast<std::size_t>(d.word)];
		}
	}
	EXPECT_GE(correct, 9);
}

TEST(JunctionDecoder, RejectsWhatIsNotAWord)
{
	JunctionDecoder decoder(kLexicon);
	EXPECT_EQ(decoder.decode(cv::Mat()).word, -1);
	EXPECT_EQ(decoder.decode(cv::Mat(2, 2, CV_8UC1, cv::Scalar(0))).word, -1);
	cv::Mat noise(30, 90, CV_8UC1);
	cv::randu(noise, 0, 255);
	EXPECT_EQ(decoder.decode(noise).word, -1);
	EXPECT_FALSE(decoder.learn(render("FOUR", cv::FONT_HERSHEY_DUPLEX, 3), 99));
}

TEST(JunctionDecoder, ReadsThePapersLabCropsAfterLearningItsTrainingCrops)
{
	const std::string root = test::sharedDataPath("scenetext/hcw_lexicon_word_crops/lab_dataset");
	WAYWORD_SKIP_WITHOUT(root + "/train");
	/* File names start with the class: 0 FOUR, 1 SCORE, 2 AND, 3 SEVEN (all_list.txt). */
	JunctionDecoder decoder(kLexicon);
	auto label = [](const std::filesystem::path &file) { return std::stoi(file.filename().string().substr(0, 1)); };
	for (const auto &entry : std::filesystem::directory_iterator(root + "/train"))
		ASSERT_TRUE(decoder.learn(cv::imread(entry.path().string(), cv::IMREAD_GRAYSCALE), label(entry.path())));
	int total = 0, accepted = 0, correct = 0;
	for (const auto &entry : std::filesystem::directory_iterator(root + "/test")) {
		const Decoded d = decoder.decode(cv::imread(entry.path().string(), cv::IMREAD_GRAYSCALE));
		++total;
		if (d.word >= 0) {
			++accepted;
			correct += d.word == label(entry.path());
		}
	}
	ASSERT_GT(total, 100);
	EXPECT_GE(static_cast<double>(correct) / total, 0.95) << correct << " of " << total;
	EXPECT_GE(static_cast<double>(correct) / std::max(accepted, 1), 0.98) << correct << " of " << accepted << " accepted";
}

} /* namespace */
} /* namespace wayword::textspot */
