// bench_textspot: the text spotter's stages on the frames of a recorded or simulated
// session, with per-stage median time and the proposal recall against the session's
// ground-truth word quads (words.txt). Usage:
//   bench_textspot SESSION_DIR [--frames N] [--every K] [--debug DIR]
// It prints a Table I of our own (time and counts per stage) and the recall at 50 %
// overlap for lexicon words at least 24 px tall. `--why 1` (with --rectify 1) adds
// where each true word was lost (seen at half its width or more, and at less), and lists the false
// detections; with BENCH_WHY_DIR=DIR set it also writes the crops of both there. `--deblur K`
// (with --rectify 1) gives the spotter each frame's motion blur over an exposure of
// --exposure-ms (default 12) from the session's VIO, as the pipeline does, with the Wiener
// constant K (the pipeline's 0.01); --deblur-dft 1 instead deconvolves the whole frame by DFT
// before the spotter sees it (a reference, about 50 ms a frame). `--why 1` decodes the windows
// again in the frame the spotter decoded them in (TextSpotter::decodedFrame: deconvolved where
// they lie with --deblur), so its losses are the spotter's own.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "session_truth.h"
#ifdef WAYWORD_BENCH_RECTIFY
#include "session_walls.h"
#endif
#include "wayword/textspot/junction_detector.h"
#include "wayword/textspot/text_spotter.h"
#include "wayword/textspot/word_proposals.h"

using namespace wayword::textspot;

using wayword::bench::median;
using Truth = wayword::bench::WordTruth;

namespace {

float iou(const Proposal &p, const Truth &t)
{
	return wayword::bench::iou({p.x, p.y, p.width, p.height}, t);
}

/* A detection's quad (a perspective quad where the word was searched on its wall) as its bounding box. */
Proposal boundsOf(const Detection &d)
{
	const wayword::bench::Box b = wayword::bench::quadBounds(d.quad);
	return Proposal{b.x, b.y, b.width, b.height, d.word, d.score};
}

/* A true word's image width a letter (its box width over its letters), px: what a foreshortened view leaves each letter. */
float widthALetter(const Truth &t)
{
	return (t.x1 - t.x0) / static_cast<float>(std::max<std::size_t>(1, t.text.size()));
}

/*
 * The frame deconvolved (Wiener, constant k) with a motion blur of (dx, dy) px: a line
 * through the origin, rasterised as the simulator rasterises its blur. Over the whole
 * frame by DFT, a measurement of what undoing the blur buys (about 50 ms a frame), not
 * the way the spotter would do it.
 */
cv::Mat deblurred(const cv::Mat &gray, double dx, double dy, double k)
{
	const double length = std::hypot(dx, dy);
	if (length < 1.0 || k <= 0.0)
		return gray;
	constexpr int kPad = 32; /* mirrored, so the frame's sides do not ring */
	cv::Mat padded;
	cv::copyMakeBorder(gray, padded, kPad, kPad, kPad, kPad, cv::BORDER_REFLECT);
	const int width = cv::getOptimalDFTSize(padded.cols), height = cv::getOptimalDFTSize(padded.rows);
	cv::Mat image = cv::Mat::zeros(height, width, CV_32F), psf = cv::Mat::zeros(height, width, CV_32F);
	padded.convertTo(image(cv::Rect(0, 0, padded.cols, padded.rows)), CV_32F);
	const int steps = 4 * std::min(31, static_cast<int>(std::ceil(length)) | 1);
	for (int i = 0; i <= steps; ++i) {
		const double s = (static_cast<double>(i) / steps - 0.5) * length;
		const int x = static_cast<int>(std::lround(s * dx / length)), y = static_cast<int>(std::lround(s * dy / length));
		psf.at<float>((y + height) % height, (x + width) % width) += 1.0f;
	}
	psf /= cv::sum(psf)[0];
	cv::Mat G, H;
	cv::dft(image, G, cv::DFT_COMPLEX_OUTPUT);
	cv::dft(psf, H, cv::DFT_COMPLEX_OUTPUT);
	for (int y = 0; y < height; ++y)
		for (int x = 0; x < width; ++x) {
			const cv::Vec2f g = G.at<cv::Vec2f>(y, x), h = H.at<cv::Vec2f>(y, x);
			const float d = h[0] * h[0] + h[1] * h[1] + static_cast<float>(k); /* G conj(H) / (|H|^2 + k) */
			G.at<cv::Vec2f>(y, x) = cv::Vec2f((g[0] * h[0] + g[1] * h[1]) / d, (g[1] * h[0] - g[0] * h[1]) / d);
		}
	cv::Mat restored, out;
	cv::idft(G, restored, cv::DFT_REAL_OUTPUT | cv::DFT_SCALE);
	restored(cv::Rect(kPad, kPad, gray.cols, gray.rows)).convertTo(out, CV_8U);
	return out;
}

} /* namespace */

int main(int argc, char **argv)
{
	if (argc < 2 || std::string(argv[1]) == "--help") {
		std::fprintf(stderr, "usage: bench_textspot SESSION_DIR [--frames N] [--every K] [--debug DIR] [--accept S] [--margin M] [--short S] [--short-letters N] [--other-words LIST] [--frame-margin PX] [--min-letter-px PX] [--inside-longer 0|1] [--boundary-ink F] [--count-letters 0|1] [--letter-core F] [--column-polarity 0|1] [--score-on-ink 0|1] [--counter-examples 0|1] [--near-misses N] [--verify 0|1] [--verifier-logit L] [--fine-letters N] [--fine-steps N] [--shortlist N] [--max-models N] [--occluder-gap M] [--ring F] [--max-proposals N] [--models FILE] [--oracle 1] [--rectify 1] [--why 1] [--decoder junction|tesseract] [--proposals junctions|regions|both] [--assume-walls DEGREES,...] [--text-side 0|1] [--grow F] [--grow-vertical F] [--plane-visits N] [--text-fraction F] [--text-margin F] [--framed-height PX] [--write-crops DIR] [--deblur K] [--exposure-ms E] [--deblur-min-streak PX] [--deblur-proposals 0|1] [--deblur-dft 0|1]\n");
		return argc < 2 ? 2 : 0;
	}
	const std::string dir = argv[1];
	int frames = 200, every = 5;
	std::string debug, crops;
	for (int i = 2; i + 1 < argc; i += 2) {
		const std::string key = argv[i];
		if (key == "--frames") frames = std::atoi(argv[i + 1]);
		else if (key == "--every") every = std::max(1, std::atoi(argv[i + 1]));
		else if (key == "--debug") debug = argv[i + 1];
		else if (key == "--write-crops") crops = argv[i + 1];
	}
	std::ofstream cropList;
	int cropCount = 0;
	if (!crops.empty()) {
		std::filesystem::create_directories(crops);
		cropList.open(crops + "/list.txt");
		cropList << "# proposal crops overlapping a true word by half, for `wayword spot --learn`\n";
	}
	wayword::bench::SessionTruth session = wayword::bench::readSessionTruth(dir);
	const std::vector<std::string> &lexicon = session.lexicon;
	const auto &rgb = session.rgb;
	auto &truth = session.words;
	if (lexicon.empty() || rgb.empty()) {
		std::fprintf(stderr, "bench_textspot: %s has no lexicon.txt or rgb.txt entries\n", dir.c_str());
		return 1;
	}
	SpotterConfig config;
#ifdef WAYWORD_BENCH_RECTIFY
	wayword::textspot::RectifierConfig rectifierConfig;
#endif
	for (int i = 2; i + 1 < argc; i += 2) {
		const std::string key = argv[i];
		if (key == "--accept") config.decoder.accept_score = std::strtof(argv[i + 1], nullptr);
		else if (key == "--deblur") config.deblur.wiener = std::strtof(argv[i + 1], nullptr);
		else if (key == "--deblur-min-streak") config.deblur.min_streak_px = std::strtof(argv[i + 1], nullptr);
		else if (key == "--deblur-proposals") config.deblur.for_proposals = std::atoi(argv[i + 1]) != 0;
		else if (key == "--margin") config.decoder.accept_margin = std::strtof(argv[i + 1], nullptr);
		else if (key == "--short") config.decoder.short_word_score = std::strtof(argv[i + 1], nullptr);
		else if (key == "--short-letters") config.decoder.short_word_letters = std::atoi(argv[i + 1]);
		else if (key == "--other-words") {
			if (const wayword::Status parsed = wayword::textspot::parseWordList(argv[i + 1], config.decoder.other_words); !parsed) {
				std::fprintf(stderr, "bench_textspot: --other-words: %s\n", parsed.message().c_str());
				return 2;
			}
		}
		else if (key == "--frame-margin") config.frame_margin = std::atoi(argv[i + 1]);
		else if (key == "--min-letter-px") config.min_letter_px = static_cast<float>(std::atof(argv[i + 1]));
		else if (key == "--inside-longer") config.drop_inside_longer = std::atoi(argv[i + 1]) != 0;
		else if (key == "--boundary-ink") config.decoder.search_boundary_ink = std::strtof(argv[i + 1], nullptr);
		else if (key == "--count-letters") config.decoder.count_letters = std::atoi(argv[i + 1]) != 0;
		else if (key == "--letter-core") config.decoder.letter_core = std::strtof(argv[i + 1], nullptr);
		else if (key == "--column-polarity") config.decoder.column_polarity = std::atoi(argv[i + 1]) != 0;
		else if (key == "--score-on-ink") config.decoder.score_on_ink = std::atoi(argv[i + 1]) != 0;
		else if (key == "--counter-examples") config.decoder.counter_examples = std::atoi(argv[i + 1]) != 0;
		else if (key == "--near-misses") {
			/* The pipeline's near misses (spotter.max_near_misses, near_miss_score 0.6 and 0.85): the verifier judges those. */
			config.max_near_misses = std::atoi(argv[i + 1]);
			config.decoder.near_miss_score = config.max_near_misses > 0 ? 0.6f : 0.0f;
		} else if (key == "--verify") config.decoder.verify_near_misses = std::atoi(argv[i + 1]) != 0;
		else if (key == "--verifier-logit") config.decoder.verifier_logit = static_cast<float>(std::atof(argv[i + 1]));
		else if (key == "--fine-letters") config.decoder.fine_search_letters = std::atoi(argv[i + 1]);
		else if (key == "--fine-steps") config.decoder.fine_search_steps = std::atoi(argv[i + 1]);
		else if (key == "--shortlist") config.decoder.shortlist_words = std::atoi(argv[i + 1]);
		else if (key == "--max-models") config.decoder.max_models_per_word = std::atoi(argv[i + 1]);
		else if (key == "--occluder-gap") config.occluder_gap = std::strtof(argv[i + 1], nullptr);
		else if (key == "--ring") config.proposals.max_outside_ratio = std::strtof(argv[i + 1], nullptr);
		else if (key == "--max-proposals") config.proposals.max_proposals = std::atoi(argv[i + 1]);
		else if (key == "--proposals") {
			if (!parseProposalSource(argv[i + 1], config.source)) {
				std::fprintf(stderr, "bench_textspot: --proposals: '%s' is not junctions, regions or both\n", argv[i + 1]);
				return 2;
			}
		}
#ifdef WAYWORD_HAVE_RECTIFIER
		else if (key == "--regions-without-depth") config.regions.keep_without_depth = std::atoi(argv[i + 1]) != 0;
#ifdef WAYWORD_BENCH_RECTIFY
		else if (key == "--grow-vertical") rectifierConfig.grow_vertical = static_cast<float>(std::atof(argv[i + 1]));
		else if (key == "--plane-visits") rectifierConfig.plane_max_visits = std::atoi(argv[i + 1]);
		else if (key == "--grow") rectifierConfig.grow = static_cast<float>(std::atof(argv[i + 1]));
		else if (key == "--text-fraction") rectifierConfig.text_fraction = static_cast<float>(std::atof(argv[i + 1]));
		else if (key == "--framed-height") rectifierConfig.framed_height = std::atoi(argv[i + 1]);
		else if (key == "--text-margin") rectifierConfig.text_margin = static_cast<float>(std::atof(argv[i + 1]));
		else if (key == "--text-side") rectifierConfig.assumed_walls_on_text_side = std::atoi(argv[i + 1]) != 0;
		else if (key == "--assume-walls") {
			if (const wayword::Status parsed = parseAssumedWalls(argv[i + 1], rectifierConfig.assumed_walls); !parsed) {
				std::fprintf(stderr, "bench_textspot: --assume-walls: %s\n", parsed.message().c_str());
				return 2;
			}
		}
#endif
		else if (key == "--regions-median") config.regions.median_line = std::atoi(argv[i + 1]) != 0;
		else if (key == "--regions-level") config.regions.level = std::atoi(argv[i + 1]);
		else if (key == "--regions-contrast") config.regions.min_block_contrast = config.regions.regions.min_contrast = std::atoi(argv[i + 1]);
#endif
	}
	TextSpotter spotter(lexicon, config);
	bool oracle = false;
	for (int i = 2; i + 1 < argc; i += 2)
		oracle = oracle || (std::string(argv[i]) == "--oracle" && std::string(argv[i + 1]) == "1");
	/* Per width-shown bin (tenths): true words >= 24 px; read right from the box; from the rectified quad. */
	int oracleWords[11] = {}, oracleBox[11] = {}, oracleQuad[11] = {}, oracleSearched[11] = {};
	for (int i = 2; i + 1 < argc; i += 2)
		if (std::string(argv[i]) == "--models") {
			const wayword::Status loaded = spotter.decoder().loadModels(argv[i + 1]);
			if (!loaded) {
				std::fprintf(stderr, "bench_textspot: %s\n", loaded.toString().c_str());
				return 1;
			}
			if (spotter.decoder().modelsDroppedAtLoad() > 0)
				std::fprintf(stderr, "bench_textspot: %s: %llu models not kept (their word had more than --max-models %d)\n", argv[i + 1],
					     static_cast<unsigned long long>(spotter.decoder().modelsDroppedAtLoad()), config.decoder.max_models_per_word);
		}
	for (int i = 2; i + 1 < argc; i += 2)
		if (std::string(argv[i]) == "--decoder" && std::string(argv[i + 1]) == "tesseract") {
#ifdef WAYWORD_HAVE_TESSERACT
			if (!spotter.useTesseract()) {
				std::fprintf(stderr, "bench_textspot: cannot load Tesseract\n");
				return 1;
			}
#else
			std::fprintf(stderr, "bench_textspot: built without Tesseract\n");
			return 2;
#endif
		}
	bool rectify = false, why = false;
	/* --deblur K: each frame deconvolved for the motion the VIO shows over an exposure (the spotter's MotionDeblur; --deblur-dft 1: the whole frame by DFT) */
	double deblurK = 0.0, exposureMs = 12.0;
	bool deblurDft = false;
	std::vector<double> streaks;
	for (int i = 2; i + 1 < argc; i += 2) {
		if (std::string(argv[i]) == "--deblur")
			deblurK = std::atof(argv[i + 1]);
		if (std::string(argv[i]) == "--exposure-ms")
			exposureMs = std::atof(argv[i + 1]);
		if (std::string(argv[i]) == "--deblur-dft")
			deblurDft = std::string(argv[i + 1]) == "1";
		rectify = rectify || (std::string(argv[i]) == "--rectify" && std::string(argv[i + 1]) == "1");
		why = why || (std::string(argv[i]) == "--why" && std::string(argv[i + 1]) == "1");
	}
	/* Where each true word >= 24 px was lost (--why 1), seen at half its width or more and at less. */
	enum Loss { kNoWindow, kNotRectified, kWrongWord, kBelowAccept, kMisplaced, kRead, kLosses };
	const char *lossNames[kLosses] = {"no window overlaps it by half", "window not rectified (no wall)", "decoded as another word or nothing placed",
					  "its word best but rejected (score, margin, evidence)", "read, but the found quad overlaps it by less than half", "read"};
	int losses[2][kLosses] = {}; /* [0]: seen at >= half their width, [1]: less */
#ifdef WAYWORD_BENCH_RECTIFY
	int noWall[2][kRectifyMisses] = {}; /* words lost for want of a wall: why the furthest-got window found none */
	int offSideReads[2] = {};	     /* unread words an assumed wall off their text's side reads */
	int secondRead[2] = {};		     /* unread words read as another word, theirs second and at a near miss's score */
#endif
#ifdef WAYWORD_BENCH_RECTIFY
	/* Windows rectified onto their wall from the depth frames, as the pipeline decodes them. */
	wayword::bench::SessionWalls walls;
	if (rectify)
		if (const std::string failed = walls.open(dir, rgb.size(), rectifierConfig); !failed.empty()) {
			std::fprintf(stderr, "bench_textspot: --rectify: %s\n", failed.c_str());
			return 1;
		}
	if (deblurK > 0.0 && !rectify) {
		std::fprintf(stderr, "bench_textspot: --deblur needs --rectify 1 (the session's VIO poses)\n");
		return 2;
	}
#else
	if (rectify || deblurK > 0.0) {
		std::fprintf(stderr, "bench_textspot: --rectify and --deblur need the pipeline library in this build\n");
		return 2;
	}
#endif
	const JunctionDetector &detector = spotter.junctions();
	const WordProposer &proposer = spotter.proposer();
	int detections = 0, correctDetections = 0, wordTruths = 0, wordsFound = 0, readableTruths = 0, readableFound = 0;
	/*
	 * Words of the size the target names in both directions: >= 24 px tall and >= 12
	 * px a letter wide, half the height, as a frontal capital of 24 px is 14-17 px
	 * wide. A word foreshortened below it has lost its letters' widths, not its height.
	 */
	int legibleTruths = 0, legibleFound = 0;
	/* Per width-shown bin (tenths; the last holds 1.0 and more): true words >= 24 px, and those the spotter read. */
	int shownWords[11] = {}, shownRead[11] = {};
	/*
	 * Per image width a letter (the word's box width over its letters, px), all true
	 * words >= 24 px and those at less than half their width: whether an oblique view
	 * is unreadable for want of pixels or for want of a better decoder.
	 */
	constexpr float kLetterWidthEdges[] = {4, 6, 8, 10, 12, 16};
	constexpr int kLetterBins = 7;
	int letterWords[2][kLetterBins] = {}, letterRead[2][kLetterBins] = {};
	/*
	 * Per sign (each lexicon word is one sign of the session, landmarks_gt.txt): the
	 * first processed frame it is >= 24 px tall in, and the first it is read in. What a
	 * walker needs is every sign read as it is passed, not every oblique view of it.
	 */
	struct Sign {
		int firstSeen = 0, firstRead = -1; /* processed frames */
		float tallest = 0.0f, widest = 0.0f; /* px; share of its width shown */
	};
	std::map<std::string, Sign> signs;
	/* Each true word >= 24 px: its text, time (s), whether read; for where the unread views lie around the readings. */
	struct View {
		std::string text;
		double t;
		bool read;
	};
	std::vector<View> views;
	std::vector<double> centreAcross, centreUp;
	std::vector<double> centreOffWidths[2], centreOffPixels[2]; /* |across| of right detections: [0] seen at >= half their width, [1] less */
	std::vector<double> nJunctions, nProposals, nWindows, nCandidates, nKeypoints;
	std::vector<double> nRegionPixels, nRegions, nLetters, nRegionProposals, nPriorNormals;
	int truths = 0, found = 0, processed = 0;
	std::vector<double> spotMs; /* the whole of spot() a frame, motion deblur included */
	for (std::size_t f = 0; f < rgb.size() && processed < frames; f += static_cast<std::size_t>(every)) {
		cv::Mat gray = cv::imread(dir + "/" + rgb[f].second, cv::IMREAD_GRAYSCALE);
		if (gray.empty())
			continue;
#ifdef WAYWORD_BENCH_RECTIFY
		if (deblurK > 0.0) {
			double dx = 0.0, dy = 0.0;
			if (walls.streakAt(f, 1e-3 * exposureMs, dx, dy)) {
				streaks.push_back(std::hypot(dx, dy));
				if (deblurDft)
					gray = deblurred(gray, dx, dy, deblurK);
				else
					spotter.setMotionStreak(static_cast<float>(dx), static_cast<float>(dy));
			}
		}
#endif
		++processed;
		const GrayView view{gray.data, gray.cols, gray.rows, static_cast<int>(gray.step)};
		(void)view;
#ifdef WAYWORD_BENCH_RECTIFY
		WallRectifier *wall = walls.at(f); /* reads the depth frame: not the spotter's time */
		const auto started = std::chrono::steady_clock::now();
		if (wall)
			spotter.spot(gray, wall);
		else
			spotter.spot(gray);
#else
		const auto started = std::chrono::steady_clock::now();
		spotter.spot(gray);
#endif
		spotMs.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count());
		/* What the spotter decoded its windows in (deconvolved there with --deblur): windows decoded again below read the same pixels. */
		const cv::Mat decodedGray = spotter.decodedFrame().empty() ? gray : spotter.decodedFrame();
		nKeypoints.push_back(static_cast<double>(detector.lastStats().keypoints));
		nJunctions.push_back(static_cast<double>(detector.lastStats().junctions));
		nWindows.push_back(static_cast<double>(proposer.lastStats().windows));
		nCandidates.push_back(static_cast<double>(proposer.lastStats().candidates));
		nProposals.push_back(static_cast<double>(spotter.windows().size()));
#ifdef WAYWORD_HAVE_RECTIFIER
		if (const RegionProposer *regions = spotter.regions()) {
			nRegionPixels.push_back(regions->lastStats().pixels);
			nRegions.push_back(regions->lastStats().regions);
			nLetters.push_back(regions->lastStats().on_surface);
			nRegionProposals.push_back(regions->lastStats().proposals);
		}
#endif
		/* End to end: a detection is right when it names a visible word it overlaps by half. */
		for (const Detection &d : spotter.detections()) {
			++detections;
			const Proposal box = boundsOf(d);
			bool right = false;
			for (const Truth &t : truth[rgb[f].first])
				if (!right && t.text == lexicon[static_cast<std::size_t>(d.word)] && iou(box, t) >= 0.5f) {
					right = true;
					/* Where the detection's centre lies in the true word, in its widths (heights). */
					centreAcross.push_back(static_cast<double>((box.x + 0.5f * box.width - 0.5f * (t.x0 + t.x1)) / std::max(1.0f, t.x1 - t.x0)));
					centreUp.push_back(static_cast<double>((box.y + 0.5f * box.height - 0.5f * (t.y0 + t.y1)) / std::max(1.0f, t.y1 - t.y0)));
					/* How far off across, in the word's widths and in pixels, by how much of its width it shows. */
					const int oblique = session.widthShown(t) < 0.5f ? 1 : 0;
					const double px = std::abs(static_cast<double>(box.x + 0.5f * box.width - 0.5f * (t.x0 + t.x1)));
					centreOffWidths[oblique].push_back(px / std::max(1.0, static_cast<double>(t.x1 - t.x0)));
					centreOffPixels[oblique].push_back(px);
				}
			correctDetections += right;
			if (!right && why) {
				std::string near = "-";
				float best = 0.0f;
				for (const Truth &t : truth[rgb[f].first])
					if (iou(box, t) > best)
						best = iou(box, t), near = t.text;
				std::printf("false %s %s %.3f box %.0f %.0f %.0fx%.0f near %s IoU %.2f\n", rgb[f].first.c_str(), lexicon[static_cast<std::size_t>(d.word)].c_str(),
					    static_cast<double>(d.score), static_cast<double>(box.x), static_cast<double>(box.y), static_cast<double>(box.width),
					    static_cast<double>(box.height), near.c_str(), static_cast<double>(best));
				if (std::getenv("BENCH_WHY_DIR")) {
					const cv::Rect around = cv::Rect(static_cast<int>(box.x - box.height), static_cast<int>(box.y - box.height / 2), static_cast<int>(box.width + 2 * box.height),
									 static_cast<int>(2 * box.height)) & cv::Rect(0, 0, gray.cols, gray.rows);
					cv::imwrite(std::string(std::getenv("BENCH_WHY_DIR")) + "/false_" + rgb[f].first + "_" + lexicon[static_cast<std::size_t>(d.word)] + ".png", gray(around));
				}
			}
		}
		for (const Truth &t : truth[rgb[f].first]) {
			if (t.height < 24.0f)
				continue;
			++wordTruths;
			bool read = false;
			for (const Detection &d : spotter.detections()) {
				const Proposal box = boundsOf(d);
				read = read || (t.text == lexicon[static_cast<std::size_t>(d.word)] && iou(box, t) >= 0.5f);
			}
			wordsFound += read;
			Sign &sign = signs.try_emplace(t.text, Sign{processed}).first->second;
			if (read && sign.firstRead < 0)
				sign.firstRead = processed;
			sign.tallest = std::max(sign.tallest, t.height);
			sign.widest = std::max(sign.widest, session.widthShown(t));
			views.push_back({t.text, std::atof(rgb[f].first.c_str()), read});
			const int bin = std::clamp(static_cast<int>(session.widthShown(t) * 10.0f), 0, 10);
			++shownWords[bin];
			shownRead[bin] += read;
			const float perLetter = widthALetter(t);
			const int letterBin = static_cast<int>(std::upper_bound(std::begin(kLetterWidthEdges), std::end(kLetterWidthEdges), perLetter) - std::begin(kLetterWidthEdges));
			for (int oblique = 0; oblique <= (session.widthShown(t) < 0.5f ? 1 : 0); ++oblique) {
				++letterWords[oblique][letterBin];
				letterRead[oblique][letterBin] += read;
			}
			if (session.widthShown(t) >= 0.5f) {
				++readableTruths;
				readableFound += read;
			}
			if (perLetter >= 12.0f) {
				++legibleTruths;
				legibleFound += read;
			}
		}
#ifdef WAYWORD_BENCH_RECTIFY
		/* BENCH_WINDOWS_FRAME=<frame id> with BENCH_WHY_DIR: every window's decoder crop of that frame, named by its reading. */
		if (const char *only = std::getenv("BENCH_WINDOWS_FRAME"); only && std::getenv("BENCH_WHY_DIR") && rgb[f].first == only) {
			int k = 0;
			for (const Proposal &p : spotter.windows()) {
				bool rectified = false;
				const cv::Mat crop = spotter.cropFor(decodedGray, p, wall, rectified);
				const Decoded d = spotter.decoder().decode(crop, rectified);
				char name[256];
				std::snprintf(name, sizeof name, "%s/window%02d_%.0f_%.0f_%.0fx%.0f_%s_%.3f_%.3f.png", std::getenv("BENCH_WHY_DIR"), k++,
					      static_cast<double>(p.x), static_cast<double>(p.y), static_cast<double>(p.width), static_cast<double>(p.height),
					      d.best >= 0 ? lexicon[static_cast<std::size_t>(d.best)].c_str() : "-", static_cast<double>(d.score),
					      static_cast<double>(d.margin));
				cv::imwrite(name, crop);
			}
		}
		/* Each window overlapping the word by half decoded again, the best outcome kept. */
		for (const Truth &t : why ? truth[rgb[f].first] : std::vector<Truth>{}) {
			const auto word = std::find(lexicon.begin(), lexicon.end(), t.text);
			if (t.height < 24.0f || word == lexicon.end())
				continue;
			const int index = static_cast<int>(word - lexicon.begin());
			bool read = false;
			for (const Detection &d : spotter.detections())
				read = read || (d.word == index && iou(boundsOf(d), t) >= 0.5f);
			int outcome = kNoWindow, missed = -1;
			bool offSideRead = false, secondHere = false;
			for (const Proposal &p : read ? std::span<const Proposal>{} : spotter.windows()) {
				if (iou(p, t) < 0.5f)
					continue;
				bool rectified = false;
				const cv::Mat crop = spotter.cropFor(decodedGray, p, wall, rectified);
				const Decoded d = spotter.decoder().decode(crop, rectified);
				const auto outcomeOf = [&](const Decoded &got) { return got.best != index ? kWrongWord : got.word != index ? kBelowAccept : kMisplaced; };
				/* Its own word the runner-up, at the pipeline's near-miss floors (0.6; 0.85 for words of up to four letters). */
				const auto secondFits = [&](const Decoded &got) { return got.best != index && got.second == index && got.second_score >= (t.text.size() <= 4 ? 0.85f : 0.6f); };
				secondHere = secondHere || secondFits(d);
				int here = !rectified && wall ? kNotRectified : outcomeOf(d);
				if (!rectified && wall)
					missed = std::max(missed, static_cast<int>(wall->lastMiss()));
				/* No wall from depth: decoded on each assumed wall as the spotter does, and on those off the text's side for what the side test costs. */
				if (!rectified && wall && wall->assumedWalls() > 0) {
					const WallSide side = wall->textSide(decodedGray, p);
					for (int k = 0; k < wall->assumedWalls(); ++k) {
						cv::Mat assumed;
						if (!wall->rectifyAssumed(decodedGray, p, k, assumed))
							continue;
						const Decoded a = spotter.decoder().decode(assumed, true);
						const int there = outcomeOf(a);
						secondHere = secondHere || (wall->assumedWallOnSide(k, side) && secondFits(a));
						if (std::getenv("BENCH_WHY_DIR")) {
							char name[256];
							std::snprintf(name, sizeof name, "%s/%s_%s_%d_w%.2f_h%.0f_wall%+.0f_%s_%.3f_%.3f.png", std::getenv("BENCH_WHY_DIR"), rgb[f].first.c_str(), t.text.c_str(), there,
								      static_cast<double>(session.widthShown(t)), static_cast<double>(t.height), static_cast<double>(rectifierConfig.assumed_walls[static_cast<std::size_t>(k)]),
								      a.best >= 0 ? lexicon[static_cast<std::size_t>(a.best)].c_str() : "-", static_cast<double>(a.score), static_cast<double>(a.margin));
							cv::imwrite(name, assumed);
						}
						if (wall->assumedWallOnSide(k, side))
							here = std::max(here, there);
						else if (there == kMisplaced)
							offSideRead = true;
					}
				}
				outcome = std::max(outcome, here);
				if (std::getenv("BENCH_WHY_DIR")) {
					char name[256];
					std::snprintf(name, sizeof name, "%s/%s_%s_%d_w%.2f_h%.0f_%s_%.3f_%.3f_iou%.2f.png", std::getenv("BENCH_WHY_DIR"), rgb[f].first.c_str(), t.text.c_str(), here,
						      static_cast<double>(session.widthShown(t)), static_cast<double>(t.height), d.best >= 0 ? lexicon[static_cast<std::size_t>(d.best)].c_str() : "-",
						      static_cast<double>(d.score), static_cast<double>(d.margin), static_cast<double>(iou(p, t)));
					cv::imwrite(name, crop);
				}
			}
			++losses[session.widthShown(t) < 0.5f][read ? kRead : outcome];
			secondRead[session.widthShown(t) < 0.5f] += !read && outcome <= kWrongWord && secondHere;
			offSideReads[session.widthShown(t) < 0.5f] += !read && outcome < kMisplaced && offSideRead;
			if (!read && outcome == kNotRectified && missed >= 0)
				++noWall[session.widthShown(t) < 0.5f][missed];
			/* BENCH_UNREAD=1: each unread word, with where it was lost, for listing them by size and angle. */
			if (!read && std::getenv("BENCH_UNREAD"))
				std::printf("unread %s %s: %s%s%s, %.2f of its width shown, %.0f px tall, %.1f px a letter\n", rgb[f].first.c_str(), t.text.c_str(), lossNames[outcome],
					    outcome == kNotRectified && missed >= 0 ? ", " : "", outcome == kNotRectified && missed >= 0 ? rectifyMissName(static_cast<RectifyMiss>(missed)) : "", static_cast<double>(session.widthShown(t)),
					    static_cast<double>(t.height), static_cast<double>(widthALetter(t)));
		}
#endif
		for (const Truth &t : truth[rgb[f].first]) {
			if (t.height < 24.0f)
				continue;
			++truths;
			float best = 0.0f;
			for (const Proposal &p : spotter.windows())
				best = std::max(best, iou(p, t));
			found += best >= 0.5f;
			/* Training data: the proposal windows that hit this word, as the decoder will see them. */
			if (cropList.is_open())
				for (const Proposal &p : spotter.windows()) {
					if (iou(p, t) < 0.5f)
						continue;
					const cv::Rect box = cv::Rect(static_cast<int>(p.x), static_cast<int>(p.y), static_cast<int>(p.width),
								      static_cast<int>(p.height)) & cv::Rect(0, 0, gray.cols, gray.rows);
					const std::string name = "crop" + std::to_string(cropCount++) + ".png";
					cv::imwrite(crops + "/" + name, gray(box));
					cropList << name << ' ' << t.text << '\n';
				}
			if (best < 0.5f && std::getenv("BENCH_TEXTSPOT_MISSES"))
				std::printf("miss %s %s h %.0f box %.0fx%.0f best IoU %.2f\n", rgb[f].first.c_str(), t.text.c_str(),
					    static_cast<double>(t.height), static_cast<double>(t.x1 - t.x0), static_cast<double>(t.y1 - t.y0),
					    static_cast<double>(best));
		}
		/*
		 * The decoder's ceiling: each true word cut out by its bounding box (a perfect
		 * axis-aligned window) and by its quad warped to a frontal rectangle (what
		 * rectification from the wall's normal could reach at best).
		 */
		for (const Truth &t : oracle ? truth[rgb[f].first] : std::vector<Truth>{}) {
			const auto word = std::find(lexicon.begin(), lexicon.end(), t.text);
			if (t.height < 24.0f || word == lexicon.end() || t.x0 < 0 || t.y0 < 0 || t.x1 >= static_cast<float>(gray.cols) ||
			    t.y1 >= static_cast<float>(gray.rows))
				continue;
			const int index = static_cast<int>(word - lexicon.begin());
			const int bin = std::min(10, static_cast<int>(session.widthShown(t) * 10.0f));
			++oracleWords[bin];
			const cv::Rect box(static_cast<int>(t.x0), static_cast<int>(t.y0), static_cast<int>(t.x1 - t.x0) + 1, static_cast<int>(t.y1 - t.y0) + 1);
			oracleBox[bin] += spotter.decoder().decode(gray(box)).word == index;
			const float h = 40.0f, pad = 5.0f, w = h * session.aspect[t.text];
			const cv::Point2f from[4] = {{t.quad[0], t.quad[1]}, {t.quad[2], t.quad[3]}, {t.quad[4], t.quad[5]}, {t.quad[6], t.quad[7]}};
			const cv::Point2f to[4] = {{pad, pad}, {pad + w, pad}, {pad + w, pad + h}, {pad, pad + h}};
			cv::Mat frontal;
			cv::warpPerspective(gray, frontal, cv::getPerspectiveTransform(from, to), cv::Size(static_cast<int>(w + 2 * pad), static_cast<int>(h + 2 * pad)),
					    cv::INTER_AREA);
			oracleQuad[bin] += spotter.decoder().decode(frontal).word == index;
			/* As the spotter reads a rectified window: searched, with a letter's room beside the word. */
			const float side = 0.5f * h;
			const cv::Point2f wide[4] = {{side, pad}, {side + w, pad}, {side + w, pad + h}, {side, pad + h}};
			cv::Mat widened;
			cv::warpPerspective(gray, widened, cv::getPerspectiveTransform(from, wide), cv::Size(static_cast<int>(w + 2 * side), static_cast<int>(h + 2 * pad)),
					    cv::INTER_LINEAR);
			oracleSearched[bin] += spotter.decoder().decode(widened, true).word == index;
		}
		if (!debug.empty()) {
			cv::Mat out;
			cv::cvtColor(gray, out, cv::COLOR_GRAY2BGR);
			for (const Junction &j : detector.junctions())
				cv::circle(out, cv::Point(static_cast<int>(j.x), static_cast<int>(j.y)), 2,
					   j.code.pointsDownOnly() ? cv::Scalar(0, 0, 255) : j.code.pointsUpOnly() ? cv::Scalar(255, 0, 0) : cv::Scalar(0, 160, 0),
					   cv::FILLED);
			for (const Truth &t : truth[rgb[f].first])
				cv::rectangle(out, cv::Rect(static_cast<int>(t.x0), static_cast<int>(t.y0), static_cast<int>(t.x1 - t.x0),
							    static_cast<int>(t.y1 - t.y0)), cv::Scalar(0, 200, 255), 1);
#ifdef WAYWORD_HAVE_RECTIFIER
			if (wall && spotter.regions()) {
				/* Cells the depth frame shows as a floor, ceiling or slanted surface tinted red. */
				const wayword::geometry::SurfacePriors &priors = wall->surfaces();
				for (int y = 0; y < out.rows; ++y)
					for (int x = 0; x < out.cols; ++x)
						if (priors.at(static_cast<float>(x), static_cast<float>(y)).state == wayword::geometry::SurfaceCell::State::kOther)
							out.at<cv::Vec3b>(y, x)[2] = static_cast<std::uint8_t>(std::min(255, out.at<cv::Vec3b>(y, x)[2] + 50));
			}
			if (const RegionProposer *regions = spotter.regions()) {
				/* The searched pixels (walls with contrast) brightened in blue, the rest left grey. */
				const GrayView mask = regions->mask();
				const int k = 1 << regions->config().level;
				for (int y = 0; y < out.rows; ++y)
					for (int x = 0; x < out.cols; ++x)
						if (x / k < mask.width && y / k < mask.height && mask.at(x / k, y / k))
							out.at<cv::Vec3b>(y, x)[0] = static_cast<std::uint8_t>(std::min(255, out.at<cv::Vec3b>(y, x)[0] + 60));
			}
			if (const RegionProposer *regions = spotter.regions())
				for (const ExtremalRegion &r : regions->letters())
					cv::rectangle(out, cv::Rect(r.x0, r.y0, r.width(), r.height()), r.bright ? cv::Scalar(255, 255, 0) : cv::Scalar(255, 0, 255), 1);
#endif
			for (const Proposal &p : spotter.windows()) {
				cv::rectangle(out, cv::Rect(static_cast<int>(p.x), static_cast<int>(p.y), static_cast<int>(p.width), static_cast<int>(p.height)),
					      cv::Scalar(0, 255, 0), 2);
				cv::putText(out, p.word >= 0 ? lexicon[static_cast<std::size_t>(p.word)] : std::string("region"),
					    cv::Point(static_cast<int>(p.x), static_cast<int>(p.y) - 3), cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 255, 0), 1);
			}
			cv::imwrite(debug + "/" + rgb[f].first + ".png", out);
		}
	}
	std::printf("%d frames of %s (every %d)\n", processed, dir.c_str(), every);
	if (!streaks.empty())
		std::printf("deconvolved for motion blur (Wiener, k %.3g, an exposure of %.1f ms): %zu frames, streak median %.1f px\n", deblurK, exposureMs,
			    streaks.size(), median(streaks));
	std::printf("| stage | median time ms | median count |\n|---|---|---|\n");
	std::printf("| FAST keypoints + junction encoding (4 levels) | %.2f | %.0f keypoints, %.0f junctions |\n",
		    spotter.junctionTimer().summary().median_ms, median(nKeypoints), median(nJunctions));
	std::printf("| word windows (C1, C2, C3, ring) + NMS | %.2f | %.0f windows, %.0f candidates, %.0f proposals |\n",
		    spotter.proposalTimer().summary().median_ms, median(nWindows), median(nCandidates), median(nProposals));
	if (!nRegions.empty())
		std::printf("| scene priors + extremal regions (both polarities) + fusion | %.2f | %.0f pixels on walls, %.0f letter-shaped regions, %.0f at a letter's size, %.0f proposals |\n",
			    spotter.regionTimer().summary().median_ms, median(nRegionPixels), median(nRegions), median(nLetters), median(nRegionProposals));
	std::printf("| decoder on every proposal | %.2f | %.1f accepted words per frame (%.1f rectified windows a frame not decoded: no text line) |\n",
		    spotter.decodeTimer().summary().median_ms, processed ? static_cast<double>(detections) / processed : 0.0,
		    processed ? static_cast<double>(spotter.windowsWithoutLine()) / processed : 0.0);
	if (spotter.deblur().framesDeblurred() > 0)
		std::printf("| motion deblur (the frames deconvolved) | %.2f | %llu of %d frames, %llu streaks longer than the filter |\n",
			    spotter.deblurTimer().summary().median_ms, static_cast<unsigned long long>(spotter.deblur().framesDeblurred()), processed,
			    static_cast<unsigned long long>(spotter.deblur().streaksClipped()));
	std::printf("| the whole of spot() a frame | %.2f | |\n", median(spotMs));
#ifdef WAYWORD_BENCH_RECTIFY
	if (const WallRectifier *wall = walls.rectifier(); wall && processed > 0) {
		const WallRectifier &r = *wall;
		const double n = processed;
		std::printf("windows a frame: %.1f rectified from depth, %.1f without a wall, %.1f crops on assumed walls, %.1f sided by their text's taper, %.1f assumed walls passed over as not on their side\n",
			    static_cast<double>(r.rectified()) / n, static_cast<double>(r.unrectified()) / n, static_cast<double>(r.assumed()) / n,
			    static_cast<double>(r.sided()) / n, static_cast<double>(r.offSide()) / n);
	}
#endif
	std::printf("words read but not accepted: %llu within the frame margin, %llu under the minimum width a letter, %llu inside a longer word read there, %llu where a nearer surface hides a longer word's end\n",
		    static_cast<unsigned long long>(spotter.cutByFrame()), static_cast<unsigned long long>(spotter.tooNarrow()),
		    static_cast<unsigned long long>(spotter.insideLonger()), static_cast<unsigned long long>(spotter.occluded()));
	std::printf("readings refused in the decoder: %llu holding more letters than their word, %llu nearer a counter-example than their word's models\n",
		    static_cast<unsigned long long>(spotter.decoder().refusedByLetterCount()),
		    static_cast<unsigned long long>(spotter.decoder().refusedByCounterExample()));
	std::printf("end to end: precision %d / %d = %.3f, recall (words >= 24 px) %d / %d = %.3f\n", correctDetections, detections,
		    detections ? static_cast<double>(correctDetections) / detections : 0.0, wordsFound, wordTruths,
		    wordTruths ? static_cast<double>(wordsFound) / wordTruths : 0.0);
	std::printf("near misses accepted by their word's verifier: %llu (%zu words with a verifier)\n",
		    static_cast<unsigned long long>(spotter.decoder().acceptedByVerifier()), spotter.decoder().verifier().models());
	std::printf("right detections' centres off their word's: median %+.3f of its width across, %+.3f of its height up\n", median(centreAcross), median(centreUp));
	for (int oblique = 0; oblique < 2; ++oblique) {
		std::vector<double> &widths = centreOffWidths[oblique], &pixels = centreOffPixels[oblique];
		std::sort(widths.begin(), widths.end());
		std::sort(pixels.begin(), pixels.end());
		const auto at = [](const std::vector<double> &v, double q) { return v.empty() ? 0.0 : v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))]; };
		std::printf("  of words seen at %s half their width (%zu): off across by %.3f / %.3f of their width (median / 90th percentile), %.1f / %.1f px\n",
			    oblique ? "less than" : "at least", widths.size(), at(widths, 0.5), at(widths, 0.9), at(pixels, 0.5), at(pixels, 0.9));
	}
	std::printf("recall of words >= 24 px seen at >= half their width (at most 60 degrees off): %d / %d = %.3f\n", readableFound,
		    readableTruths, readableTruths ? static_cast<double>(readableFound) / readableTruths : 0.0);
	std::printf("recall of words >= 24 px tall and >= 12 px a letter wide in the image: %d / %d = %.3f\n", legibleFound, legibleTruths,
		    legibleTruths ? static_cast<double>(legibleFound) / legibleTruths : 0.0);
	{
		int signsRead = 0;
		std::vector<double> framesToRead;
		for (const auto &[text, sign] : signs)
			if (sign.firstRead >= 0) {
				++signsRead;
				framesToRead.push_back(sign.firstRead - sign.firstSeen);
			}
		std::printf("signs (lexicon words of the session) >= 24 px in some frame and read in at least one: %d / %zu = %.3f; median %.0f processed frames from the first >= 24 px view to the first reading\n",
			    signsRead, signs.size(), signs.empty() ? 0.0 : static_cast<double>(signsRead) / static_cast<double>(signs.size()),
			    median(framesToRead));
		for (const auto &[text, sign] : signs)
			if (sign.firstRead < 0)
				std::printf("  never read: %s (tallest view %.0f px, at most %.2f of its width shown)\n", text.c_str(), static_cast<double>(sign.tallest),
					    static_cast<double>(sign.widest));
	}
	{
		/* The unread views of signs: how many come within 3 s after a reading of the sign (a tracker could carry them), within 3 s before one, or neither. */
		int after = 0, before = 0, neither = 0, unread = 0;
		for (const View &v : views) {
			if (v.read)
				continue;
			++unread;
			bool readBefore = false, readAfter = false;
			for (const View &r : views)
				if (r.read && r.text == v.text) {
					readBefore = readBefore || (r.t < v.t && v.t - r.t <= 3.0);
					readAfter = readAfter || (r.t > v.t && r.t - v.t <= 3.0);
				}
			after += readBefore;
			before += !readBefore && readAfter;
			neither += !readBefore && !readAfter;
		}
		std::printf("unread true words >= 24 px: %d; within 3 s after a reading of their sign %d, only within 3 s before one %d, neither %d\n", unread, after, before,
			    neither);
	}
	std::printf("| width shown (foreshortening) | true words >= 24 px | read by the spotter |\n|---|---|---|\n");
	for (int b = 0; b <= 10; ++b)
		if (shownWords[b])
			std::printf("| %.1f-%.1f | %d | %.2f |\n", b / 10.0, (b + 1) / 10.0, shownWords[b], static_cast<double>(shownRead[b]) / shownWords[b]);
	std::printf("| image width a letter (px) | true words >= 24 px | read | of them at < half their width | read |\n|---|---|---|---|---|\n");
	for (int b = 0; b < kLetterBins; ++b) {
		if (!letterWords[0][b])
			continue;
		char range[32];
		if (b == 0)
			std::snprintf(range, sizeof(range), "< %.0f", static_cast<double>(kLetterWidthEdges[0]));
		else if (b == kLetterBins - 1)
			std::snprintf(range, sizeof(range), ">= %.0f", static_cast<double>(kLetterWidthEdges[b - 1]));
		else
			std::snprintf(range, sizeof(range), "%.0f-%.0f", static_cast<double>(kLetterWidthEdges[b - 1]), static_cast<double>(kLetterWidthEdges[b]));
		const auto share = [](int part, int whole) { return whole ? static_cast<double>(part) / whole : 0.0; };
		std::printf("| %s | %d | %.2f | %d | %.2f |\n", range, letterWords[0][b], share(letterRead[0][b], letterWords[0][b]), letterWords[1][b],
			    share(letterRead[1][b], letterWords[1][b]));
	}
	if (oracle) {
		std::printf("| width shown | true words >= 24 px | read from their box | read from their rectified quad | searched in it, widened |\n|---|---|---|---|---|\n");
		for (int b = 0; b <= 10; ++b)
			if (oracleWords[b])
				std::printf("| %.1f-%.1f | %d | %.2f | %.2f | %.2f |\n", b / 10.0, (b + 1) / 10.0, oracleWords[b],
					    static_cast<double>(oracleBox[b]) / oracleWords[b], static_cast<double>(oracleQuad[b]) / oracleWords[b],
					    static_cast<double>(oracleSearched[b]) / oracleWords[b]);
	}
	if (why) {
		std::printf("| where true words >= 24 px went (best window outcome) | seen at >= half their width | at less |\n|---|---|---|\n");
		for (int l = 0; l < kLosses; ++l)
			std::printf("| %s | %d | %d |\n", lossNames[l], losses[0][l], losses[1][l]);
#ifdef WAYWORD_BENCH_RECTIFY
		std::printf("| why no wall (the furthest-got window of each such word) | seen at >= half their width | at less |\n|---|---|---|\n");
		for (int m = 0; m < kRectifyMisses; ++m)
			if (noWall[0][m] + noWall[1][m])
				std::printf("| %s | %d | %d |\n", rectifyMissName(static_cast<RectifyMiss>(m)), noWall[0][m], noWall[1][m]);
		std::printf("unread words an assumed wall off their text's side reads: %d seen at >= half their width, %d at less\n", offSideReads[0], offSideReads[1]);
		std::printf("unread words read as another word, theirs second at a near miss's score: %d seen at >= half their width, %d at less\n", secondRead[0], secondRead[1]);
#endif
	}
	std::printf("proposal recall at IoU >= 0.5, words >= 24 px: %d / %d = %.3f\n", found, truths,
		    truths ? static_cast<double>(found) / truths : 0.0);
	return 0;
}
