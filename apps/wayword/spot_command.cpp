// wayword spot / wayword decode: the text spotter on a replay, on images, or the
// decoder alone on word crops.

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numeric>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "command_line.h"
#include "commands.h"
#include "result_format.h"
#include "run_labels.h"
#include "wayword/hal/replay_dataset.h"
#ifdef WAYWORD_HAVE_PIPELINE
#include "wayword/pipeline/replay_rectifier.h"
#endif
#include "wayword/textspot/placement_check.h"
#include "wayword/textspot/text_spotter.h"

namespace wayword::app {

namespace {

const std::vector<OptionSpec> kSpotOptions = {
	{"lexicon", "FILE", "the task lexicon (default: REPLAY_DIR/lexicon.txt)"},
	{"out", "DIR", "replay mode: write detections.txt and stats.json here"},
	{"frames", "N", "replay mode: spot at most N frames (default: all)"},
	{"every", "K", "replay mode: spot every K-th frame (default 1)"},
	{"learn", "LIST", "add decoder models from labelled crops: lines 'CROP WORD', paths relative to LIST"},
	{"decoder", "NAME", "junction (default) or tesseract (the paper's comparison; where libtesseract is)"},
	{"models", "FILE", "add junction-decoder models from a file `wayword train` wrote"},
	{"no-rectify", nullptr, "replay mode: decode windows as they are, not rectified onto their wall (depth)"},
	{"proposals", "SOURCE", "junctions (default: junction windows, Algorithm 1), regions (extremal regions on the walls the depth shows, Algorithm 2) or both"},
	{"assume-walls", "LIST", "replay mode: degrees, e.g. 0 or 0,60,-60: walls assumed where the depth shows none under a window (default: 0, head-on; none: no wall)"},
	{"debug-dir", "DIR", "write each frame with junctions, letter regions, proposals and decoded words drawn on it"},
	{"help", nullptr, "show this help"},
};

const std::vector<OptionSpec> kDecodeOptions = {
	{"lexicon", "FILE", "the task lexicon (required)"},
	{"decoder", "NAME", "junction (default) or tesseract (the paper's comparison; where libtesseract is)"},
	{"learn", "LIST", "add models from labelled crops: lines 'CROP WORD', paths relative to LIST"},
	{"models", "FILE", "add junction-decoder models (and counter-examples) from a file `wayword train` wrote"},
	{"help", nullptr, "show this help"},
};

Status learnList(textspot::JunctionDecoder &decoder, const std::string &list)
{
	std::ifstream in(list);
	if (!in)
		return makeError(StatusCode::kNotFound, list, ": cannot open the list of labelled crops");
	const std::filesystem::path base = std::filesystem::path(list).parent_path();
	int number = 0, learned = 0;
	for (std::string line; std::getline(in, line);) {
		++number;
		if (line.empty() || line[0] == '#')
			continue;
		std::istringstream fields(line);
		std::string crop, word;
		if (!(fields >> crop >> word))
			return makeError(StatusCode::kParseError, list, ":", number, ": expected 'CROP WORD'");
		const auto &lexicon = decoder.lexicon();
		const auto it = std::find(lexicon.begin(), lexicon.end(), word);
		if (it == lexicon.end())
			return makeError(StatusCode::kParseError, list, ":", number, ": '", word, "' is not in the lexicon");
		const cv::Mat image = cv::imread((base / crop).string(), cv::IMREAD_GRAYSCALE);
		if (image.empty())
			return makeError(StatusCode::kIoError, list, ":", number, ": cannot read ", (base / crop).string());
		WAYWORD_RETURN_IF_ERROR(decoder.learn(image, static_cast<int>(it - lexicon.begin())));
		++learned;
	}
	std::fprintf(stderr, "learned %d labelled crops from %s\n", learned, list.c_str());
	return Status::ok();
}

void drawDebug(const cv::Mat &gray, const textspot::TextSpotter &spotter, const std::string &path)
{
	cv::Mat out;
	cv::cvtColor(gray, out, cv::COLOR_GRAY2BGR);
	for (const textspot::Junction &j : spotter.junctions().junctions())
		cv::circle(out, cv::Point(static_cast<int>(j.x), static_cast<int>(j.y)), 2,
			   j.code.pointsDownOnly() ? cv::Scalar(0, 0, 255) : j.code.pointsUpOnly() ? cv::Scalar(255, 0, 0) : cv::Scalar(0, 160, 0),
			   cv::FILLED);
#ifdef WAYWORD_HAVE_RECTIFIER
	/* Letter-shaped extremal regions on the walls: magenta dark, cyan light. */
	if (const textspot::RegionProposer *regions = spotter.regions())
		for (const textspot::ExtremalRegion &r : regions->letters())
			cv::rectangle(out, cv::Rect(r.x0, r.y0, r.width(), r.height()), r.bright ? cv::Scalar(255, 255, 0) : cv::Scalar(255, 0, 255), 1);
#endif
	/* Proposals: junction windows orange, fused regions blue. */
	for (const textspot::Proposal &p : spotter.windows())
		cv::rectangle(out, cv::Rect(static_cast<int>(p.x), static_cast<int>(p.y), static_cast<int>(p.width), static_cast<int>(p.height)),
			      p.word >= 0 ? cv::Scalar(0, 200, 255) : cv::Scalar(255, 120, 0), 1);
	for (const textspot::Detection &d : spotter.detections()) {
		const cv::Rect box(static_cast<int>(d.quad[0]), static_cast<int>(d.quad[1]), static_cast<int>(d.quad[2] - d.quad[0]),
				   static_cast<int>(d.quad[7] - d.quad[1]));
		cv::rectangle(out, box, cv::Scalar(0, 255, 0), 2);
		cv::putText(out, spotter.lexicon()[static_cast<std::size_t>(d.word)], cv::Point(box.x, box.y - 4), cv::FONT_HERSHEY_SIMPLEX,
			    0.6, cv::Scalar(0, 255, 0), 2);
	}
	cv::imwrite(path, out);
}

} /* namespace */

int spotCommand(const std::vector<std::string> &args)
{
	static const char *kUsage = "REPLAY_DIR --out DIR [--lexicon FILE]  |  --lexicon FILE IMAGE...";
	static const char *kDescription =
		"Spots the words of a task lexicon: word proposals from junction windows (the first paper's\n"
		"Algorithm 1) or from extremal regions on the walls the depth frames show (Algorithm 2,\n"
		"--proposals regions), then the junction decoder. On a replay directory\n"
		"it writes detections.txt ('t TEXT score u0 v0 .. u3 v3') and stats.json; on images it\n"
		"prints one line per accepted word: 'IMAGE TEXT score u0 v0 u1 v1 u2 v2 u3 v3'.";
	int exitCode = 0;
	const std::optional<CommandLine> line = parseCommand({"spot", kUsage, kDescription, kSpotOptions}, args, exitCode);
	if (!line)
		return exitCode;
	if (line->positional().empty()) {
		std::fprintf(stderr, "wayword spot: expected a REPLAY_DIR or IMAGE files (see --help)\n");
		return 2;
	}
	const std::string first = line->positional()[0];
	const bool replay = std::filesystem::is_directory(first);
	if (replay && (!line->value("out") || line->positional().size() != 1)) {
		std::fprintf(stderr, "wayword spot: a replay needs --out DIR and no other argument\n");
		return 2;
	}
	std::string lexiconPath = line->value("lexicon").value_or(replay ? first + "/lexicon.txt" : "");
	if (lexiconPath.empty()) {
		std::fprintf(stderr, "wayword spot: images need --lexicon FILE\n");
		return 2;
	}
	Expected<std::vector<std::string>> lexicon = textspot::readLexicon(lexiconPath);
	if (!lexicon) {
		std::fprintf(stderr, "wayword spot: %s\n", lexicon.status().toString().c_str());
		return 1;
	}
	/* Images: buffers sized for the largest one (a replay keeps the 1280x720 default). */
	textspot::SpotterConfig config;
	const std::string source = line->value("proposals").value_or("junctions");
	if (!textspot::parseProposalSource(source, config.source)) {
		std::fprintf(stderr, "wayword spot: --proposals '%s' is not junctions, regions or both\n", source.c_str());
		return 2;
	}
	/* Walls are assumed by the replay's rectifier (gravity from its VIO): images have none, so the option would do nothing there. */
	if (line->has("assume-walls") && !replay) {
		std::fprintf(stderr, "wayword spot: --assume-walls needs a replay directory (images have no VIO gravity)\n");
		return 2;
	}
#ifdef WAYWORD_HAVE_PIPELINE
	textspot::RectifierConfig wallConfig;
	if (Status parsed = textspot::parseAssumedWalls(line->value("assume-walls").value_or("0"), wallConfig.assumed_walls); !parsed) {
		std::fprintf(stderr, "wayword spot: --assume-walls: %s\n", parsed.message().c_str());
		return 2;
	}
#else
	if (line->has("assume-walls")) {
		std::fprintf(stderr, "wayword spot: --assume-walls: this build has no wall rectifier (the pipeline library)\n");
		return 2;
	}
#endif
	if (!replay)
		for (const std::string &path : line->positional()) {
			const cv::Mat image = cv::imread(path, cv::IMREAD_GRAYSCALE);
			if (image.empty()) {
				std::fprintf(stderr, "wayword spot: %s: cannot read the image\n", path.c_str());
				return 1;
			}
			config.junctions.max_width = std::max(config.junctions.max_width, image.cols);
			config.junctions.max_height = std::max(config.junctions.max_height, image.rows);
		}
	textspot::TextSpotter spotter(*lexicon, config);
	if (const auto decoder = line->value("decoder"); decoder && *decoder != "junction") {
#ifdef WAYWORD_HAVE_TESSERACT
		Status loaded = *decoder == "tesseract" ? spotter.useTesseract()
							: makeError(StatusCode::kInvalidArgument, "--decoder '", *decoder, "' is not junction or tesseract");
		if (!loaded) {
			std::fprintf(stderr, "wayword spot: %s\n", loaded.toString().c_str());
			return loaded.code() == StatusCode::kInvalidArgument ? 2 : 1;
		}
#else
		std::fprintf(stderr, "wayword spot: --decoder '%s': this build has the junction decoder only\n", decoder->c_str());
		return 2;
#endif
	}
	if (const auto list = line->value("learn")) {
		Status learned = learnList(spotter.decoder(), *list);
		if (!learned) {
			std::fprintf(stderr, "wayword spot: %s\n", learned.toString().c_str());
			return 1;
		}
	}
	if (const auto models = line->value("models")) {
		Status loaded = spotter.decoder().loadModels(*models);
		if (!loaded) {
			std::fprintf(stderr, "wayword spot: %s\n", loaded.toString().c_str());
			return 1;
		}
	}
	const std::optional<std::string> debug = line->value("debug-dir");
	if (debug)
		std::filesystem::create_directories(*debug);

	if (!replay) {
		for (const std::string &path : line->positional()) {
			const cv::Mat gray = cv::imread(path, cv::IMREAD_GRAYSCALE);
			if (gray.empty() || !spotter.spot(gray)) {
				std::fprintf(stderr, "wayword spot: %s: cannot read the image\n", path.c_str());
				return 1;
			}
			for (const textspot::Detection &d : spotter.detections()) {
				std::printf("%s %s\n", path.c_str(), detectionFields((*lexicon)[static_cast<std::size_t>(d.word)], d.score, d.quad).c_str());
			}
			if (debug)
				drawDebug(gray, spotter, *debug + "/" + std::filesystem::path(path).stem().string() + ".png");
		}
		return 0;
	}

	Expected<hal::ReplayDataset> dataset = hal::ReplayDataset::open(first);
	if (!dataset) {
		std::fprintf(stderr, "wayword spot: %s\n", dataset.status().toString().c_str());
		return 1;
	}
	const std::string out = *line->value("out");
	std::filesystem::create_directories(out);
	std::ofstream detections(out + "/detections.txt");
	detections << "# words accepted by the junction spotter\n# timestamp TEXT score u0 v0 u1 v1 u2 v2 u3 v3\n";
	const Expected<double> everyValue = line->number("every", 1), limitValue = line->number("frames", 1e12);
	if (!everyValue || !limitValue || *everyValue < 1 || *limitValue < 1) {
		std::fprintf(stderr, "wayword spot: --every and --frames take positive whole numbers\n");
		return 2;
	}
	const long every = static_cast<long>(*everyValue);
	const long limit = static_cast<long>(*limitValue);
	long frames = 0, accepted = 0, proposals = 0;
	const auto &rgb = dataset->rgb();
#ifdef WAYWORD_HAVE_PIPELINE
	pipeline::ReplayRectifier walls(*dataset, !line->has("no-rectify"), wallConfig);
#endif
	for (std::size_t i = 0; i < rgb.size() && frames < limit; i += static_cast<std::size_t>(every)) {
		const std::string path = first + "/" + rgb[i].path;
		const cv::Mat gray = cv::imread(path, cv::IMREAD_GRAYSCALE);
#ifdef WAYWORD_HAVE_PIPELINE
		const bool spotted = !gray.empty() && spotter.spot(gray, walls.at(rgb[i].timestamp));
#else
		const bool spotted = !gray.empty() && spotter.spot(gray);
#endif
		if (!spotted) {
			std::fprintf(stderr, "\nwayword spot: %s: cannot read, or larger than 1280x720\n", path.c_str());
			return 1;
		}
		++frames;
		proposals += static_cast<long>(spotter.windows().size());
		for (const textspot::Detection &d : spotter.detections()) {
			++accepted;
			detections << hal::formatTimestamp(rgb[i].timestamp) << ' '
				   << detectionFields((*lexicon)[static_cast<std::size_t>(d.word)], d.score, d.quad) << '\n';
		}
		if (debug)
			drawDebug(gray, spotter, *debug + "/" + hal::formatTimestamp(rgb[i].timestamp) + ".png");
		if (frames % 20 == 0)
			std::fprintf(stderr, "\rspot: frame %ld of %zu, %ld words accepted", frames, (rgb.size() + static_cast<std::size_t>(every) - 1) / static_cast<std::size_t>(every), accepted);
	}
	std::fprintf(stderr, "\rspot: %ld frames, %ld words accepted, %.1f proposals per frame\n", frames, accepted,
		     frames ? static_cast<double>(proposals) / static_cast<double>(frames) : 0.0);
	std::FILE *stats = std::fopen((out + "/stats.json").c_str(), "w");
	if (!stats || !detections) {
		std::fprintf(stderr, "wayword spot: cannot write into %s\n", out.c_str());
		return 1;
	}
	std::fprintf(stats, "{\n  \"proposals\": \"%s\",\n  \"frames\": %ld,\n  \"detections\": %ld,\n  \"proposals_per_frame\": %.2f,\n  \"dropped_detections\": %llu,\n",
		     source.c_str(), frames, accepted, frames ? static_cast<double>(proposals) / static_cast<double>(frames) : 0.0,
		     static_cast<unsigned long long>(spotter.dropped()));
	std::fprintf(stats, "  \"words_cut_by_frame\": %llu,\n  \"words_inside_longer\": %llu,\n", static_cast<unsigned long long>(spotter.cutByFrame()),
		     static_cast<unsigned long long>(spotter.insideLonger()));
	std::fprintf(stats, "  \"words_occluded\": %llu,\n  \"readings_refused_letter_count\": %llu,\n", static_cast<unsigned long long>(spotter.occluded()),
		     static_cast<unsigned long long>(spotter.decoder().refusedByLetterCount()));
	std::fprintf(stats, "  \"readings_refused_counter_example\": %llu,\n", static_cast<unsigned long long>(spotter.decoder().refusedByCounterExample()));
	std::fprintf(stats, "  \"stages\": {\n");
	writeStageTiming(stats, spotter.junctionTimer(), ",");
	writeStageTiming(stats, spotter.proposalTimer(), ",");
	writeStageTiming(stats, spotter.regionTimer(), ",");
	writeStageTiming(stats, spotter.decodeTimer(), "");
	std::fprintf(stats, "  },\n  \"peak_rss_kib\": %ld\n}\n", peakResidentKiB());
	std::fclose(stats);
	return 0;
}

int decodeCommand(const std::vector<std::string> &args)
{
	static const char *kUsage = "--lexicon FILE [--decoder junction|tesseract] [--learn LIST] [--models FILE] CROP...";
	static const char *kDescription =
		"Reads word crops with the junction decoder: prints 'CROP WORD score' per crop, '-' for a\n"
		"crop it rejects. Models are rendered from the lexicon in TrueType faces at start-up;\n"
		"--learn adds models from labelled crops, --models those `wayword train` learned.";
	int exitCode = 0;
	const std::optional<CommandLine> line = parseCommand({"decode", kUsage, kDescription, kDecodeOptions}, args, exitCode);
	if (!line)
		return exitCode;
	const std::optional<std::string> lexiconPath = line->value("lexicon");
	if (!lexiconPath || line->positional().empty()) {
		std::fprintf(stderr, "wayword decode: expected --lexicon FILE and at least one CROP\n");
		return 2;
	}
	const std::string decoderName = line->value("decoder").value_or("junction");
	if (decoderName != "junction" && decoderName != "tesseract") {
		std::fprintf(stderr, "wayword decode: --decoder '%s' is not junction or tesseract\n", decoderName.c_str());
		return 2;
	}
#ifndef WAYWORD_HAVE_TESSERACT
	if (decoderName == "tesseract") {
		std::fprintf(stderr, "wayword decode: --decoder tesseract: this build has the junction decoder only\n");
		return 2;
	}
#endif
	Expected<std::vector<std::string>> lexicon = textspot::readLexicon(*lexiconPath);
	if (!lexicon) {
		std::fprintf(stderr, "wayword decode: %s\n", lexicon.status().toString().c_str());
		return 1;
	}
	textspot::JunctionDecoder decoder(*lexicon);
	if (const auto list = line->value("learn")) {
		Status learned = learnList(decoder, *list);
		if (!learned) {
			std::fprintf(stderr, "wayword decode: %s\n", learned.toString().c_str());
			return 1;
		}
	}
	if (const auto models = line->value("models")) {
		Status loaded = decoder.loadModels(*models);
		if (!loaded) {
			std::fprintf(stderr, "wayword decode: %s\n", loaded.toString().c_str());
			return 1;
		}
	}
#ifdef WAYWORD_HAVE_TESSERACT
	std::unique_ptr<textspot::TesseractDecoder> tesseract;
	if (decoderName == "tesseract") {
		Expected<std::unique_ptr<textspot::TesseractDecoder>> created = textspot::TesseractDecoder::create(*lexicon);
		if (!created) {
			std::fprintf(stderr, "wayword decode: %s\n", created.status().toString().c_str());
			return 1;
		}
		tesseract = std::move(*created);
	}
#endif
	int failures = 0;
	for (const std::string &path : line->positional()) {
		const cv::Mat crop = cv::imread(path, cv::IMREAD_GRAYSCALE);
		if (crop.empty()) {
			std::fprintf(stderr, "wayword decode: %s: cannot read the image\n", path.c_str());
			++failures;
			continue;
		}
#ifdef WAYWORD_HAVE_TESSERACT
		const textspot::Decoded d = tesseract ? tesseract->decode(crop) : decoder.decode(crop);
#else
		const textspot::Decoded d = decoder.decode(crop);
#endif
		std::printf("%s %s %.3f\n", path.c_str(), d.word >= 0 ? (*lexicon)[static_cast<std::size_t>(d.word)].c_str() : "-",
			    static_cast<double>(d.score));
	}
	return failures ? 1 : 0;
}

} /* namespace wayword::app */

namespace wayword::app {

namespace {

const std::vector<OptionSpec> kTrainOptions = {
	{"out", "FILE", "write the decoder models here (required; load them with --models or spotter.models)"},
	{"every", "K", "train on every K-th frame (default 2)"},
	{"frames", "N", "at most N frames of each session (default: all)"},
	{"per-word", "N", "models (and counter-examples) learned per lexicon word from each session at most (default 48)"},
	{"no-rendered", nullptr, "leave out the models rendered from TrueType faces"},
	{"no-rectify", nullptr, "learn the windows as they are, not rectified onto their wall (for spotter.rectify 0)"},
	{"no-counter-examples", nullptr, "skip the second pass, which learns the walk's false readings as counter-examples"},
	{"labels", "RUN_DIRS", "comma-separated `wayword run` output directories, one per session in order: the readings their map kept are the labels, instead of words.txt (a site without ground truth)"},
	{"min-readings", "N", "with --labels: readings of landmarks read fewer times are not labels (default 3; two readings may be a misread plate)"},
	{"help", nullptr, "show this help"},
};

#ifdef WAYWORD_HAVE_PIPELINE
/* Where the decoder placed a word on the last rectified crop, in the image (as the spotter's detections are). */
std::array<double, 8> placedInImage(const textspot::WallRectifier &wall, const cv::Mat &crop, float from, float to)
{
	const std::array<float, 8> quad = wall.textQuadInImage(crop, from, to);
	std::array<double, 8> placed{};
	std::copy(quad.begin(), quad.end(), placed.begin());
	return placed;
}
#endif

/* A proposal window's overlap with a true word's quad (IoU of their boxes). */
float overlap(const textspot::Proposal &p, const std::array<double, 8> &q)
{
	const double x0 = p.x, y0 = p.y, x1 = x0 + static_cast<double>(p.width), y1 = y0 + static_cast<double>(p.height);
	return static_cast<float>(textspot::boxOverlap({x0, y0, x1, y0, x1, y1, x0, y1}, q));
}

} /* namespace */

int trainCommand(const std::vector<std::string> &args)
{
	static const char *kUsage = "SESSION_DIR... --out MODELS [--every K] [--frames N] [--per-word N] [--no-counter-examples] [--labels RUN_DIR,...]";
	static const char *kDescription =
		"Learns junction-decoder models from a session with ground truth (words.txt), e.g. a\n"
		"simulated walk: every word window the spotter proposes over a true word (overlap at\n"
		"least a half) becomes a model of that word, so the decoder knows words as its own\n"
		"proposals cut them, loose edges, blur and perspective included, where the word\n"
		"was placed over the whole true word. A second pass reads the walk again with those\n"
		"models: what they read where the true words hold no such word (a sign not in the\n"
		"lexicon, a word the frame cuts) is learned as a counter-example of the word read.\n"
		"Several sessions (walks with the same lexicon) are learned from in turn, and all\n"
		"their models read each in the second pass. Train on other sessions than the ones\n"
		"you evaluate on.\n"
		"\n"
		"A site without ground truth: run the pipeline on its walk first (`wayword run\n"
		"SESSION --out RUN`), then `wayword train SESSION --labels RUN`: the readings the\n"
		"map kept (placed on a landmark read at least --min-readings times) stand for\n"
		"words.txt, and the second pass learns as counter-examples only readings of words\n"
		"the map holds no landmark of.";
	int exitCode = 0;
	const std::optional<CommandLine> line = parseCommand({"train", kUsage, kDescription, kTrainOptions}, args, exitCode);
	if (!line)
		return exitCode;
	const Expected<double> every = line->number("every", 2), limit = line->number("frames", 1e12), perWord = line->number("per-word", 48),
			       minReadings = line->number("min-readings", 3);
	if (line->positional().empty() || !line->value("out") || !every || !limit || !perWord || !minReadings || *every < 1 || *limit < 1 ||
	    *perWord < 1 || *minReadings < 1) {
		std::fprintf(stderr, "wayword train: expected SESSION_DIR... --out MODELS and positive numbers (see --help)\n");
		return 2;
	}
	std::vector<hal::ReplayDataset> sessions;
	sessions.reserve(line->positional().size()); /* the rectifiers below hold references into it */
	for (const std::string &directory : line->positional()) {
		Expected<hal::ReplayDataset> dataset = hal::ReplayDataset::open(directory);
		if (!dataset) {
			std::fprintf(stderr, "wayword train: %s\n", dataset.status().toString().c_str());
			return 1;
		}
		if (!dataset->hasLexicon() || (!dataset->hasWords() && !line->has("labels"))) {
			std::fprintf(stderr, "wayword train: %s has no %s: nothing to learn from%s\n", dataset->directory().c_str(),
				     dataset->hasLexicon() ? "words.txt" : "lexicon.txt", dataset->hasLexicon() ? " (--labels takes a run's map instead)" : "");
			return 1;
		}
		if (!sessions.empty() && dataset->lexicon() != sessions.front().lexicon()) {
			std::fprintf(stderr, "wayword train: %s: its lexicon differs from %s's (models are learned for one lexicon)\n",
				     dataset->directory().c_str(), sessions.front().directory().c_str());
			return 1;
		}
		sessions.push_back(std::move(*dataset));
	}
	/* The labels: each session's words.txt, or the readings a run of it mapped. */
	std::vector<RunLabels> runLabels;
	if (const std::optional<std::string> runs = line->value("labels")) {
		std::vector<std::string> dirs;
		for (std::size_t start = 0; start <= runs->size();) {
			const std::size_t comma = std::min(runs->find(',', start), runs->size());
			dirs.push_back(runs->substr(start, comma - start));
			start = comma + 1;
		}
		if (dirs.size() != sessions.size()) {
			std::fprintf(stderr, "wayword train: --labels names %zu run directories for %zu sessions (one each, in order)\n", dirs.size(), sessions.size());
			return 2;
		}
		for (std::size_t k = 0; k < dirs.size(); ++k) {
			Expected<RunLabels> read = readRunLabels(dirs[k], static_cast<int>(*minReadings));
			if (!read) {
				std::fprintf(stderr, "wayword train: --labels: %s\n", read.status().toString().c_str());
				return 1;
			}
			std::printf("train: labels for %s from %s: %zu of its %llu readings, on %zu signs (%llu not kept by the map, %llu of landmarks read fewer than %d times)\n",
				    sessions[k].directory().c_str(), dirs[k].c_str(), read->words.size(), static_cast<unsigned long long>(read->readings),
				    read->map_texts.size(), static_cast<unsigned long long>(read->without_landmark), static_cast<unsigned long long>(read->weak_landmark),
				    static_cast<int>(*minReadings));
			/* A run of another session labels none of this one's frames: say so rather than learn nothing. */
			const auto &rgb = sessions[k].rgb();
			const bool anyFrame = std::any_of(read->words.begin(), read->words.end(), [&](const hal::WordTruth &w) {
				const auto at = std::lower_bound(rgb.begin(), rgb.end(), w.timestamp, [](const hal::ImageEntry &e, Timestamp t) { return e.timestamp < t; });
				return at != rgb.end() && at->timestamp == w.timestamp;
			});
			if (!read->words.empty() && !anyFrame) {
				std::fprintf(stderr, "wayword train: --labels: no reading of %s is at a frame of %s (a run of another session?)\n", dirs[k].c_str(),
					     sessions[k].directory().c_str());
				return 1;
			}
			runLabels.push_back(std::move(*read));
		}
	}
	const auto truthOf = [&](std::size_t k) -> const std::vector<hal::WordTruth> & { return runLabels.empty() ? sessions[k].words() : runLabels[k].words; };
	const std::vector<std::string> &lexicon = sessions.front().lexicon();
	textspot::TextSpotter spotter(lexicon);
	textspot::DecoderConfig config;
	config.max_models_per_word = 1 << 20;
	/*
	 * The second pass mines false readings a little below the pipeline's acceptance
	 * (0.88, and 0.95 up to four letters), so that readings just under it are
	 * counter-examples too. Learning ignores these thresholds.
	 */
	config.accept_score = 0.86f;
	config.short_word_score = 0.94f;
	config.short_word_letters = 4;
	textspot::JunctionDecoder trained(lexicon, config);
	if (line->has("no-rendered"))
		trained.clearModels();
	std::vector<int> learned(lexicon.size(), 0);
	long frames = 0, refused = 0, counterExamples = 0;
	const long maxFrames = static_cast<long>(*limit);
	const int cap = static_cast<int>(*perWord);
	const std::size_t step = static_cast<std::size_t>(*every);
#ifdef WAYWORD_HAVE_PIPELINE
	/*
	 * Windows are learned as the pipeline decodes them: rectified onto their wall from
	 * the depth frame, or onto the head-on wall the pipeline assumes where it shows none.
	 */
	textspot::RectifierConfig wallConfig;
	wallConfig.assumed_walls = {0.0f};
#endif
	/* First pass, session by session: each window over a true word becomes a model of it (at most `cap` a word and session). */
	for (std::size_t k = 0; k < sessions.size(); ++k) {
		const hal::ReplayDataset &dataset = sessions[k];
		const std::vector<hal::WordTruth> &words = truthOf(k);
		const auto &rgb = dataset.rgb();
		std::vector<int> here(lexicon.size(), 0);
		std::size_t nextWord = 0;
		long sessionFrames = 0;
#ifdef WAYWORD_HAVE_PIPELINE
		pipeline::ReplayRectifier walls(dataset, !line->has("no-rectify"), wallConfig);
#endif
		for (std::size_t i = 0; i < rgb.size() && sessionFrames < maxFrames; i += step) {
			const cv::Mat gray = cv::imread(dataset.imagePath(rgb[i]), cv::IMREAD_GRAYSCALE);
#ifdef WAYWORD_HAVE_PIPELINE
			textspot::WallRectifier *wall = walls.at(rgb[i].timestamp);
			if (gray.empty() || !spotter.spot(gray, wall)) {
#else
			if (gray.empty() || !spotter.spot(gray)) {
#endif
				std::fprintf(stderr, "\nwayword train: %s: cannot read, or larger than 1280x720\n", dataset.imagePath(rgb[i]).c_str());
				return 1;
			}
			++frames, ++sessionFrames;
			while (nextWord < words.size() && words[nextWord].timestamp < rgb[i].timestamp)
				++nextWord;
			for (std::size_t w = nextWord; w < words.size() && words[w].timestamp == rgb[i].timestamp; ++w) {
				const auto it = std::find(lexicon.begin(), lexicon.end(), words[w].text);
				if (it == lexicon.end())
					continue;
				const std::size_t index = static_cast<std::size_t>(it - lexicon.begin());
				for (const textspot::Proposal &p : spotter.proposer().proposals()) {
					if (here[index] >= cap || overlap(p, words[w].quad) < 0.5f)
						continue;
					bool rectified = false;
#ifdef WAYWORD_HAVE_PIPELINE
					cv::Mat crop = spotter.cropFor(gray, p, wall, rectified);
					if (!rectified && wall && wall->assumedWalls() > 0)
						rectified = wall->rectifyAssumed(gray, p, 0, crop);
					/* Only where the word was placed over the whole true word: a model of part of it reads parts. */
					const auto coversTrueWord = [&](float from, float to) {
						return textspot::placementCoversWord(placedInImage(*wall, crop, from, to), words[w].quad);
					};
					const std::function<bool(float, float)> keep = rectified ? std::function<bool(float, float)>(coversTrueWord) : nullptr;
#else
					const cv::Mat crop = gray(cv::Rect(static_cast<int>(p.x), static_cast<int>(p.y), static_cast<int>(p.width), static_cast<int>(p.height)) &
								  cv::Rect(0, 0, gray.cols, gray.rows));
					const std::function<bool(float, float)> keep;
#endif
					const Status learnt = trained.learn(crop, static_cast<int>(index), rectified, keep);
					here[index] += learnt.isOk();
					learned[index] += learnt.isOk();
					refused += learnt.code() == StatusCode::kFailedPrecondition;
				}
			}
			if (sessionFrames % 20 == 0)
				std::fprintf(stderr, "\rtrain: %s, frame %ld, %d models learned   ", dataset.directory().c_str(), sessionFrames,
					     std::accumulate(learned.begin(), learned.end(), 0));
		}
	}
#ifdef WAYWORD_HAVE_PIPELINE
	/*
	 * Second pass, with all the models just learned: every searched window the decoder
	 * now accepts where the true words hold no such word (a sign not in the lexicon, a
	 * word the frame or a nearer surface cuts) becomes a counter-example of the word it
	 * read. Learned models lift those readings as much as the true ones.
	 */
	const bool mine = !line->has("no-counter-examples") && !line->has("no-rectify");
	for (std::size_t k = 0; k < sessions.size() && mine; ++k) {
		const hal::ReplayDataset &dataset = sessions[k];
		const std::vector<hal::WordTruth> &words = truthOf(k);
		/* With a run's labels only a word the map holds no landmark of is known to be false where read. */
		const std::vector<std::string> *mapped = runLabels.empty() ? nullptr : &runLabels[k].map_texts;
		const auto &rgb = dataset.rgb();
		pipeline::ReplayRectifier walls(dataset, true, wallConfig);
		std::vector<int> here(lexicon.size(), 0);
		std::size_t nextWord = 0;
		long sessionFrames = 0;
		for (std::size_t i = 0; i < rgb.size() && sessionFrames < maxFrames; i += step) {
			const cv::Mat gray = cv::imread(dataset.imagePath(rgb[i]), cv::IMREAD_GRAYSCALE);
			textspot::WallRectifier *wall = walls.at(rgb[i].timestamp);
			if (gray.empty() || !wall || !spotter.spot(gray, wall))
				continue;
			++sessionFrames;
			while (nextWord < words.size() && words[nextWord].timestamp < rgb[i].timestamp)
				++nextWord;
			for (const textspot::Proposal &p : spotter.proposer().proposals()) {
				bool rectified = false;
				cv::Mat crop = spotter.cropFor(gray, p, wall, rectified);
				if (!rectified && wall->assumedWalls() > 0)
					rectified = wall->rectifyAssumed(gray, p, 0, crop);
				if (!rectified)
					continue;
				const textspot::Decoded d = trained.decode(crop, true);
				if (d.word < 0 || here[static_cast<std::size_t>(d.word)] >= cap)
					continue;
				const std::array<double, 8> placed = placedInImage(*wall, crop, d.from, d.to);
				bool there = mapped && std::find(mapped->begin(), mapped->end(), lexicon[static_cast<std::size_t>(d.word)]) != mapped->end();
				for (std::size_t w = nextWord; w < words.size() && words[w].timestamp == rgb[i].timestamp && !there; ++w)
					there = words[w].text == lexicon[static_cast<std::size_t>(d.word)] && textspot::boxOverlap(placed, words[w].quad) >= 0.3;
				if (!there && trained.learnCounterExample(crop, d.word)) {
					++here[static_cast<std::size_t>(d.word)];
					++counterExamples;
				}
			}
			if (sessionFrames % 20 == 0)
				std::fprintf(stderr, "\rtrain: %s, counter-examples, frame %ld, %ld learned   ", dataset.directory().c_str(), sessionFrames,
					     counterExamples);
		}
	}
#endif
	Status saved = trained.saveModels(*line->value("out"), true); /* the rendered ones every decoder renders itself */
	if (!saved) {
		std::fprintf(stderr, "\nwayword train: %s\n", saved.toString().c_str());
		return 1;
	}
	std::fprintf(stderr, "\n");
	int none = 0;
	for (std::size_t w = 0; w < lexicon.size(); ++w)
		none += learned[w] == 0;
	std::printf("train: %ld frames, %d models learned (%d lexicon words without any; %ld windows refused: the word placed "
		    "over part of the true word), %ld counter-examples, written to %s\n",
		    frames, std::accumulate(learned.begin(), learned.end(), 0), none, refused, counterExamples, line->value("out")->c_str());
	return 0;
}

} /* namespace wayword::app */
