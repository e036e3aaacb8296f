// wayword inspect: validates a replay directory (REPLAY_FORMAT.md) and prints what
// it holds. Exit status 0 only when every file parses and every image decodes.

#include <algorithm>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include <unistd.h>

#include "command_line.h"
#include "commands.h"
#include "wayword/hal/replay_source.h"

namespace wayword::app {

namespace {

const std::vector<OptionSpec> kInspectOptions = {
	{"no-decode", nullptr, "check the text files and that images exist, without decoding them"},
	{"help", nullptr, "show this help"},
};

/* Median interval of a sorted timestamp list, as a rate in Hz (0 if under 2). */
template<typename T>
double medianRate(const std::vector<T> &items)
{
	if (items.size() < 2)
		return 0.0;
	std::vector<Duration> steps;
	steps.reserve(items.size() - 1);
	for (std::size_t i = 1; i < items.size(); ++i)
		steps.push_back(items[i].timestamp - items[i - 1].timestamp);
	std::nth_element(steps.begin(), steps.begin() + static_cast<long>(steps.size() / 2), steps.end());
	const Duration median = steps[steps.size() / 2];
	return median > 0 ? 1.0 / toSeconds(median) : 0.0;
}

/* One table row; first and last are seconds after `origin` (the session start). */
template<typename T>
void printStream(const char *name, const std::vector<T> &items, Timestamp origin, const std::string &detail)
{
	if (items.empty()) {
		std::printf("  %-11s %7s\n", name, "-");
		return;
	}
	std::printf("  %-11s %7zu %8.2f %8.3f %8.3f  %s\n", name, items.size(), medianRate(items),
		    toSeconds(items.front().timestamp - origin), toSeconds(items.back().timestamp - origin),
		    detail.c_str());
}

const char *yesNo(bool present) { return present ? "yes" : "no"; }

/* Decodes every image through the replay source, as the pipeline would. */
Status decodeAll(const std::string &directory, std::size_t images)
{
	hal::ReplayOptions options;
	options.deliver_imu = false;
	options.deliver_odometry = false;
	Expected<std::unique_ptr<hal::ReplaySource>> source = hal::ReplaySource::open(directory, options);
	if (!source)
		return source.status();
	const bool progress = isatty(STDERR_FILENO) != 0;
	hal::Sample sample;
	std::size_t done = 0;
	for (;;) {
		Status status = (*source)->next(sample);
		if (status.code() == StatusCode::kEndOfStream)
			break;
		WAYWORD_RETURN_IF_ERROR(status);
		++done;
		if (progress && (done % 25 == 0 || done == images))
			std::fprintf(stderr, "\r  decoding images %zu/%zu", done, images);
		sample = hal::Sample(); /* hand the frame buffer back to its pool */
	}
	if (progress)
		std::fprintf(stderr, "\r%40s\r", "");
	if (done != images)
		return makeError(StatusCode::kInternal, "decoded ", done, " of ", images, " images");
	return Status::ok();
}

} /* namespace */

int inspectCommand(const std::vector<std::string> &args)
{
	static const char *kUsage = "[--no-decode] REPLAY_DIR";
	static const char *kDescription =
		"Validates a recorded session (REPLAY_FORMAT.md: TUM RGB-D layout plus odometry,\n"
		"IMU, calibration, lexicon and ground truth) and prints its streams, rates,\n"
		"duration, image sizes and which optional files exist. Every image is decoded\n"
		"unless --no-decode is given. Exit status: 0 valid, 1 invalid, 2 usage error.";
	int exitCode = 0;
	const std::optional<CommandLine> line = parseCommand({"inspect", kUsage, kDescription, kInspectOptions}, args, exitCode);
	if (!line)
		return exitCode;
	if (line->positional().size() != 1) {
		std::fprintf(stderr, "wayword inspect: expected one REPLAY_DIR (see --help)\n");
		return 2;
	}
	const std::string directory = line->positional()[0];

	Expected<hal::ReplayDataset> opened = hal::ReplayDataset::open(directory);
	if (!opened) {
		std::fprintf(stderr, "wayword inspect: %s\n", opened.status().toString().c_str());
		return 1;
	}
	const hal::ReplayDataset &dataset = *opened;
	const hal::Calibration &calibration = dataset.calibration();

	const Timestamp origin = dataset.firstTimestamp();
	std::printf("replay %s\n", dataset.directory().c_str());
	std::printf("  duration    %.3f s, starting at t = %.6f s\n\n",
		    toSeconds(dataset.lastTimestamp() - origin), toSeconds(origin));
	std::printf("  %-11s %7s %8s %8s %8s  %s\n", "stream", "count", "rate Hz", "first s", "last s", "detail");
	char detail[160];
	std::snprintf(detail, sizeof(detail), "%dx%d colour, fx %.1f fy %.1f", calibration.rgb.width,
		      calibration.rgb.height, calibration.rgb.fx, calibration.rgb.fy);
	printStream("rgb", dataset.rgb(), origin, detail);
	std::snprintf(detail, sizeof(detail), "%dx%d 16-bit, %.0f units/m", calibration.depth.width,
		      calibration.depth.height, calibration.depth_scale);
	printStream("depth", dataset.depth(), origin, detail);
	printStream("odometry", dataset.odometry(), origin, "VIO T_world_camera");
	printStream("imu", dataset.imu(), origin, "accelerometer + gyro");
	printStream("groundtruth", dataset.groundTruth(), origin, "evaluation only");
	printStream("words", dataset.words(), origin, "visible lexicon words, evaluation only");

	std::printf("\n  files       odometry.txt %s, imu.txt %s, groundtruth.txt %s, lexicon.txt %s (%zu words),\n"
		    "              words.txt %s, landmarks_gt.txt %s (%zu landmarks)\n",
		    yesNo(dataset.hasOdometry()), yesNo(dataset.hasImu()), yesNo(dataset.hasGroundTruth()),
		    yesNo(dataset.hasLexicon()), dataset.lexicon().size(), yesNo(dataset.hasWords()),
		    yesNo(dataset.hasLandmarksGt()), dataset.landmarksGt().size());
	if (!dataset.hasOdometry())
		std::printf("  note        no odometry.txt: fine for text spotting, not enough for SLAM\n");

	const std::size_t images = dataset.rgb().size() + dataset.depth().size();
	if (line->has("no-decode")) {
		std::printf("\nvalid (text files checked; %zu images exist, not decoded)\n", images);
		return 0;
	}
	Status decoded = decodeAll(directory, images);
	if (!decoded) {
		std::fprintf(stderr, "wayword inspect: %s\n", decoded.toString().c_str());
		return 1;
	}
	std::printf("\nvalid (%zu images decoded at the calibrated sizes)\n", images);
	return 0;
}

} /* namespace wayword::app */
