// wayword smooth: solves a SLAM dataset (iSAM text format or g2o) step by step, as a
// robot would receive it, or in one batch, and writes the estimate as g2o vertices.

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "command_line.h"
#include "commands.h"
#include "wayword/core/clock.h"
#include "wayword/core/stage_timer.h"
#include "wayword/smoother/incremental_2d.h"
#include "wayword/smoother/pose_graph_2d.h"

namespace wayword::app {

namespace {

const std::vector<OptionSpec> kOptions = {
	{"out", "FILE", "write the final estimate as g2o VERTEX_SE2 / VERTEX_XY lines"},
	{"batch", nullptr, "solve once with all measurements (Levenberg-Marquardt to convergence)"},
	{"incremental", nullptr, "feed the measurements pose by pose and update after each (default)"},
	{"noise", "KIND", "auto (default), sqrt-information, information or covariance"},
	{"relinearize-every", "N", "incremental: relinearise and reorder every N steps (default 100)"},
	{"stats", "FILE", "write chi2, iterations and per-step timing as JSON"},
	{"help", nullptr, "show this help"},
};

Status writeG2o(const std::string &path, const smoother::Dataset &dataset, const smoother::Estimate2D &estimate)
{
	std::vector<bool> used(estimate.poses.size(), false);
	for (const smoother::Measurement &m : dataset.measurements) {
		used[static_cast<std::size_t>(m.from)] = true;
		if (m.kind == smoother::MeasurementKind::kPose2Between)
			used[static_cast<std::size_t>(m.to)] = true;
	}
	std::ofstream out(path);
	if (!out)
		return makeError(StatusCode::kIoError, path, ": cannot write");
	out.precision(17);
	for (std::size_t i = 0; i < estimate.poses.size(); ++i)
		if (used[i])
			out << "VERTEX_SE2 " << i << ' ' << estimate.poses[i].x() << ' ' << estimate.poses[i].y() << ' '
		    << estimate.poses[i].z() << '\n';
	/* Landmarks after the poses, numbered on from the highest pose id, as g2o has one namespace. */
	for (std::size_t l = 0; l < estimate.landmarks.size(); ++l)
		if (estimate.landmark_known[l])
			out << "VERTEX_XY " << estimate.poses.size() + l << ' ' << estimate.landmarks[l].x() << ' '
			    << estimate.landmarks[l].y() << '\n';
	if (!out)
		return makeError(StatusCode::kIoError, path, ": write failed");
	return Status::ok();
}

} /* namespace */

int smoothCommand(const std::vector<std::string> &args)
{
	static const char *kUsage = "DATASET --out RESULT.g2o [--incremental|--batch] [--stats stats.json]";
	static const char *kDescription =
		"Solves a pose graph or landmark SLAM dataset: the iSAM text format (ODOMETRY, EDGE2,\n"
		"LANDMARK; square-root information) or g2o (VERTEX_SE2, EDGE_SE2; information).\n"
		"Incremental mode feeds each pose with its measurements in file order and updates\n"
		"the estimate after each; it prints the final chi2 and the per-step timing.\n"
		"This revision solves 2D datasets; 3D ones are read but not yet solved.";
	int exitCode = 0;
	const std::optional<CommandLine> line = parseCommand({"smooth", kUsage, kDescription, kOptions}, args, exitCode);
	if (!line)
		return exitCode;
	if (line->positional().size() != 1 || (line->has("batch") && line->has("incremental"))) {
		std::fprintf(stderr, "wayword smooth: expected one DATASET and at most one of --batch, --incremental\n");
		return 2;
	}
	smoother::NoiseConvention noise = smoother::NoiseConvention::kAuto;
	if (const auto kind = line->value("noise")) {
		if (*kind == "sqrt-information") noise = smoother::NoiseConvention::kSqrtInformation;
		else if (*kind == "information") noise = smoother::NoiseConvention::kInformation;
		else if (*kind == "covariance") noise = smoother::NoiseConvention::kCovariance;
		else if (*kind != "auto") {
			std::fprintf(stderr, "wayword smooth: --noise '%s' is not auto, sqrt-information, information or covariance\n",
				     kind->c_str());
			return 2;
		}
	}
	Expected<smoother::Dataset> dataset = smoother::readDataset(line->positional()[0], noise);
	if (!dataset) {
		std::fprintf(stderr, "wayword smooth: %s\n", dataset.status().toString().c_str());
		return 1;
	}
	if (dataset->three_d) {
		std::fprintf(stderr, "wayword smooth: %s is a 3D dataset; this revision solves 2D datasets only\n",
			     dataset->path.c_str());
		return 1;
	}

	const std::size_t total = dataset->measurements.size();
	smoother::Estimate2D estimate = smoother::initialEstimate2D(*dataset, total);
	StageTimer stepTimer("step", 1 << 16);
	const Timestamp start = MonotonicClock::now();
	int iterations = 0;
	if (line->has("batch")) {
		StageTimer::Scope timed(stepTimer);
		Expected<smoother::BatchReport> report = smoother::solveBatch2D(*dataset, total, estimate);
		if (!report) {
			std::fprintf(stderr, "wayword smooth: %s\n", report.status().toString().c_str());
			return 1;
		}
		iterations = report->iterations;
	} else {
		/* Each step brings one new pose with its measurements, as a robot would. */
		smoother::IncrementalOptions incrementalOptions;
		if (const auto every = line->value("relinearize-every"))
			incrementalOptions.relinearize_every = std::max(1, std::atoi(every->c_str()));
		smoother::IncrementalSmoother2D smoother(*dataset, incrementalOptions);
		for (const std::size_t end : smoother::poseSteps(*dataset)) {
			StageTimer::Scope timed(stepTimer);
			Status status = smoother.update(end);
			/* The last step ends with a full relinearisation, as iSAM's does. */
			if (status && end == total)
				status = smoother.relinearize();
			if (!status) {
				std::fprintf(stderr, "wayword smooth: after measurement %zu: %s\n", end, status.toString().c_str());
				return 1;
			}
		}
		estimate = smoother.estimate();
		iterations = static_cast<int>(smoother.stats().relinearizations);
	}
	const double seconds = toSeconds(MonotonicClock::now() - start);
	const double finalChi2 = smoother::chi2(*dataset, estimate, total);
	const TimingSummary timing = stepTimer.summary();
	std::printf("%s: %d poses, %zu measurements\n", dataset->path.c_str(), dataset->used_poses, total);
	std::printf("%s: final chi2 %.6g after %d iterations or relinearisations, %.3f s in total; per step: median %.3f ms, p99 %.3f ms, max %.3f ms (%llu steps)\n",
		    line->has("batch") ? "batch" : "incremental", finalChi2, iterations, seconds, timing.median_ms,
		    timing.p99_ms, timing.max_ms, static_cast<unsigned long long>(timing.count));
	if (const auto out = line->value("out")) {
		Status written = writeG2o(*out, *dataset, estimate);
		if (!written) {
			std::fprintf(stderr, "wayword smooth: %s\n", written.toString().c_str());
			return 1;
		}
	}
	if (const auto stats = line->value("stats")) {
		std::ofstream json(*stats);
		json << "{\n  \"dataset\": \"" << dataset->path << "\",\n  \"mode\": \"" << (line->has("batch") ? "batch" : "incremental")
		     << "\",\n  \"chi2\": " << finalChi2 << ",\n  \"iterations\": " << iterations << ",\n  \"total_s\": " << seconds
		     << ",\n  \"steps\": " << timing.count << ",\n  \"step_ms\": {\"median\": " << timing.median_ms
		     << ", \"p99\": " << timing.p99_ms << ", \"max\": " << timing.max_ms << "}\n}\n";
		if (!json) {
			std::fprintf(stderr, "wayword smooth: %s: cannot write stats\n", stats->c_str());
			return 1;
		}
	}
	return 0;
}

} /* namespace wayword::app */
