// wayword sim: renders a simulated Tango-like session and writes it as a replay
// directory (REPLAY_FORMAT.md) through the recorder.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <unistd.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "command_line.h"
#include "commands.h"
#include "wayword/core/clock.h"
#include "wayword/hal/recorder.h"
#include "wayword/hal/sim/sim_source.h"
#include "sim_fingerprint.h"

namespace wayword::app {

namespace {

const std::vector<OptionSpec> kSimOptions = {
	{"out", "DIR", "replay directory to write (required unless --write-scene)"},
	{"scene", "FILE", "scene file (YAML or JSON); default: the built-in office loop"},
	{"laps", "N", "traverses of the loop (default 9, as in the paper)"},
	{"seed", "S", "random seed; the same seed gives byte-identical output (default 1)"},
	{"duration", "T", "stop after T seconds (default: all laps)"},
	{"format", "jpg|png", "colour image format (default: the scene's, jpg at quality 95)"},
	{"ideal", nullptr, "no sensor noise, blur, dropouts or VIO drift (geometry checks)"},
	{"overlays", "DIR", "also write every 10th colour frame, half size, with its ground-truth word quads drawn"},
	{"write-scene", "FILE", "write the scene (default or --scene) to FILE for editing, then exit"},
	{"fingerprint", nullptr, "print the fingerprint of the simulator's sources and build settings, then exit: sessions rendered by builds with the same one are the same"},
	{"help", nullptr, "show this help"},
};

void drawOverlay(const cv::Mat &image, const std::vector<hal::WordTruth> &words, std::size_t from, Timestamp stamp,
		 const std::string &path)
{
	cv::Mat canvas = image.clone();
	for (std::size_t i = from; i < words.size(); ++i) {
		if (words[i].timestamp != stamp)
			continue;
		std::vector<cv::Point> quad;
		for (int k = 0; k < 4; ++k)
			quad.emplace_back(static_cast<int>(std::lround(words[i].quad[static_cast<std::size_t>(2 * k)])),
					  static_cast<int>(std::lround(words[i].quad[static_cast<std::size_t>(2 * k + 1)])));
		cv::polylines(canvas, quad, true, cv::Scalar(0, 230, 0), 2, cv::LINE_AA);
		cv::putText(canvas, words[i].text, quad[0] + cv::Point(0, -6), cv::FONT_HERSHEY_SIMPLEX, 0.7,
			    cv::Scalar(0, 230, 0), 2, cv::LINE_AA);
	}
	/* Half size: a picture for people, small enough for docs/. */
	cv::Mat half;
	cv::resize(canvas, half, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
	cv::imwrite(path, half, {cv::IMWRITE_PNG_COMPRESSION, 9});
}

} /* namespace */

int simCommand(const std::vector<std::string> &args)
{
	static const char *kUsage = "--out DIR [--scene FILE] [--laps N] [--seed S] [--duration T] [options]";
	static const char *kDescription =
		"Renders a walk through a simulated office building with a Tango-like phone\n"
		"(RGB 1280x720 and depth 360x180 at 5 Hz, IMU at 200 Hz, drifting VIO at 30 Hz,\n"
		"signs with the Gettysburg lexicon, door signs, distractors) and writes it as a\n"
		"replay directory with ground truth (groundtruth.txt, words.txt, landmarks_gt.txt).";
	int exitCode = 0;
	const std::optional<CommandLine> line = parseCommand({"sim", kUsage, kDescription, kSimOptions}, args, exitCode);
	if (!line)
		return exitCode;
	if (!line->positional().empty()) {
		std::fprintf(stderr, "wayword sim: unexpected argument '%s' (see --help)\n", line->positional()[0].c_str());
		return 2;
	}
	if (line->has("fingerprint")) {
		std::printf("%s\n", WAYWORD_SIM_FINGERPRINT);
		return 0;
	}

	hal::sim::SimOptions options;
	if (const auto scenePath = line->value("scene")) {
		Expected<hal::sim::Scene> scene = hal::sim::loadScene(*scenePath);
		if (!scene) {
			std::fprintf(stderr, "wayword sim: %s\n", scene.status().toString().c_str());
			return 1;
		}
		options.scene = *scene;
	}
	Expected<double> seed = line->number("seed", 1);
	Expected<double> laps = line->number("laps", options.scene.motion.laps);
	Expected<double> duration = line->number("duration", 0);
	for (const Expected<double> *value : {&seed, &laps, &duration})
		if (!*value) {
			std::fprintf(stderr, "wayword sim: %s\n", value->status().message().c_str());
			return 2;
		}
	if (*seed < 0 || *seed != std::floor(*seed) || *laps < 1 || *laps != std::floor(*laps) || *duration < 0) {
		std::fprintf(stderr, "wayword sim: --seed must be a whole number >= 0, --laps >= 1, --duration >= 0\n");
		return 2;
	}
	options.seed = static_cast<std::uint64_t>(*seed);
	options.scene.motion.laps = static_cast<int>(*laps);
	options.duration = *duration;
	options.ideal = line->has("ideal");
	if (const auto format = line->value("format"))
		options.scene.sensors.rgb.format = *format;
	Status valid = hal::sim::validateScene(options.scene);
	if (!valid) {
		std::fprintf(stderr, "wayword sim: %s\n", valid.toString().c_str());
		return 1;
	}

	if (const auto scenePath = line->value("write-scene")) {
		Status written = hal::sim::writeScene(*scenePath, options.scene);
		if (!written) {
			std::fprintf(stderr, "wayword sim: %s\n", written.toString().c_str());
			return 1;
		}
		std::printf("scene written to %s\n", scenePath->c_str());
		return 0;
	}
	const auto out = line->value("out");
	if (!out) {
		std::fprintf(stderr, "wayword sim: --out DIR is required (see --help)\n");
		return 2;
	}

	Expected<std::unique_ptr<hal::sim::SimSource>> opened = hal::sim::SimSource::open(options);
	if (!opened) {
		std::fprintf(stderr, "wayword sim: %s\n", opened.status().toString().c_str());
		return 1;
	}
	hal::sim::SimSource &source = **opened;
	hal::RecorderOptions recorderOptions;
	recorderOptions.rgb_extension = "." + options.scene.sensors.rgb.format;
	Expected<std::unique_ptr<hal::Recorder>> recorder = hal::Recorder::create(*out, source.info().calibration, recorderOptions);
	if (!recorder) {
		std::fprintf(stderr, "wayword sim: %s\n", recorder.status().toString().c_str());
		return 1;
	}
	const auto overlays = line->value("overlays");
	if (overlays)
		std::filesystem::create_directories(*overlays);

	const bool progress = isatty(STDERR_FILENO) != 0;
	const double total = source.duration();
	const Timestamp wallStart = MonotonicClock::now();
	hal::Sample sample;
	std::uint64_t frames = 0;
	for (;;) {
		Status status = source.next(sample);
		if (status.code() == StatusCode::kEndOfStream)
			break;
		if (!status) {
			std::fprintf(stderr, "\nwayword sim: %s\n", status.toString().c_str());
			return 1;
		}
		Status written = (*recorder)->write(sample);
		if (!written) {
			std::fprintf(stderr, "\nwayword sim: %s\n", written.toString().c_str());
			return 1;
		}
		if (const auto *rgb = std::get_if<hal::RgbFrame>(&sample)) {
			if (overlays && frames % 10 == 0) {
				cv::Mat image(rgb->height, rgb->width, CV_8UC3, rgb->buffer.data());
				char name[64];
				std::snprintf(name, sizeof(name), "/frame_%05llu.png", static_cast<unsigned long long>(frames));
				drawOverlay(image, source.words(), 0, rgb->timestamp, *overlays + name);
			}
			++frames;
			if (progress && frames % 5 == 0) {
				const double simulated = toSeconds(rgb->timestamp - options.start_time);
				const double wall = toSeconds(MonotonicClock::now() - wallStart);
				std::fprintf(stderr, "\r  sim %5.1f / %5.1f s simulated, %llu frames, %.1fx real time   ", simulated,
					     total, static_cast<unsigned long long>(frames), simulated / std::max(wall, 1e-3));
			}
		}
		sample = hal::Sample();
	}
	if (progress)
		std::fprintf(stderr, "\n");
	Status side = (*recorder)->writeLexicon(source.info().lexicon);
	if (side)
		side = (*recorder)->writeGroundTruth(source.groundTruth());
	if (side)
		side = (*recorder)->writeWords(source.words());
	if (side)
		side = (*recorder)->writeLandmarksGt(source.landmarks());
	if (side)
		side = (*recorder)->close();
	if (!side) {
		std::fprintf(stderr, "wayword sim: %s\n", side.toString().c_str());
		return 1;
	}
	std::printf("wrote %s: %llu RGB and %llu depth frames, %llu VIO poses, %llu IMU samples, %zu visible-word quads, "
		    "%.1f s of walking\n",
		    out->c_str(), static_cast<unsigned long long>((*recorder)->rgbCount()),
		    static_cast<unsigned long long>((*recorder)->depthCount()),
		    static_cast<unsigned long long>((*recorder)->odometryCount()),
		    static_cast<unsigned long long>((*recorder)->imuCount()), source.words().size(),
		    (*recorder)->rgbCount() > 1 ? static_cast<double>((*recorder)->rgbCount() - 1) / options.scene.sensors.rgb.rate
						 : 0.0);
	return 0;
}

} /* namespace wayword::app */
