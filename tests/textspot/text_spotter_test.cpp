#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "allocation_counter.h"
#include "wayword/textspot/text_spotter.h"
#ifdef WAYWORD_HAVE_RECTIFIER
#include "wayword/textspot/wall_rectifier.h"
#endif

using namespace wayword;

namespace {

/* A light wall (noise of 4 around 190, drawn from `rng`) with SEVEN in capitals 2.4 high, its baseline starting at `at`. */
cv::Mat wallWithSeven(cv::RNG &rng, cv::Point at)
{
	cv::Mat frame(720, 1280, CV_8UC1);
	rng.fill(frame, cv::RNG::NORMAL, 190, 4);
	cv::putText(frame, "SEVEN", at, cv::FONT_HERSHEY_DUPLEX, 2.4, cv::Scalar(30), 5, cv::LINE_AA);
	return frame;
}

} /* namespace */

#ifdef WAYWORD_HAVE_RECTIFIER
namespace {

/* Lettering of a sign: cv::putText's scale and stroke thickness. */
struct Lettering {
	double scale;
	int thickness;
};

/*
 * Three frames of a grey wall (noise of `sigma` around `mean`) with SEVEN and YEARS
 * signs drifting a few pixels from frame to frame.
 */
std::vector<cv::Mat> sevenAndYears(std::uint64_t seed, double mean, double sigma, Lettering seven, Lettering years)
{
	std::vector<cv::Mat> frames;
	cv::RNG rng(seed);
	for (int i = 0; i < 3; ++i) {
		cv::Mat frame(720, 1280, CV_8UC1);
		rng.fill(frame, cv::RNG::NORMAL, mean, sigma);
		cv::putText(frame, "SEVEN", cv::Point(200 + 9 * i, 300), cv::FONT_HERSHEY_DUPLEX, seven.scale, cv::Scalar(30), seven.thickness, cv::LINE_AA);
		cv::putText(frame, "YEARS", cv::Point(700, 520 - 5 * i), cv::FONT_HERSHEY_DUPLEX, years.scale, cv::Scalar(30), years.thickness, cv::LINE_AA);
		frames.push_back(frame);
	}
	return frames;
}

} /* namespace */
#endif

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
	/* Deconvolved for a head turn's blur where the windows lie, or the whole frame first: still none. */
	textspot::SpotterConfig early;
	early.deblur.for_proposals = true;
	textspot::TextSpotter first({"FOUR", "SCORE", "AND", "SEVEN", "YEARS", "AGO"}, early);
	ASSERT_TRUE(first.spot(frames[0]));
	for (textspot::TextSpotter *s : {&spotter, &first})
		for (std::size_t i = 0; i < frames.size(); ++i) {
			test::AllocationScope scope;
			s->setMotionStreak(4.0f + 3.0f * static_cast<float>(i), 0.5f);
			ASSERT_TRUE(s->spot(frames[i]));
			allocations += scope.allocations();
		}
	EXPECT_EQ(spotter.deblur().framesDeblurred(), frames.size());
	EXPECT_EQ(first.deblur().framesDeblurred(), frames.size());
	EXPECT_EQ(allocations, 0u);
}

/* propose() gives the windows spot() decodes, and decodes none (a trainer reads them with its own decoder). */
TEST(TextSpotter, ProposesTheWindowsItWouldDecodeWithoutDecoding)
{
	cv::Mat frame(720, 1280, CV_8UC1);
	cv::RNG rng(5);
	rng.fill(frame, cv::RNG::NORMAL, 150, 12);
	cv::putText(frame, "SCORE", cv::Point(300, 300), cv::FONT_HERSHEY_DUPLEX, 2.5, cv::Scalar(30), 5, cv::LINE_AA);
	/* As it came, and smeared by 5 px and deconvolved for it where the windows lie or (for_proposals) before them. */
	cv::Mat smeared;
	cv::blur(frame, smeared, cv::Size(5, 1));
	for (const int mode : {0, 1, 2}) {
		textspot::SpotterConfig config;
		config.deblur.for_proposals = mode == 2;
		textspot::TextSpotter spotter({"FOUR", "SCORE", "AND"}, config);
		spotter.setMotionStreak(mode == 0 ? 0.0f : 5.0f, 0.0f);
		const cv::Mat &input = mode == 0 ? frame : smeared;
		ASSERT_TRUE(spotter.spot(input));
		ASSERT_FALSE(spotter.detections().empty()) << mode;
		const std::vector<textspot::Proposal> spotted(spotter.windows().begin(), spotter.windows().end());
		ASSERT_TRUE(spotter.propose(input));
		EXPECT_TRUE(spotter.detections().empty());
		ASSERT_EQ(spotter.windows().size(), spotted.size()) << mode;
		for (std::size_t i = 0; i < spotted.size(); ++i) {
			EXPECT_EQ(spotter.windows()[i].x, spotted[i].x);
			EXPECT_EQ(spotter.windows()[i].y, spotted[i].y);
			EXPECT_EQ(spotter.windows()[i].width, spotted[i].width);
			EXPECT_EQ(spotter.windows()[i].word, spotted[i].word);
		}
		EXPECT_FALSE(spotter.propose(cv::Mat()));
	}
}

TEST(TextSpotter, RefusesFramesItWasNotSizedFor)
{
	textspot::TextSpotter spotter({"FOUR"});
	EXPECT_FALSE(spotter.spot(cv::Mat()));
	EXPECT_FALSE(spotter.spot(cv::Mat(800, 1400, CV_8UC1, cv::Scalar(128))));
	/* A frame it takes, then one it refuses: no decoded frame is left over from the first. */
	const cv::Mat taken(720, 1280, CV_8UC1, cv::Scalar(128));
	ASSERT_TRUE(spotter.spot(taken));
	EXPECT_EQ(spotter.decodedFrame().data, taken.data);
	EXPECT_FALSE(spotter.spot(cv::Mat(100, 100, CV_8UC3, cv::Scalar(128, 128, 128))));
	EXPECT_TRUE(spotter.decodedFrame().empty());
}

#ifdef WAYWORD_HAVE_RECTIFIER
/* Proposals from extremal regions (Algorithm 2) instead of junction windows: they find the signs and allocate nothing per frame. */
TEST(TextSpotter, RegionProposalsFindSignsWithoutAllocating)
{
	const std::vector<cv::Mat> frames = sevenAndYears(4, 190, 4, {2.4, 5}, {1.8, 4});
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

#ifdef WAYWORD_HAVE_RECTIFIER
/*
 * Where the depth shows no wall under any window, each is read on the walls assumed
 * (head-on and 77 degrees, on the side its text's taper shows), and a frame of them
 * allocates nothing after the first.
 */
TEST(TextSpotter, AssumedWallsOnTheTextsSideAllocateNothing)
{
	const std::vector<cv::Mat> frames = sevenAndYears(5, 180, 6, {2.0, 4}, {1.6, 3});
	geometry::PinholeCamera rgb;
	rgb.width = 1280, rgb.height = 720, rgb.fx = rgb.fy = 1000.0, rgb.cx = 639.5, rgb.cy = 359.5;
	geometry::PinholeCamera depth = rgb;
	depth.width = 320, depth.height = 180, depth.fx = depth.fy = 250.0, depth.cx = 159.5, depth.cy = 89.5;
	textspot::RectifierConfig walls;
	ASSERT_TRUE(textspot::parseAssumedWalls("0,77,-77", walls.assumed_walls));
	textspot::WallRectifier rectifier(rgb, depth, Eigen::Isometry3d::Identity(), {}, walls);
	rectifier.setDepth({nullptr, 0, 0, 1000.0}); /* no depth frame: every window on assumed walls */
	textspot::TextSpotter spotter({"SEVEN", "YEARS", "AGO"});
	ASSERT_TRUE(spotter.spot(frames[0], &rectifier));
	std::uint64_t allocations = 0;
	for (std::size_t i = 1; i < frames.size(); ++i) {
		test::AllocationScope scope;
		ASSERT_TRUE(spotter.spot(frames[i], &rectifier));
		allocations += scope.allocations();
	}
	EXPECT_EQ(allocations, 0u);
	EXPECT_EQ(rectifier.rectified(), 0u);
	EXPECT_GT(rectifier.assumed(), 0u) << "windows were read on assumed walls";
	EXPECT_GT(rectifier.offSide(), 0u) << "level text shows no side: its turned walls are passed over";
	/* Level text is read on the head-on wall alone (not as the window is as well): both words still. */
	std::vector<std::string> read;
	for (const textspot::Detection &d : spotter.detections())
		read.push_back(spotter.lexicon()[static_cast<std::size_t>(d.word)]);
	EXPECT_NE(std::find(read.begin(), read.end(), "SEVEN"), read.end());
	EXPECT_NE(std::find(read.begin(), read.end(), "YEARS"), read.end());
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

/* A word narrower in the image than min_letter_px a letter is not accepted, and counted; 0 turns the rule off. */
TEST(TextSpotter, RefusesWordsTooNarrowToPlace)
{
	cv::RNG rng(5);
	cv::Mat frame = wallWithSeven(rng, cv::Point(300, 300));
	int base = 0;
	const float width = static_cast<float>(cv::getTextSize("SEVEN", cv::FONT_HERSHEY_DUPLEX, 2.4, 5, &base).width);
	auto spotAt = [&](float minLetterPx, std::uint64_t &narrow) {
		textspot::SpotterConfig config;
		config.min_letter_px = minLetterPx;
		textspot::TextSpotter spotter({"SEVEN", "YEARS", "AGO"}, config);
		EXPECT_TRUE(spotter.spot(frame));
		narrow = spotter.tooNarrow();
		return spotter.detections().size();
	};
	std::uint64_t narrow = 0;
	ASSERT_EQ(spotAt(0.0f, narrow), 1u) << "SEVEN read with the rule off";
	EXPECT_EQ(narrow, 0u);
	EXPECT_EQ(spotAt(0.1f * width, narrow), 1u) << "a floor of a tenth of the word's width a letter (half its width for five letters) keeps it";
	EXPECT_EQ(narrow, 0u);
	EXPECT_EQ(spotAt(0.5f * width, narrow), 0u) << "a floor of half the word's width a letter refuses it";
	EXPECT_GE(narrow, 1u) << "counted (once a window that read it)";
}

/* A word ending within frame_margin of the frame's edge may run on beyond it: not accepted, counted. */
TEST(TextSpotter, RefusesWordsAtTheFramesEdge)
{
	cv::RNG rng(5);
	cv::Mat frame = wallWithSeven(rng, cv::Point(300, 300));
	int base = 0;
	const cv::Size size = cv::getTextSize("YEARS", cv::FONT_HERSHEY_DUPLEX, 2.4, 5, &base);
	cv::putText(frame, "YEARS", cv::Point(frame.cols - 3 - size.width, 520), cv::FONT_HERSHEY_DUPLEX, 2.4, cv::Scalar(30), 5, cv::LINE_AA);
	auto spotWithMargin = [&](int margin, std::uint64_t &cut) {
		textspot::SpotterConfig config;
		config.frame_margin = margin;
		textspot::TextSpotter spotter({"SEVEN", "YEARS", "AGO"}, config);
		EXPECT_TRUE(spotter.spot(frame));
		cut = spotter.cutByFrame();
		std::vector<int> words;
		for (const textspot::Detection &d : spotter.detections()) {
			words.push_back(d.word);
			if (margin > 0)
				for (std::size_t c = 0; c < 4; ++c) {
					EXPECT_GE(d.quad[2 * c], static_cast<float>(margin));
					EXPECT_LE(d.quad[2 * c], static_cast<float>(frame.cols - margin));
				}
		}
		return words;
	};
	std::uint64_t cut = 0;
	const std::vector<int> all = spotWithMargin(0, cut);
	EXPECT_EQ(cut, 0u);
	ASSERT_NE(std::find(all.begin(), all.end(), 1), all.end()) << "the premise: YEARS reads without the margin";
	const std::vector<int> inside = spotWithMargin(8, cut);
	EXPECT_GT(cut, 0u);
	EXPECT_EQ(std::find(inside.begin(), inside.end(), 1), inside.end());
	EXPECT_NE(std::find(inside.begin(), inside.end(), 0), inside.end()) << "SEVEN, well inside, still reads";
}

/* One place holds one word: MEN read inside CONTINENT goes, words side by side or shorter-inside-nothing stay. */
TEST(TextSpotter, DropsAWordInsideALongerOne)
{
	const std::vector<std::string> lexicon = {"MEN", "CONTINENT", "NEW", "AGO"};
	auto box = [](int word, float x0, float y0, float x1, float y1) {
		textspot::Detection d;
		d.word = word;
		d.score = 0.9f;
		d.quad = {x0, y0, x1, y0, x1, y1, x0, y1};
		return d;
	};
	std::vector<textspot::Detection> detections = {
		box(0, 811, 112, 880, 161),  /* MEN over the end of CONTINENT: dropped */
		box(1, 739, 100, 881, 175),  /* CONTINENT */
		box(2, 600, 150, 657, 200),  /* NEW beside it, overlapping a little: kept */
		box(3, 300, 300, 360, 340),  /* AGO elsewhere: kept */
		box(2, 820, 90, 900, 140),   /* NEW half over CONTINENT's corner: under 70 % inside, kept */
	};
	std::vector<std::uint8_t> scratch(detections.size());
	const std::size_t kept = textspot::dropWordsInsideLonger(detections, lexicon, scratch);
	ASSERT_EQ(kept, 4u);
	EXPECT_EQ(detections[0].word, 1);
	EXPECT_EQ(detections[1].word, 2);
	EXPECT_EQ(detections[2].word, 3);
	EXPECT_EQ(detections[3].word, 2);
	/* A word of equal length is not inside a longer one: both stay. */
	std::vector<textspot::Detection> same = {box(2, 0, 0, 50, 30), box(3, 0, 0, 50, 30)};
	EXPECT_EQ(textspot::dropWordsInsideLonger(same, lexicon, scratch), 2u);
	/* Scratch for fewer detections than given: those past it are kept, none lost. */
	std::vector<textspot::Detection> nested = {box(1, 0, 0, 200, 40), box(3, 100, 5, 150, 35), box(0, 10, 5, 60, 35)};
	std::vector<std::uint8_t> small(2);
	ASSERT_EQ(textspot::dropWordsInsideLonger(nested, lexicon, small), 2u);
	EXPECT_EQ(nested[0].word, 1);
	EXPECT_EQ(nested[1].word, 0);
}

/*
 * A word refused for its score alone is handed on as a near miss, with its quad, when
 * near misses are asked for; a word accepted is not a near miss too, and a
 * near miss costs no allocation per frame.
 */
TEST(TextSpotter, HandsOnNearMissesForTheMapToVerify)
{
	cv::RNG rng(5);
	std::vector<cv::Mat> frames;
	for (int i = 0; i < 3; ++i) {
		/* In the middle: a near miss keeps its own width from the frame's sides. */
		frames.push_back(wallWithSeven(rng, cv::Point(480 + 7 * i, 300)));
	}
	const std::vector<std::string> lexicon = {"SEVEN", "YEARS", "AGO"};
	textspot::SpotterConfig plain;
	textspot::TextSpotter reference(lexicon, plain);
	ASSERT_TRUE(reference.spot(frames[0]));
	ASSERT_FALSE(reference.detections().empty()) << "the premise: SEVEN reads at the default acceptance";
	const float score = reference.detections()[0].score;
	EXPECT_TRUE(reference.nearMisses().empty()) << "no near misses unless asked for";

	/* Acceptance above what SEVEN scores: refused, and handed on where near misses are asked for. */
	textspot::SpotterConfig strict = plain;
	strict.decoder.accept_score = std::min(1.0f, score + 0.01f);
	strict.decoder.short_word_score = strict.decoder.accept_score;
	strict.decoder.near_miss_score = 0.5f;
	strict.max_near_misses = 4;
	textspot::TextSpotter spotter(lexicon, strict);
	ASSERT_TRUE(spotter.spot(frames[0]));
	EXPECT_TRUE(std::none_of(spotter.detections().begin(), spotter.detections().end(), [](const textspot::Detection &d) { return d.word == 0; }));
	const auto seven = std::find_if(spotter.nearMisses().begin(), spotter.nearMisses().end(), [](const textspot::Detection &d) { return d.word == 0; });
	ASSERT_NE(seven, spotter.nearMisses().end());
	EXPECT_GE(seven->score, 0.5f);
	EXPECT_LT(seven->score, strict.decoder.accept_score);
	/* Its quad is where the word is, about as an accepted reading's is. */
	const cv::Rect near = cv::boundingRect(std::vector<cv::Point2f>{{seven->quad[0], seven->quad[1]}, {seven->quad[4], seven->quad[5]}});
	const auto &r = reference.detections()[0].quad;
	const cv::Rect accepted = cv::boundingRect(std::vector<cv::Point2f>{{r[0], r[1]}, {r[4], r[5]}});
	EXPECT_GE(static_cast<double>((near & accepted).area()) / static_cast<double>((near | accepted).area()), 0.6);
	EXPECT_LE(spotter.nearMisses().size(), 4u);
	/* None kept a frame: none marked either. */
	textspot::SpotterConfig none = strict;
	none.max_near_misses = 0;
	textspot::TextSpotter keepsNone(lexicon, none);
	ASSERT_TRUE(keepsNone.spot(frames[0]));
	EXPECT_TRUE(keepsNone.nearMisses().empty());
	/* One near miss per word and place. */
	EXPECT_EQ(std::count_if(spotter.nearMisses().begin(), spotter.nearMisses().end(), [](const textspot::Detection &d) { return d.word == 0; }), 1);

	/* Accepted words are never also near misses. */
	textspot::SpotterConfig accepting = plain;
	accepting.decoder.near_miss_score = 0.5f;
	accepting.max_near_misses = 4;
	textspot::TextSpotter both(lexicon, accepting);
	ASSERT_TRUE(both.spot(frames[0]));
	ASSERT_FALSE(both.detections().empty());
	for (const textspot::Detection &n : both.nearMisses())
		for (const textspot::Detection &d : both.detections()) {
			const float x0 = std::max(n.quad[0], d.quad[0]), x1 = std::min(n.quad[2], d.quad[2]);
			EXPECT_TRUE(x1 <= x0 || n.word != d.word) << "a near miss on an accepted word";
		}

	/* Within its own width of the frame's side: the edge may cut it, so it is no near miss. */
	const cv::Mat atEdge = wallWithSeven(rng, cv::Point(60, 300));
	ASSERT_TRUE(reference.spot(atEdge));
	ASSERT_FALSE(reference.detections().empty()) << "the premise: SEVEN reads there when accepted";
	ASSERT_TRUE(spotter.spot(atEdge));
	EXPECT_TRUE(std::none_of(spotter.nearMisses().begin(), spotter.nearMisses().end(), [](const textspot::Detection &d) { return d.word == 0; }));

	std::uint64_t allocations = 0;
	for (std::size_t i = 1; i < frames.size(); ++i) {
		test::AllocationScope scope;
		ASSERT_TRUE(spotter.spot(frames[i]));
		allocations += scope.allocations();
	}
	EXPECT_EQ(allocations, 0u);
}

/*
 * SEVEN smeared along the rows by a head turn of 15 px is not read; told the streak,
 * the spotter deconvolves the frame (where its windows lie, or the whole of it before
 * the proposals) and reads it, as it does at 7 px.
 */
TEST(TextSpotter, ReadsAWordAHeadTurnBlurredOnceToldTheStreak)
{
	const std::vector<std::string> lexicon = {"FOUR", "SCORE", "AND", "SEVEN", "YEARS", "AGO"};
	cv::RNG rng(7);
	cv::Mat sharp(720, 1280, CV_8UC1);
	rng.fill(sharp, cv::RNG::NORMAL, 190, 1);
	cv::putText(sharp, "SEVEN", cv::Point(400, 400), cv::FONT_HERSHEY_DUPLEX, 1.2, cv::Scalar(30), 3, cv::LINE_AA);
	for (const bool early : {false, true}) {
	textspot::SpotterConfig config;
	config.deblur.for_proposals = early;
	textspot::TextSpotter spotter(lexicon, config);
	ASSERT_TRUE(spotter.spot(sharp));
	ASSERT_EQ(spotter.detections().size(), 1u);
	EXPECT_EQ(spotter.detections()[0].word, 3);
	for (const int length : {7, 15}) {
		cv::Mat blurred, noise(720, 1280, CV_8UC1);
		cv::blur(sharp, blurred, cv::Size(length, 1));
		cv::RNG noiseRng(static_cast<std::uint64_t>(100 + length)); /* the same frames in both modes */
		noiseRng.fill(noise, cv::RNG::NORMAL, 0, 2);
		blurred += noise;
		spotter.setMotionStreak(0.0f, 0.0f);
		ASSERT_TRUE(spotter.spot(blurred));
		EXPECT_EQ(spotter.decodedFrame().data, blurred.data) << "read as it came";
		if (length == 15) { /* at 7 px the Hershey faces of a build without FreeType still read it smeared */
			EXPECT_TRUE(spotter.detections().empty()) << length;
		}
		spotter.setMotionStreak(static_cast<float>(length), 0.0f);
		ASSERT_TRUE(spotter.spot(blurred));
		ASSERT_EQ(spotter.detections().size(), 1u) << length << (early ? ", the whole frame first" : ", where the windows lie");
		EXPECT_EQ(spotter.detections()[0].word, 3) << length;
		/* A tool decoding the windows again reads the deconvolved frame, sharper where the word is than the frame given. */
		ASSERT_NE(spotter.decodedFrame().data, blurred.data);
		ASSERT_EQ(spotter.decodedFrame().size(), blurred.size());
		const cv::Rect word(380, 350, 200, 70);
		EXPECT_LT(cv::norm(spotter.decodedFrame()(word), sharp(word), cv::NORM_L2), cv::norm(blurred(word), sharp(word), cv::NORM_L2)) << length;
	}
	EXPECT_EQ(spotter.deblur().framesDeblurred(), 2u);
	}
}
