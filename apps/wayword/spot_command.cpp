// wayword spot / wayword decode: the text spotter on a replay, on images, or the
// decoder alone on word crops. (wayword train: train_command.cpp.)

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "command_line.h"
#include "commands.h"
#include "result_format.h"
#include "wayword/hal/replay_dataset.h"
#ifdef WAYWORD_HAVE_PIPELINE
#include "wayword/pipeline/pipeline_config.h"
#include "wayword/pipeline/replay_rectifier.h"
#endif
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
	{"max-models", "N", "junction-decoder models (and counter-examples) kept a word, 1-65536 (default 256); a word with more in --models keeps those that stand in best for the rest, the others counted"},
	{"no-rectify", nullptr, "replay mode: decode windows as they are, not rectified onto their wall (depth)"},
	{"proposals", "SOURCE", "junctions (default: junction windows, Algorithm 1), regions (extremal regions on the walls the depth shows, Algorithm 2) or both"},
	{"exposure-ms", "MS", "replay mode: the camera's exposure; each frame is deconvolved for the motion blur its VIO shows over it (default 12, the pipeline's spotter.deblur_exposure_ms; 0: off)"},
	{"assume-walls", "LIST", "replay mode: degrees, e.g. 0 or 0,77,-77: walls assumed where the depth shows none under a window, turned ones only on the side the text's taper shows (default: 0,77,-77, head-on and past the depth camera's grazing limit; none: no wall)"},
	{"debug-dir", "DIR", "write each frame with junctions, letter regions, proposals and decoded words drawn on it"},
	{"help", nullptr, "show this help"},
};

const std::vector<OptionSpec> kDecodeOptions = {
	{"lexicon", "FILE", "the task lexicon (required)"},
	{"decoder", "NAME", "junction (default) or tesseract (the paper's comparison; where libtesseract is)"},
	{"learn", "LIST", "add models from labelled crops: lines 'CROP WORD', paths relative to LIST"},
	{"models", "FILE", "add junction-decoder models (and counter-examples) from a file `wayword train` wrote"},
	{"max-models", "N", "models (and counter-examples) kept a word, 1-65536 (default 256); a word with more in --models keeps those that stand in best for the rest, the others counted"},
	{"help", nullptr, "show this help"},
};

/* --max-models N into `kept` (left as it is without the option); false, with a message, for anything but a whole number 1-65536. */
bool readMaxModels(const CommandLine &line, const char *command, int &kept)
{
	if (!line.has("max-models"))
		return true;
	const Expected<double> value = line.number("max-models", kept);
	if (!value || *value < 1 || *value > 65536 || *value != static_cast<double>(static_cast<int>(*value))) {
		std::fprintf(stderr, "wayword %s: --max-models takes a whole number from 1 to 65536\n", command);
		return false;
	}
	kept = static_cast<int>(*value);
	return true;
}

/* --models FILE into the decoder, saying how many its cap of `kept` a word left out; false, with a message, where the file is refused. */
bool loadModelsFile(textspot::JunctionDecoder &decoder, const std::string &path, const char *command, int kept)
{
	if (const Status loaded = decoder.loadModels(path); !loaded) {
		std::fprintf(stderr, "wayword %s: %s\n", command, loaded.toString().c_str());
		return false;
	}
	if (const std::uint64_t notKept = decoder.modelsDroppedAtLoad(); notKept > 0)
		std::fprintf(stderr, "wayword %s: %s: %llu models not kept: their word had more than %d (max_models_per_word) and keeps those that stand in best for the rest\n", command, path.c_str(),
			     static_cast<unsigned long long>(notKept), kept);
	return true;
}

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
	if (!readMaxModels(*line, "spot", config.decoder.max_models_per_word))
		return 2;
	const std::string source = line->value("proposals").value_or("junctions");
	if (!textspot::parseProposalSource(source, config.source)) {
		std::fprintf(stderr, "wayword spot: --proposals '%s' is not junctions, regions or both\n", source.c_str());
		return 2;
	}
	/* The motion blur comes from the replay's VIO: images have none. */
#ifdef WAYWORD_HAVE_PIPELINE
	double exposureMs = pipeline::PipelineConfig{}.deblur_exposure_ms;
	constexpr bool kMotionModel = true;
#else
	double exposureMs = 0.0;
	constexpr bool kMotionModel = false;
#endif
	if (!readExposureMs(*line, "spot", kMotionModel, exposureMs))
		return 2;
	if (line->has("exposure-ms") && !replay) {
		std::fprintf(stderr, "wayword spot: --exposure-ms needs a replay directory (images have no VIO motion)\n");
		return 2;
	}
	/* Walls are assumed by the replay's rectifier (gravity from its VIO): images have none, so the option would do nothing there. */
	if (line->has("assume-walls") && !replay) {
		std::fprintf(stderr, "wayword spot: --assume-walls needs a replay directory (images have no VIO gravity)\n");
		return 2;
	}
#ifdef WAYWORD_HAVE_PIPELINE
	textspot::RectifierConfig wallConfig;
	if (Status parsed = textspot::parseAssumedWalls(line->value("assume-walls").value_or(pipeline::PipelineConfig{}.assumed_walls), wallConfig.assumed_walls); !parsed) {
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
	if (const auto models = line->value("models"); models && !loadModelsFile(spotter.decoder(), *models, "spot", config.decoder.max_models_per_word))
		return 1;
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
		const Eigen::Vector2d streak = pipeline::replayMotionStreak(*dataset, rgb[i].timestamp, exposureMs * 1e-3);
		spotter.setMotionStreak(static_cast<float>(streak.x()), static_cast<float>(streak.y()));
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
	std::fprintf(stats, "  \"words_cut_by_frame\": %llu,\n  \"words_too_narrow\": %llu,\n  \"words_inside_longer\": %llu,\n",
		     static_cast<unsigned long long>(spotter.cutByFrame()), static_cast<unsigned long long>(spotter.tooNarrow()),
		     static_cast<unsigned long long>(spotter.insideLonger()));
	std::fprintf(stats, "  \"words_occluded\": %llu,\n  \"readings_refused_letter_count\": %llu,\n", static_cast<unsigned long long>(spotter.occluded()),
		     static_cast<unsigned long long>(spotter.decoder().refusedByLetterCount()));
	std::fprintf(stats, "  \"readings_refused_counter_example\": %llu,\n  \"models_not_kept\": %llu,\n", static_cast<unsigned long long>(spotter.decoder().refusedByCounterExample()),
		     static_cast<unsigned long long>(spotter.decoder().modelsDroppedAtLoad()));
	std::fprintf(stats, "  \"near_misses_accepted_by_verifier\": %llu,\n", static_cast<unsigned long long>(spotter.decoder().acceptedByVerifier()));
#ifdef WAYWORD_HAVE_PIPELINE
	/* Windows decoded as they are for want of a wall under them, by reason (no depth: beyond range, too grazing, outside its view). */
	const textspot::WallRectifier &wall = walls.rectifier();
	std::fprintf(stats, "  \"windows_rectified\": %llu,\n  \"windows_on_assumed_walls\": %llu,\n  \"windows_without_wall\": {",
		     static_cast<unsigned long long>(wall.rectified()), static_cast<unsigned long long>(wall.assumed()));
	for (int m = 0; m < textspot::kRectifyMisses; ++m) {
		std::string key = textspot::rectifyMissName(static_cast<textspot::RectifyMiss>(m));
		std::replace(key.begin(), key.end(), ' ', '_');
		std::fprintf(stats, "%s\"%s\": %llu", m ? ", " : "", key.c_str(), static_cast<unsigned long long>(wall.unrectified(static_cast<textspot::RectifyMiss>(m))));
	}
	std::fprintf(stats, "},\n");
	std::fprintf(stats, "  \"windows_sided_by_text_taper\": %llu,\n  \"assumed_walls_off_side\": %llu,\n", static_cast<unsigned long long>(wall.sided()),
		     static_cast<unsigned long long>(wall.offSide()));
#endif
	std::fprintf(stats, "  \"frames_deblurred\": %llu,\n  \"streaks_beyond_deblur_filter\": %llu,\n",
		     static_cast<unsigned long long>(spotter.deblur().framesDeblurred()), static_cast<unsigned long long>(spotter.deblur().streaksClipped()));
	std::fprintf(stats, "  \"stages\": {\n");
	writeStageTiming(stats, spotter.junctionTimer(), ",");
	writeStageTiming(stats, spotter.proposalTimer(), ",");
	writeStageTiming(stats, spotter.regionTimer(), ",");
	writeStageTiming(stats, spotter.decodeTimer(), ",");
	writeStageTiming(stats, spotter.deblurTimer(), "");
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
	textspot::DecoderConfig decoderConfig;
	if (!readMaxModels(*line, "decode", decoderConfig.max_models_per_word))
		return 2;
	textspot::JunctionDecoder decoder(*lexicon, decoderConfig);
	if (const auto list = line->value("learn")) {
		Status learned = learnList(decoder, *list);
		if (!learned) {
			std::fprintf(stderr, "wayword decode: %s\n", learned.toString().c_str());
			return 1;
		}
	}
	if (const auto models = line->value("models"); models && !loadModelsFile(decoder, *models, "decode", decoderConfig.max_models_per_word))
		return 1;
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
