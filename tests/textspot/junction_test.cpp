#include <gtest/gtest.h>

#include <vector>

#include <opencv2/imgproc.hpp>

#include "allocation_counter.h"
#include "wayword/textspot/junction_detector.h"

namespace wayword::textspot {
namespace {

GrayView view(const cv::Mat &image)
{
	return GrayView{image.data, image.cols, image.rows, static_cast<int>(image.step)};
}

/* Dark strokes 8 px wide on white: a T (bar 40-48, stem 76-84) and an L (40-48, 112-120). */
cv::Mat strokes()
{
	cv::Mat image(160, 260, CV_8UC1, cv::Scalar(235));
	cv::rectangle(image, cv::Rect(40, 40, 80, 8), cv::Scalar(20), cv::FILLED);   /* T bar */
	cv::rectangle(image, cv::Rect(76, 40, 8, 80), cv::Scalar(20), cv::FILLED);   /* T stem */
	cv::rectangle(image, cv::Rect(150, 40, 8, 80), cv::Scalar(20), cv::FILLED);  /* L upright */
	cv::rectangle(image, cv::Rect(150, 112, 80, 8), cv::Scalar(20), cv::FILLED); /* L foot */
	return image;
}

bool encodeAt(const cv::Mat &image, int x, int y, JunctionCode &code)
{
	JunctionEncoder encoder;
	encoder.setStride(static_cast<int>(image.step));
	return encoder.encode(image.ptr<std::uint8_t>(y) + x, code);
}

TEST(JunctionEncoder, ClassifiesTCornersAndEnds)
{
	const cv::Mat image = strokes();
	JunctionCode code;
	/* Where the T's stem meets its bar: left, right and down. */
	ASSERT_TRUE(encodeAt(image, 80, 44, code));
	EXPECT_EQ(code.segments, 3);
	EXPECT_EQ(code.vertical, kPointsDown);
	EXPECT_EQ(code.horizontal, kPointsLeft | kPointsRight);
	EXPECT_TRUE(code.pointsDownOnly());
	/* The L's corner: up and right. */
	ASSERT_TRUE(encodeAt(image, 154, 116, code));
	EXPECT_EQ(code.segments, 2);
	EXPECT_EQ(code.vertical, kPointsUp);
	EXPECT_EQ(code.horizontal, kPointsRight);
	EXPECT_TRUE(code.pointsUpOnly());
	/* The top end of the L's upright: a terminal pointing down. */
	ASSERT_TRUE(encodeAt(image, 154, 43, code));
	EXPECT_EQ(code.segments, 1);
	EXPECT_EQ(code.vertical, kPointsDown);
	EXPECT_EQ(code.horizontal, kPointsNone);
	/* The right end of the L's foot: a terminal pointing left. */
	ASSERT_TRUE(encodeAt(image, 226, 116, code));
	EXPECT_EQ(code.segments, 1);
	EXPECT_EQ(code.horizontal, kPointsLeft);
}

TEST(JunctionEncoder, RejectsUniformAreasAndStraightStrokes)
{
	const cv::Mat image = strokes();
	JunctionCode code;
	EXPECT_FALSE(encodeAt(image, 15, 15, code));   /* background */
	EXPECT_FALSE(encodeAt(image, 154, 80, code));  /* the middle of a straight stroke */
	cv::Mat blob(60, 60, CV_8UC1, cv::Scalar(235));
	cv::rectangle(blob, cv::Rect(10, 10, 40, 40), cv::Scalar(20), cv::FILLED);
	EXPECT_FALSE(encodeAt(blob, 30, 30, code));    /* inside a filled area */
	EXPECT_FALSE(encodeAt(blob, 12, 12, code));    /* a filled corner: an area, not strokes */
}

TEST(JunctionEncoder, PolarityDoesNotMatter)
{
	cv::Mat image = strokes();
	cv::Mat inverted = 255 - image;
	JunctionCode dark, light;
	ASSERT_TRUE(encodeAt(image, 80, 44, dark));
	ASSERT_TRUE(encodeAt(inverted, 80, 44, light));
	EXPECT_EQ(dark.pattern, light.pattern);
}

/* The images the encoder's fast paths are compared on: grey text, noise, the noise blurred, and binary blobs. */
struct EncoderImages {
	cv::Mat text, noise, blurred, blobs;
	EncoderImages() : text(120, 400, CV_8UC1, cv::Scalar(220)), noise(120, 400, CV_8UC1)
	{
		cv::putText(text, "FOUR SCORE", cv::Point(10, 80), cv::FONT_HERSHEY_DUPLEX, 2.0, cv::Scalar(30), 4, cv::LINE_AA);
		cv::randu(noise, 0, 256);
		cv::GaussianBlur(noise, blurred, cv::Size(0, 0), 2.0);
		cv::threshold(blurred, blobs, 127, 255, cv::THRESH_BINARY);
	}
};

/* Same pattern and classes (the caller has checked both are junctions). */
::testing::AssertionResult sameCode(const JunctionCode &a, const JunctionCode &b)
{
	if (a.pattern == b.pattern && a.segments == b.segments && a.vertical == b.vertical && a.horizontal == b.horizontal)
		return ::testing::AssertionSuccess();
	return ::testing::AssertionFailure() << "pattern " << a.pattern << " vs " << b.pattern << ", segments " << int{a.segments} << " vs "
					     << int{b.segments} << ", pointing " << int{a.vertical} << "/" << int{a.horizontal} << " vs " << int{b.vertical}
					     << "/" << int{b.horizontal};
}

/*
 * The lookup tables are a speed-up only: on text, noise and binary blobs, for the
 * detector's and the decoder's parameters and variants of the early rejection, every
 * pixel's code (or rejection) is the one computed without them.
 */
TEST(JunctionEncoder, LookupTablesGiveTheSameCodes)
{
	const EncoderImages images;
	JunctionParams decoderLike = {16, 3, 5, 128, 4, true};
	JunctionParams noStraight;
	noStraight.reject_straight = false;
	noStraight.max_segment_directions = 3;
	long compared = 0, junctions = 0;
	for (JunctionParams params : {JunctionParams{}, decoderLike, noStraight}) {
		JunctionParams plain = params;
		plain.lookup_tables = false;
		JunctionEncoder fast(params), slow(plain);
		for (const cv::Mat *image : {&images.text, &images.noise, &images.blobs}) {
			fast.setStride(static_cast<int>(image->step));
			slow.setStride(static_cast<int>(image->step));
			const int margin = fast.margin();
			for (int y = margin; y < image->rows - margin; ++y)
				for (int x = margin; x < image->cols - margin; ++x) {
					const std::uint8_t *p = image->ptr<std::uint8_t>(y) + x;
					JunctionCode a, b;
					const bool isA = fast.encode(p, a), isB = slow.encode(p, b);
					ASSERT_EQ(isA, isB) << "at " << x << "," << y;
					++compared;
					if (!isA)
						continue;
					++junctions;
					ASSERT_TRUE(sameCode(a, b)) << "at " << x << "," << y;
				}
		}
	}
	EXPECT_GT(junctions, 1000) << "of " << compared << " pixels";
}

/*
 * outerRings16() + encodeWithRing() against encode() without tables, nucleus by
 * nucleus: grey text, noise and blobs, thresholds at both ends of a byte, 8 and 16
 * directions.
 */
TEST(JunctionEncoder, RingsOfSixteenGiveTheSameCodes)
{
	const EncoderImages images;
	JunctionParams tight, loose, eight, decoderLike = {16, 3, 5, 128, 4, true};
	tight.threshold = 1;
	loose.threshold = 255;
	eight.directions = 8;
	eight.max_segment_directions = 2;
	long compared = 0, junctions = 0;
	for (JunctionParams params : {JunctionParams{}, decoderLike, tight, loose, eight}) {
		JunctionParams plain = params;
		plain.lookup_tables = false;
		JunctionEncoder fast(params), slow(plain);
		ASSERT_TRUE(fast.ringsInVectors());
		for (const cv::Mat *image : {&images.text, &images.noise, &images.blurred}) {
			fast.setStride(static_cast<int>(image->step));
			slow.setStride(static_cast<int>(image->step));
			const int margin = fast.margin();
			for (int y = margin; y < image->rows - margin; ++y)
				for (int x = margin; x + 16 + margin <= image->cols; x += 16) {
					std::uint16_t rings[16];
					fast.outerRings16(image->ptr<std::uint8_t>(y) + x, rings);
					for (int i = 0; i < 16; ++i) {
						const std::uint8_t *p = image->ptr<std::uint8_t>(y) + x + i;
						JunctionCode a, b;
						const bool isA = fast.encodeWithRing(p, rings[i], a), isB = slow.encode(p, b);
						ASSERT_EQ(isA, isB) << "at " << x + i << "," << y << ", threshold " << params.threshold;
						++compared;
						if (!isA)
							continue;
						++junctions;
						ASSERT_TRUE(sameCode(a, b)) << "at " << x + i << "," << y;
					}
				}
		}
	}
	EXPECT_GT(junctions, 1000) << "of " << compared << " pixels";
	JunctionParams many;
	many.directions = 24;
	EXPECT_FALSE(JunctionEncoder(many).ringsInVectors());
	many.directions = 16;
	many.threshold = 256;
	EXPECT_FALSE(JunctionEncoder(many).ringsInVectors());
}

/* A 0/255 image packed as InkBits wants it, inside a zero border of `margin`. */
std::vector<std::uint64_t> pack(const cv::Mat &binary, int margin, InkBits &ink)
{
	ink.width = binary.cols;
	ink.height = binary.rows;
	ink.margin = margin;
	ink.words_per_row = InkBits::wordsPerRow(binary.cols, margin);
	std::vector<std::uint64_t> words(static_cast<std::size_t>(binary.rows + 2 * margin) * static_cast<std::size_t>(ink.words_per_row), 0);
	for (int y = 0; y < binary.rows; ++y)
		for (int x = 0; x < binary.cols; ++x)
			if (binary.at<std::uint8_t>(y, x) != 0) {
				const int at = x + margin;
				words[static_cast<std::size_t>(y + margin) * static_cast<std::size_t>(ink.words_per_row) + static_cast<std::size_t>(at >> 6)] |= std::uint64_t{1} << (at & 63);
			}
	ink.words = words.data();
	return words;
}

/*
 * encodeInk() against encode() without tables at every ink pixel of the same image
 * padded with zeros: binarised text and blobs, at widths either side of a 64-pixel
 * word, the decoder's and the detector's parameters and thresholds at both ends of a
 * byte (and beyond it, where neither finds anything).
 */
TEST(JunctionEncoder, PackedInkGivesTheSameCodes)
{
	const EncoderImages images;
	const cv::Mat text = [&images] {
		cv::Mat ink;
		cv::threshold(images.text, ink, 127, 255, cv::THRESH_BINARY_INV);
		return ink;
	}();
	const cv::Mat &blobs = images.blobs;
	JunctionParams decoderLike = {16, 3, 5, 128, 4, true};
	JunctionParams tight = decoderLike, loose = decoderLike, beyond = decoderLike, eight = decoderLike, longRuns = decoderLike, wholeRing = decoderLike, plainDefault;
	tight.threshold = 1;
	loose.threshold = 255;
	beyond.threshold = 300;
	eight.directions = 8;
	eight.max_segment_directions = 2;
	eight.reject_straight = false;
	/* Areas by runs of eight (a power of two: one window) and by runs longer than the ring (all of it). */
	longRuns.max_segment_directions = 7;
	wholeRing.max_segment_directions = 20;
	long compared = 0, junctions = 0;
	for (JunctionParams params : {decoderLike, plainDefault, tight, loose, beyond, eight, longRuns, wholeRing}) {
		JunctionParams plain = params;
		plain.lookup_tables = false;
		for (const bool tables : {true, false}) {
			JunctionEncoder packed(tables ? params : plain), slow(plain);
			const int margin = packed.margin() + 1;
			for (const cv::Mat *source : {&text, &blobs})
				for (const int width : {63, 64, 65, 130, 300}) {
					const cv::Mat image = (*source)(cv::Rect(0, 0, width, source->rows));
					InkBits ink;
					const std::vector<std::uint64_t> words = pack(image, margin, ink);
					std::vector<JunctionCode> codes(static_cast<std::size_t>(width * image.rows), JunctionCode{7, 3, 3, 3});
					ASSERT_TRUE(packed.encodeInk(ink, codes.data(), static_cast<std::size_t>(width)));
					cv::Mat padded;
					cv::copyMakeBorder(image, padded, margin, margin, margin, margin, cv::BORDER_CONSTANT | cv::BORDER_ISOLATED, cv::Scalar(0));
					slow.setStride(static_cast<int>(padded.step));
					for (int y = 0; y < image.rows; ++y)
						for (int x = 0; x < width; ++x) {
							JunctionCode b;
							const bool isB = image.at<std::uint8_t>(y, x) != 0 && slow.encode(padded.ptr<std::uint8_t>(y + margin) + x + margin, b);
							const JunctionCode &a = codes[static_cast<std::size_t>(y * width + x)];
							ASSERT_EQ(a.segments != 0, isB) << "at " << x << "," << y << ", width " << width << ", threshold " << params.threshold;
							++compared;
							if (!isB)
								continue;
							++junctions;
							ASSERT_TRUE(sameCode(a, b)) << "at " << x << "," << y << ", width " << width;
						}
				}
		}
	}
	EXPECT_GT(junctions, 1000) << "of " << compared << " pixels";
	/* A border narrower than the samples' reach, or rows too short, is refused. */
	JunctionEncoder encoder(decoderLike);
	InkBits ink;
	const std::vector<std::uint64_t> words = pack(text, encoder.margin() - 1, ink);
	std::vector<JunctionCode> codes(static_cast<std::size_t>(text.total()));
	EXPECT_FALSE(encoder.encodeInk(ink, codes.data(), static_cast<std::size_t>(text.cols)));
	const std::vector<std::uint64_t> more = pack(text, encoder.margin(), ink);
	ink.words_per_row -= 1;
	EXPECT_FALSE(encoder.encodeInk(ink, codes.data(), static_cast<std::size_t>(text.cols)));
}

TEST(ImagePyramid, HalvesAndSmooths)
{
	cv::Mat image(101, 203, CV_8UC1, cv::Scalar(100));
	image(cv::Rect(0, 0, 100, 101)).setTo(200);
	ImagePyramid pyramid(256, 128, 4);
	ASSERT_TRUE(pyramid.build(view(image)));
	EXPECT_EQ(pyramid.level(1).width, 102);
	EXPECT_EQ(pyramid.level(1).height, 51);
	EXPECT_EQ(pyramid.level(3).width, 26);
	EXPECT_EQ(pyramid.level(1).at(10, 10), 200);
	EXPECT_EQ(pyramid.level(1).at(90, 10), 100);
	const int edge = pyramid.level(1).at(50, 10);
	EXPECT_GT(edge, 100);
	EXPECT_LT(edge, 200);
	cv::Mat tooLarge(200, 300, CV_8UC1, cv::Scalar(0));
	EXPECT_FALSE(pyramid.build(view(tooLarge)));
}

cv::Mat word(const char *text, double scale)
{
	cv::Mat image(200, 640, CV_8UC1, cv::Scalar(230));
	cv::putText(image, text, cv::Point(20, 130), cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(25), 7, cv::LINE_AA);
	return image;
}

/* Every level is the [1 4 6 4 1] filter at every other pixel with borders replicated, exactly, at any width. */
TEST(ImagePyramid, LevelsAreTheBinomialFilterExactly)
{
	for (const int width : {1, 2, 3, 4, 5, 6, 7, 15, 16, 17, 33, 64, 203, 256}) {
		cv::Mat image(37, width, CV_8UC1);
		cv::randu(image, 0, 256);
		ImagePyramid pyramid(256, 64, 2);
		ASSERT_TRUE(pyramid.build(view(image)));
		const GrayView &half = pyramid.level(1);
		auto at = [&](int x, int y) { return static_cast<int>(image.at<std::uint8_t>(std::clamp(y, 0, image.rows - 1), std::clamp(x, 0, width - 1))); };
		const int taps[5] = {1, 4, 6, 4, 1};
		for (int y = 0; y < half.height; ++y)
			for (int x = 0; x < half.width; ++x) {
				int sum = 0;
				for (int j = 0; j < 5; ++j)
					for (int i = 0; i < 5; ++i)
						sum += taps[j] * taps[i] * at(2 * x + i - 2, 2 * y + j - 2);
				ASSERT_EQ(half.at(x, y), (sum + 128) >> 8) << "width " << width << " at " << x << "," << y;
			}
	}
}

TEST(JunctionDetector, FindsLetterTopsPointingDownAndBottomsPointingUp)
{
	const cv::Mat image = word("TELEFON", 2.4); /* letters about 60 px tall, strokes 7 px */
	JunctionDetectorConfig config;
	config.max_width = 640;
	config.max_height = 200;
	JunctionDetector detector(config);
	ASSERT_TRUE(detector.detect(view(image)));
	const auto junctions = detector.junctions();
	ASSERT_GT(junctions.size(), 20u);
	/* Text from y 75 to 130: tops point down, bottoms point up. */
	int topDown = 0, bottomUp = 0, wrongWay = 0;
	for (const Junction &j : junctions) {
		if (j.y < 95 && j.code.pointsDownOnly())
			++topDown;
		if (j.y > 110 && j.code.pointsUpOnly())
			++bottomUp;
		if ((j.y < 90 && j.code.pointsUpOnly()) || (j.y > 115 && j.code.pointsDownOnly()))
			++wrongWay;
		EXPECT_GE(j.y, 60);
		EXPECT_LE(j.y, 145);
	}
	EXPECT_GT(topDown, 5);
	EXPECT_GT(bottomUp, 5);
	EXPECT_LT(wrongWay, (topDown + bottomUp) / 3);
	/* Nothing in an empty image. */
	cv::Mat empty(200, 640, CV_8UC1, cv::Scalar(128));
	ASSERT_TRUE(detector.detect(view(empty)));
	EXPECT_EQ(detector.junctions().size(), 0u);
}

/*
 * The vector compass test is a speed-up only: on text, noise and blur, at thresholds
 * from 1 to 254 (and 300, which it leaves to the scalar test), every level's keypoints
 * and so every junction are the ones the scalar test finds.
 */
TEST(JunctionDetector, VectorFastFindsTheSameJunctions)
{
	cv::Mat noise(300, 517, CV_8UC1); /* a width that leaves a partial block at each row's end */
	cv::randu(noise, 0, 256);
	cv::Mat blurred;
	cv::GaussianBlur(noise, blurred, cv::Size(0, 0), 1.5);
	cv::Mat text = word("FOUR SCORE AND SEVEN", 1.6);
	std::size_t total = 0;
	for (const cv::Mat *image : {&noise, &blurred, &text})
		for (const int threshold : {1, 20, 60, 254, 300}) {
			JunctionDetectorConfig config;
			config.max_width = 1280, config.max_height = 400;
			config.fast_threshold = threshold;
			JunctionDetector fast(config);
			config.vector_fast = false;
			JunctionDetector scalar(config);
			ASSERT_TRUE(fast.detect(view(*image)));
			ASSERT_TRUE(scalar.detect(view(*image)));
			ASSERT_EQ(fast.lastStats().keypoints, scalar.lastStats().keypoints) << "threshold " << threshold;
			ASSERT_EQ(fast.junctions().size(), scalar.junctions().size());
			for (std::size_t i = 0; i < fast.junctions().size(); ++i) {
				const Junction &a = fast.junctions()[i], &b = scalar.junctions()[i];
				ASSERT_EQ(a.x, b.x);
				ASSERT_EQ(a.y, b.y);
				ASSERT_EQ(a.level, b.level);
				ASSERT_EQ(a.code.pattern, b.code.pattern);
			}
			total += fast.lastStats().keypoints;
		}
	EXPECT_GT(total, 10000u);
}

TEST(JunctionDetector, DetectAllocatesNothing)
{
	const cv::Mat image = word("EXIT LAB", 2.0);
	JunctionDetectorConfig config;
	config.max_width = 640;
	config.max_height = 200;
	JunctionDetector detector(config);
	ASSERT_TRUE(detector.detect(view(image)));
	test::AllocationScope scope;
	for (int i = 0; i < 5; ++i)
		ASSERT_TRUE(detector.detect(view(image)));
	EXPECT_EQ(scope.allocations(), 0u);
	EXPECT_GT(detector.lastStats().junctions, 0u);
}

TEST(JunctionDetector, ACapacityFullIsCountedNotOverrun)
{
	const cv::Mat image = word("EXIT LAB", 2.0);
	JunctionDetectorConfig config;
	config.max_width = 640;
	config.max_height = 200;
	config.max_junctions = 3;
	config.max_keypoints = 50;
	JunctionDetector detector(config);
	ASSERT_TRUE(detector.detect(view(image)));
	EXPECT_EQ(detector.junctions().size(), 3u);
	EXPECT_GT(detector.lastStats().dropped_junctions + detector.lastStats().dropped_keypoints, 0u);
}

} /* namespace */
} /* namespace wayword::textspot */
