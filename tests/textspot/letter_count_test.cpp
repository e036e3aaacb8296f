#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "wayword/textspot/letter_count.h"

namespace wayword::textspot {
namespace {

/* Pieces spanning rows 12..18 of a 30-row strip, the decoder's normalised height. */
LetterCounter::Letters countIn(LetterCounter &counter, const cv::Mat &ink, int from, int to)
{
	const LetterCounter::Ink image{ink.data, ink.cols, ink.rows, static_cast<int>(ink.step)};
	return counter.count(image, nullptr, from, to, 12, 18);
}

TEST(LetterCounter, CountsPiecesOfInkThatSpanTheLineByWhereTheyLie)
{
	cv::Mat ink(30, 60, CV_8UC1, cv::Scalar(0));
	ink(cv::Rect(2, 4, 5, 22)).setTo(255);  /* a letter, centre column 4 */
	ink(cv::Rect(10, 4, 5, 22)).setTo(255); /* a letter, centre 12 */
	ink(cv::Rect(20, 4, 5, 10)).setTo(255); /* too short: above the line's middle only */
	/* A U: two stems joined at the bottom are one letter. */
	ink(cv::Rect(30, 4, 2, 22)).setTo(255);
	ink(cv::Rect(36, 4, 2, 22)).setTo(255);
	ink(cv::Rect(30, 24, 8, 2)).setTo(255);
	/* Two strokes touching at a corner only (8-connected) are one piece. */
	ink(cv::Rect(44, 4, 3, 11)).setTo(255);
	ink(cv::Rect(47, 15, 3, 11)).setTo(255);
	LetterCounter counter(64, 32);
	const LetterCounter::Letters all = countIn(counter, ink, 0, 60);
	EXPECT_EQ(all.inside, 4);
	EXPECT_EQ(all.straddling, 0);
	/* The same again: the buffers are reused, nothing is left over from the last count. */
	EXPECT_EQ(countIn(counter, ink, 0, 60).inside, 4);
	/* A placement starting at column 13 cuts the second letter, centred outside it at 12. */
	const LetterCounter::Letters cut = countIn(counter, ink, 13, 60);
	EXPECT_EQ(cut.inside, 2);
	EXPECT_EQ(cut.straddling, 1);
	/* One ending at column 12 holds it (centre 12 is not inside [0, 12)) but cuts it. */
	const LetterCounter::Letters first = countIn(counter, ink, 0, 12);
	EXPECT_EQ(first.inside, 1);
	EXPECT_EQ(first.straddling, 1);
}

TEST(LetterCounter, CountsEachPieceAsTheSpanningPiecesOfItsCore)
{
	cv::Mat ink(30, 60, CV_8UC1, cv::Scalar(0)), core(30, 60, CV_8UC1, cv::Scalar(0));
	/* Two letters joined along the baseline by serifs: one piece of ink, two of core. */
	ink(cv::Rect(2, 4, 6, 22)).setTo(255);
	ink(cv::Rect(12, 4, 6, 22)).setTo(255);
	ink(cv::Rect(2, 24, 16, 2)).setTo(255);
	core(cv::Rect(3, 5, 4, 20)).setTo(255);
	core(cv::Rect(13, 5, 4, 20)).setTo(255);
	/* A letter whose thin stroke falls apart in the core, above and below the line's middle: still one. */
	ink(cv::Rect(30, 4, 4, 22)).setTo(255);
	core(cv::Rect(31, 5, 2, 5)).setTo(255);
	core(cv::Rect(31, 20, 2, 5)).setTo(255);
	/* A letter the core loses entirely: one. */
	ink(cv::Rect(40, 4, 3, 22)).setTo(255);
	LetterCounter counter(64, 32);
	const LetterCounter::Ink inkImage{ink.data, ink.cols, ink.rows, static_cast<int>(ink.step)};
	const LetterCounter::Ink coreImage{core.data, core.cols, core.rows, static_cast<int>(core.step)};
	EXPECT_EQ(counter.count(inkImage, nullptr, 0, 60, 12, 18).inside, 3) << "the ink alone: the joined letters are one";
	EXPECT_EQ(counter.count(coreImage, nullptr, 0, 60, 12, 18).inside, 2) << "the core alone: the thin letters are gone";
	const LetterCounter::Letters both = counter.count(inkImage, &coreImage, 0, 60, 12, 18);
	EXPECT_EQ(both.inside, 4);
	EXPECT_EQ(both.straddling, 0);
	/* A placement from column 10: the second joined letter inside, the first straddling by its own core. */
	const LetterCounter::Letters cut = counter.count(inkImage, &coreImage, 10, 60, 12, 18);
	EXPECT_EQ(cut.inside, 3);
	EXPECT_EQ(cut.straddling, 0) << "the first letter's core (columns 3-6) ends before column 10";
	/* A core of another size is refused. */
	const LetterCounter::Ink smaller{core.data, 40, core.rows, static_cast<int>(core.step)};
	EXPECT_EQ(counter.count(inkImage, &smaller, 0, 60, 12, 18).inside, 0);
}

TEST(LetterCounter, CountsNothingInAnImageLargerThanItWasSizedFor)
{
	cv::Mat ink(30, 60, CV_8UC1, cv::Scalar(255));
	LetterCounter counter(40, 30);
	const LetterCounter::Letters letters = countIn(counter, ink, 0, 60);
	EXPECT_EQ(letters.inside, 0);
	EXPECT_EQ(letters.straddling, 0);
	EXPECT_EQ(counter.count(LetterCounter::Ink{}, nullptr, 0, 10, 2, 8).inside, 0);
}

} /* namespace */
} /* namespace wayword::textspot */
