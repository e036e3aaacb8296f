#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#ifdef WAYWORD_HAVE_TESSERACT
#include "wayword/textspot/tesseract_decoder.h"
#endif

namespace wayword::textspot {
namespace {

#ifdef WAYWORD_HAVE_TESSERACT

cv::Mat render(const std::string &text)
{
	int base = 0;
	const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_DUPLEX, 1.4, 3, &base);
	cv::Mat canvas(size.height + 24, size.width + 24, CV_8UC1, cv::Scalar(225));
	cv::putText(canvas, text, cv::Point(12, size.height + 12), cv::FONT_HERSHEY_DUPLEX, 1.4, cv::Scalar(30), 3, cv::LINE_AA);
	return canvas;
}

TEST(TesseractDecoder, EditDistance)
{
	EXPECT_EQ(TesseractDecoder::editDistance("SCORE", "SCORE"), 0);
	EXPECT_EQ(TesseractDecoder::editDistance("SIORE", "SCORE"), 1);
	EXPECT_EQ(TesseractDecoder::editDistance("", "AND"), 3);
	EXPECT_EQ(TesseractDecoder::editDistance("FOUR", "OUR"), 1);
}

TEST(TesseractDecoder, ReadsAndSnapsToTheLexicon)
{
	Expected<std::unique_ptr<TesseractDecoder>> decoder = TesseractDecoder::create({"EXIT", "LIBERTY", "NATION", "FOUR"});
	if (!decoder)
		GTEST_SKIP() << decoder.status().toString();
	for (const std::string word : {"LIBERTY", "NATION"}) {
		const Decoded d = (*decoder)->decode(render(word));
		ASSERT_GE(d.word, 0) << word << " read as '" << (*decoder)->lastReading() << "'";
		EXPECT_EQ(d.word, word == "LIBERTY" ? 1 : 2);
	}
	/* Something not in the lexicon is rejected rather than forced onto a word. */
	EXPECT_EQ((*decoder)->decode(render("WAREHOUSE")).word, -1) << (*decoder)->lastReading();
	EXPECT_EQ((*decoder)->decode(cv::Mat()).word, -1);
}

#else

TEST(TesseractDecoder, NotInThisBuild)
{
	GTEST_SKIP() << "built without libtesseract-dev (the aarch64 sysroot has none): the Tesseract decoder is not built";
}

#endif

} /* namespace */
} /* namespace wayword::textspot */
