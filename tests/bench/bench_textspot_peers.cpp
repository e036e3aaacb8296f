// bench_textspot_peers: Wayword's text spotter against the two peers the first paper's
// field compares with, on the same frames of a session with ground truth (words.txt):
//   - OpenCV's cv::text extremal-region pipeline (Neumann & Matas: ERFilter NM1 + NM2 on
//     the NM channels, then erGrouping, horizontal), each grouped box read by the Tesseract decoder
//     and snapped to the lexicon;
//   - Tesseract on the whole frame (sparse text), each word snapped to the lexicon.
// It prints per-frame median time and end-to-end precision / recall (a detection is
// right when it names a true word it overlaps by half; recall over words >= 24 px).
// The peers are slow (seconds a frame), so the default is a handful of frames spread
// over the session. Usage:
//   bench_textspot_peers SESSION_DIR --classifiers DIR [--frames N] [--every K]
//                        [--models FILE] [--accept S] [--short S] [--rectify 0|1]
//                        [--proposals junctions|regions|both]
// DIR holds trained_classifierNM1.xml and trained_classifierNM2.xml
// (../shared/data/scenetext/opencv_contrib_text_samples).

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/text.hpp>
#include <tesseract/baseapi.h>

#include "session_truth.h"
#ifdef WAYWORD_BENCH_RECTIFY
#include "session_walls.h"
#endif
#include "wayword/textspot/tesseract_decoder.h"
#include "wayword/textspot/text_spotter.h"

using namespace wayword;
using namespace wayword::textspot;

namespace {

struct Word {
	int word = -1;
	bench::Box box;
};

/* One system's tally over the frames. */
struct Tally {
	const char *name;
	std::vector<double> ms;
	int detections = 0, right = 0, truths = 0, found = 0;

	void score(const std::vector<Word> &words, const std::vector<bench::WordTruth> &truth, const std::vector<std::string> &lexicon)
	{
		auto matches = [&](const Word &w, const bench::WordTruth &t) {
			return t.text == lexicon[static_cast<std::size_t>(w.word)] && bench::iou(w.box, t) >= 0.5f;
		};
		for (const Word &w : words) {
			++detections;
			right += std::any_of(truth.begin(), truth.end(), [&](const bench::WordTruth &t) { return matches(w, t); });
		}
		for (const bench::WordTruth &t : truth) {
			if (t.height < 24.0f)
				continue;
			++truths;
			found += std::any_of(words.begin(), words.end(), [&](const Word &w) { return matches(w, t); });
		}
	}
};

double millisecondsSince(std::chrono::steady_clock::time_point start)
{
	return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

/* Snaps a reading to the nearest lexicon word (edit distance at most a third of its letters, unique), or -1. */
int snap(const std::string &reading, const std::vector<std::string> &lexicon)
{
	int best = -1, bestDistance = 1 << 20, second = 1 << 20;
	for (std::size_t w = 0; w < lexicon.size(); ++w) {
		const int d = TesseractDecoder::editDistance(reading, lexicon[w]);
		if (d < bestDistance)
			second = bestDistance, bestDistance = d, best = static_cast<int>(w);
		else if (d < second)
			second = d;
	}
	if (best < 0 || second == bestDistance)
		return -1;
	return static_cast<float>(bestDistance) <= 0.34f * static_cast<float>(lexicon[static_cast<std::size_t>(best)].size()) ? best : -1;
}

const char *argument(int argc, char **argv, const char *key)
{
	for (int i = 2; i + 1 < argc; ++i)
		if (std::string(argv[i]) == key)
			return argv[i + 1];
	return nullptr;
}

} /* namespace */

int main(int argc, char **argv)
{
	if (argc < 2 || std::string(argv[1]) == "--help") {
		std::fprintf(stderr, "usage: bench_textspot_peers SESSION_DIR --classifiers DIR [--frames N] [--every K] [--models FILE] "
				     "[--accept S] [--short S] [--short-letters N] [--rectify 0|1] [--assume-walls DEGREES,...|none] [--proposals junctions|regions|both]\n");
		return argc < 2 ? 2 : 0;
	}
	const std::string dir = argv[1];
	const char *classifiers = argument(argc, argv, "--classifiers");
	if (!classifiers || !std::filesystem::exists(std::string(classifiers) + "/trained_classifierNM1.xml")) {
		std::fprintf(stderr, "bench_textspot_peers: --classifiers DIR must hold trained_classifierNM1.xml and trained_classifierNM2.xml\n");
		return 2;
	}
	const std::string cls = classifiers;
	const int frames = argument(argc, argv, "--frames") ? std::atoi(argument(argc, argv, "--frames")) : 8;
	const int every = argument(argc, argv, "--every") ? std::max(1, std::atoi(argument(argc, argv, "--every"))) : 360;
	const bench::SessionTruth session = bench::readSessionTruth(dir);
	if (session.lexicon.empty() || session.rgb.empty() || session.words.empty()) {
		std::fprintf(stderr, "bench_textspot_peers: %s lacks lexicon.txt, rgb.txt or words.txt\n", dir.c_str());
		return 1;
	}
	const std::vector<std::string> &lexicon = session.lexicon;

	SpotterConfig config;
	if (const char *s = argument(argc, argv, "--accept"))
		config.decoder.accept_score = std::strtof(s, nullptr);
	if (const char *s = argument(argc, argv, "--short"))
		config.decoder.short_word_score = std::strtof(s, nullptr);
	if (const char *s = argument(argc, argv, "--short-letters"))
		config.decoder.short_word_letters = std::atoi(s);
	const std::string proposals = argument(argc, argv, "--proposals") ? argument(argc, argv, "--proposals") : "junctions";
	if (!parseProposalSource(proposals, config.source)) {
		std::fprintf(stderr, "bench_textspot_peers: --proposals '%s' is not junctions, regions or both\n", proposals.c_str());
		return 2;
	}
	TextSpotter spotter(lexicon, config);
	if (const char *models = argument(argc, argv, "--models"))
		if (const Status loaded = spotter.decoder().loadModels(models); !loaded) {
			std::fprintf(stderr, "bench_textspot_peers: %s\n", loaded.toString().c_str());
			return 1;
		}
#ifdef WAYWORD_BENCH_RECTIFY
	/* Our spotter as the pipeline runs it: windows rectified onto their wall from the depth frames (--rectify 0: as they are). */
	const char *rectifyArg = argument(argc, argv, "--rectify");
	const bool rectify = !rectifyArg || std::string(rectifyArg) != "0";
	RectifierConfig rectifierConfig;
	if (const char *list = argument(argc, argv, "--assume-walls"))
		if (const Status parsed = parseAssumedWalls(list, rectifierConfig.assumed_walls); !parsed) {
			std::fprintf(stderr, "bench_textspot_peers: --assume-walls: %s\n", parsed.message().c_str());
			return 2;
		}
	bench::SessionWalls walls;
	if (rectify)
		if (const std::string failed = walls.open(dir, session.rgb.size(), rectifierConfig); !failed.empty()) {
			std::fprintf(stderr, "bench_textspot_peers: %s\n", failed.c_str());
			return 1;
		}
#endif
	Expected<std::unique_ptr<TesseractDecoder>> boxReader = TesseractDecoder::create(lexicon);
	tesseract::TessBaseAPI page;
	if (!boxReader || page.Init(nullptr, "eng", tesseract::OEM_LSTM_ONLY) != 0) {
		std::fprintf(stderr, "bench_textspot_peers: cannot load Tesseract's eng model\n");
		return 1;
	}
	page.SetPageSegMode(tesseract::PSM_SPARSE_TEXT);
	page.SetVariable("debug_file", "/dev/null");
	cv::Ptr<cv::text::ERFilter> nm1 = cv::text::createERFilterNM1(cv::text::loadClassifierNM1(cls + "/trained_classifierNM1.xml"), 16,
								       0.00015f, 0.13f, 0.2f, true, 0.1f);
	cv::Ptr<cv::text::ERFilter> nm2 = cv::text::createERFilterNM2(cv::text::loadClassifierNM2(cls + "/trained_classifierNM2.xml"), 0.5f);

	const std::string oursName = "Wayword spotter, " + proposals + " proposals + junction decoder";
	Tally ours{oursName.c_str(), {}};
	Tally er{"cv::text NM1 + NM2 + erGrouping, Tesseract on each group", {}};
	Tally erDetect{"  of which ER extraction and grouping", {}};
	Tally whole{"Tesseract on the whole frame (sparse text), snapped", {}};
	int processed = 0, groups = 0;
	for (std::size_t f = 0; f < session.rgb.size() && processed < frames; f += static_cast<std::size_t>(every)) {
		const cv::Mat bgr = cv::imread(dir + "/" + session.rgb[f].second, cv::IMREAD_COLOR);
		if (bgr.empty())
			continue;
		++processed;
		const auto found = session.words.find(session.rgb[f].first);
		const std::vector<bench::WordTruth> none, &truth = found == session.words.end() ? none : found->second;
		cv::Mat gray;
		cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);

#ifdef WAYWORD_BENCH_RECTIFY
		/* The depth frame is read before the clock starts, as the pipeline has it in memory. */
		textspot::WallRectifier *wall = walls.at(f);
		auto start = std::chrono::steady_clock::now();
		if (wall)
			spotter.spot(gray, wall);
		else
			spotter.spot(gray);
#else
		auto start = std::chrono::steady_clock::now();
		spotter.spot(gray);
#endif
		ours.ms.push_back(millisecondsSince(start));
		std::vector<Word> words;
		for (const Detection &d : spotter.detections())
			words.push_back({d.word, bench::quadBounds(d.quad)});
		ours.score(words, truth, lexicon);

		/* OpenCV's text-detection sample: NM channels and their inverses, NM1 then NM2 on each, grouped. */
		start = std::chrono::steady_clock::now();
		std::vector<cv::Mat> channels;
		cv::text::computeNMChannels(bgr, channels);
		const std::size_t base = channels.size();
		for (std::size_t c = 0; c + 1 < base; ++c) /* the gradient channel is not inverted */
			channels.push_back(255 - channels[c]);
		std::vector<std::vector<cv::text::ERStat>> regions(channels.size());
		for (std::size_t c = 0; c < channels.size(); ++c) {
			nm1->run(channels[c], regions[c]);
			nm2->run(channels[c], regions[c]);
		}
		std::vector<std::vector<cv::Vec2i>> groupMembers;
		std::vector<cv::Rect> rects;
		/*
		 * Exhaustive horizontal grouping, as OpenCV's textdetection sample: the
		 * arbitrary-orientation grouping (with trained_classifier_erGrouping.xml) needs
		 * the NFA code OpenCV removed for its licence (opencv_contrib issue 2235).
		 */
		cv::text::erGrouping(bgr, channels, regions, groupMembers, rects, cv::text::ERGROUPING_ORIENTATION_HORIZ);
		erDetect.ms.push_back(millisecondsSince(start));
		groups += static_cast<int>(rects.size());
		words.clear();
		for (const cv::Rect &r : rects) {
			const Decoded d = (*boxReader)->decode(gray(r & cv::Rect(0, 0, gray.cols, gray.rows)));
			if (d.word >= 0)
				words.push_back({d.word, {static_cast<float>(r.x), static_cast<float>(r.y), static_cast<float>(r.width),
							  static_cast<float>(r.height)}});
		}
		er.ms.push_back(millisecondsSince(start));
		er.score(words, truth, lexicon);

		start = std::chrono::steady_clock::now();
		page.SetImage(gray.data, gray.cols, gray.rows, 1, static_cast<int>(gray.step));
		words.clear();
		if (page.Recognize(nullptr) == 0) {
			std::unique_ptr<tesseract::ResultIterator> it(page.GetIterator());
			if (it)
				do {
					std::unique_ptr<char[]> text(it->GetUTF8Text(tesseract::RIL_WORD));
					if (!text)
						continue;
					std::string reading;
					for (const char *c = text.get(); *c; ++c)
						if (std::isalnum(static_cast<unsigned char>(*c)))
							reading.push_back(static_cast<char>(std::toupper(static_cast<unsigned char>(*c))));
					int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
					const int w = reading.empty() ? -1 : snap(reading, lexicon);
					if (w >= 0 && it->BoundingBox(tesseract::RIL_WORD, &x0, &y0, &x1, &y1))
						words.push_back({w, {static_cast<float>(x0), static_cast<float>(y0), static_cast<float>(x1 - x0),
								     static_cast<float>(y1 - y0)}});
				} while (it->Next(tesseract::RIL_WORD));
		}
		whole.ms.push_back(millisecondsSince(start));
		whole.score(words, truth, lexicon);
		std::fprintf(stderr, "\rpeers: frame %d of %d", processed, frames);
	}
	std::fprintf(stderr, "\n");
	std::printf("%d frames of %s (every %d), %.1f ER groups per frame\n", processed, dir.c_str(), every,
		    processed ? static_cast<double>(groups) / processed : 0.0);
	std::printf("| system | median ms per frame | x ours | precision | recall (words >= 24 px) |\n|---|---|---|---|---|\n");
	const double oursMedian = bench::median(ours.ms);
	for (const Tally *t : {&ours, &er, &erDetect, &whole}) {
		const double m = bench::median(t->ms);
		if (t == &erDetect) {
			std::printf("| %s | %.1f | %.0f | | |\n", t->name, m, oursMedian > 0 ? m / oursMedian : 0.0);
			continue;
		}
		std::printf("| %s | %.1f | %.1f | %d / %d = %.2f | %d / %d = %.2f |\n", t->name, m, oursMedian > 0 ? m / oursMedian : 0.0,
			    t->right, t->detections, t->detections ? static_cast<double>(t->right) / t->detections : 0.0, t->found, t->truths,
			    t->truths ? static_cast<double>(t->found) / t->truths : 0.0);
	}
	return 0;
}
