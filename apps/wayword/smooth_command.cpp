// wayword smooth: solves a SLAM dataset (iSAM text format or g2o) step by step, as a
// robot would receive it, or in one batch, and writes the estimate as g2o vertices.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "command_line.h"
#include "commands.h"
#include "result_format.h"
#include "wayword/core/clock.h"
#include "wayword/core/stage_timer.h"
#include "wayword/smoother/dataset_solver.h"
#include "wayword/smoother/pose_graph_2d.h"

namespace wayword::app {

namespace {

const std::vector<OptionSpec> kSmoothOptions = {
	{"out", "FILE", "write the final estimate as g2o vertices (VERTEX_SE2/SE3:QUAT, VERTEX_XY/TRACKXYZ)"},
	{"batch", nullptr, "solve once with all measurements (2D: Levenberg-Marquardt; 3D: Gauss-Newton)"},
	{"incremental", nullptr, "feed the measurements pose by pose and update after each (default)"},
	{"noise", "KIND", "auto (default), sqrt-information, information or covariance"},
	{"relinearize-every", "N", "incremental: relinearise and reorder every N steps (default 100, 0: never)"},
	{"final-relinearize", nullptr, "incremental: end with a full relinearisation (as iSAM's batch step)"},
	{"background-flops", "N", "incremental: work per update on a relinearisation spread over updates (default 2e7, 0: all at once)"},
	{"nonzeros", "N", "capacity of the square-root factor in doubles (default: sized from the dataset)"},
	{"stats", "FILE", "write chi2, smoother counters and per-step timing as JSON"},
	{"progress", nullptr, "print a progress line while solving"},
	{"help", nullptr, "show this help"},
};

/* The 2D batch reference's estimate, in the same g2o form as DatasetSolver::writeG2o. */
Status writeEstimate2D(const std::string &path, const smoother::Dataset &dataset, const smoother::Estimate2D &estimate)
{
	std::vector<bool> used(estimate.poses.size(), false);
	for (const smoother::Measurement &m : dataset.measurements) {
		used[static_cast<std::size_t>(m.from)] = true;
		if (m.kind == smoother::MeasurementKind::kPose2Between)
			used[static_cast<std::size_t>(m.to)] = true;
	}
	std::ofstream out(path);
	out.precision(17);
	for (std::size_t i = 0; i < estimate.poses.size(); ++i)
		if (used[i])
			out << "VERTEX_SE2 " << i << ' ' << estimate.poses[i].x() << ' ' << estimate.poses[i].y() << ' '
			    << estimate.poses[i].z() << '\n';
	for (std::size_t l = 0; l < estimate.landmarks.size(); ++l)
		if (estimate.landmark_known[l])
			out << "VERTEX_XY " << estimate.poses.size() + l << ' ' << estimate.landmarks[l].x() << ' '
			    << estimate.landmarks[l].y() << '\n';
	if (!out)
		return makeError(StatusCode::kIoError, path, ": cannot write");
	return Status::ok();
}

/* Gauss-Newton on the smoother's own factorisation: relinearise until chi2 settles. */
Status solveByRelinearizing(smoother::DatasetSolver &solver, int &iterations)
{
	double previous = solver.chi2();
	for (iterations = 0; iterations < 50;) {
		WAYWORD_RETURN_IF_ERROR(solver.smoother().relinearize());
		++iterations;
		const double current = solver.chi2();
		if (std::abs(previous - current) <= 1e-9 * std::max(current, 1e-12))
			break;
		previous = current;
	}
	return Status::ok();
}

} /* namespace */

int smoothCommand(const std::vector<std::string> &args)
{
	static const char *kUsage = "DATASET --out RESULT.g2o [--incremental|--batch] [--stats stats.json]";
	static const char *kDescription =
		"Solves a pose graph or landmark SLAM dataset, 2D or 3D: the iSAM text format\n"
		"(ODOMETRY, EDGE2, LANDMARK, EDGE3, POINT3; square-root information) or g2o\n"
		"(VERTEX_SE2, EDGE_SE2, VERTEX_SE3:QUAT, EDGE_SE3:QUAT; information).\n"
		"Incremental mode feeds each pose with its measurements in file order, updates the\n"
		"estimate after each, and prints the final chi2 and the per-step timing.";
	int exitCode = 0;
	const std::optional<CommandLine> line = parseCommand({"smooth", kUsage, kDescription, kSmoothOptions}, args, exitCode);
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
	/* Numeric options through CommandLine::number, which names the option in its error. */
	const Expected<double> backgroundFlops = line->number("background-flops", 2e7);
	const Expected<double> relinearizeEvery = line->number("relinearize-every", 100);
	const Expected<double> nonzerosValue = line->number("nonzeros", 0);
	for (const Expected<double> *parsed : {&backgroundFlops, &relinearizeEvery, &nonzerosValue})
		if (!*parsed) {
			std::fprintf(stderr, "wayword smooth: %s\n", parsed->status().message().c_str());
			return 2;
		}
	if (!(*backgroundFlops >= 0.0)) {
		std::fprintf(stderr, "wayword smooth: --background-flops must not be negative\n");
		return 2;
	}
	for (const auto &[key, value] : {std::pair{"relinearize-every", *relinearizeEvery}, std::pair{"nonzeros", *nonzerosValue}})
		if (value < 0.0 || value != std::floor(value)) {
			std::fprintf(stderr, "wayword smooth: --%s %g is not a non-negative integer\n", key, value);
			return 2;
		}
	smoother::SmootherOptions options;
	options.background_flops_per_update = *backgroundFlops;
	options.relinearize_every = static_cast<int>(*relinearizeEvery);
	const auto nonzeros = static_cast<std::size_t>(*nonzerosValue);
	Expected<smoother::Dataset> dataset = smoother::readDataset(line->positional()[0], noise);
	if (!dataset) {
		std::fprintf(stderr, "wayword smooth: %s\n", dataset.status().toString().c_str());
		return 1;
	}

	const std::size_t total = dataset->measurements.size();
	const bool batch = line->has("batch");
	const bool progress = line->has("progress");
	smoother::DatasetSolver solver(*dataset, options, nonzeros);
	StageTimer stepTimer("step", 1 << 16);
	const Timestamp start = MonotonicClock::now();
	int iterations = 0;
	auto fail = [](const Status &status) {
		std::fprintf(stderr, "wayword smooth: %s\n", status.toString().c_str());
		return 1;
	};
	std::optional<smoother::Estimate2D> batch2D;
	double slowestFoldMs = 0.0, slowestRebuildMs = 0.0;
	if (batch) {
		StageTimer::Scope timed(stepTimer);
		if (!dataset->three_d) {
			/* 2D: the independent reference, Levenberg-Marquardt with sparse Cholesky. */
			batch2D = smoother::initialEstimate2D(*dataset, total);
			Expected<smoother::BatchReport> report = smoother::solveBatch2D(*dataset, total, *batch2D);
			if (!report)
				return fail(report.status());
			iterations = report->iterations;
		} else {
			Status solved = solver.addMeasurements(total);
			if (solved)
				solved = solveByRelinearizing(solver, iterations);
			if (!solved)
				return fail(solved);
		}
	} else {
		const std::vector<std::size_t> steps = smoother::poseSteps(*dataset);
		std::size_t done = 0;
		for (const std::size_t end : steps) {
			const Timestamp stepStart = MonotonicClock::now();
			const std::uint64_t rebuildsBefore = solver.smoother().stats().relinearizations;
			StageTimer::Scope timed(stepTimer);
			Status status = solver.addMeasurements(end);
			if (status)
				status = solver.smoother().update();
			/* On request the last step ends with a full relinearisation, as iSAM's batch step. */
			if (status && end == total && line->has("final-relinearize"))
				status = solver.smoother().relinearize();
			if (!status) {
				std::fprintf(stderr, "wayword smooth: after measurement %zu: %s\n", end, status.toString().c_str());
				return 1;
			}
			const double stepMs = toSeconds(MonotonicClock::now() - stepStart) * 1e3;
			double &slowest = solver.smoother().stats().relinearizations != rebuildsBefore ? slowestRebuildMs : slowestFoldMs;
			slowest = std::max(slowest, stepMs);
			if (progress && (++done % 500 == 0 || end == total))
				std::fprintf(stderr, "\rstep %zu/%zu", done, steps.size());
		}
		if (progress)
			std::fprintf(stderr, "\n");
	}
	const double seconds = toSeconds(MonotonicClock::now() - start);
	const double finalChi2 = batch2D ? smoother::chi2(*dataset, *batch2D, total) : solver.chi2();
	const TimingSummary timing = stepTimer.summary();
	const smoother::SmootherStats &stats = solver.smoother().stats();
	std::printf("%s: %s, %d poses, %d landmarks, %zu measurements\n", dataset->path.c_str(), dataset->three_d ? "3D" : "2D",
		    dataset->used_poses, dataset->landmark_count, total);
	std::printf("%s: final chi2 %.6g, %.3f s in total; per step: median %.3f ms, p99 %.3f ms, max %.3f ms (%llu steps)\n",
		    batch ? "batch" : "incremental", finalChi2, seconds, timing.median_ms, timing.p99_ms, timing.max_ms,
		    static_cast<unsigned long long>(timing.count));
	std::printf("smoother: %llu folds, %llu relinearisations (%llu for fill, %llu compactions), %llu rejected factors, "
		    "R %.1f MB live, arena peak %.1f MB, peak RSS %.1f MB\n",
		    static_cast<unsigned long long>(stats.folds), static_cast<unsigned long long>(stats.relinearizations),
		    static_cast<unsigned long long>(stats.fill_rebuilds), static_cast<unsigned long long>(stats.compactions),
		    static_cast<unsigned long long>(stats.rejected_factors), static_cast<double>(stats.nonzeros) * 8.0 / 1e6,
		    static_cast<double>(stats.peak_scalars) * 8.0 / 1e6, static_cast<double>(peakResidentKiB()) / 1024.0);
	if (!batch)
		std::printf("slowest step: %.3f ms among incremental folds, %.3f ms among steps with a rebuild\n", slowestFoldMs,
			    slowestRebuildMs);
	if (const auto out = line->value("out")) {
		Status written = batch2D ? writeEstimate2D(*out, *dataset, *batch2D) : solver.writeG2o(*out);
		if (!written)
			return fail(written);
	}
	if (const auto statsPath = line->value("stats")) {
		std::ofstream json(*statsPath);
		json.precision(10);
		json << "{\n  \"dataset\": \"" << dataset->path << "\",\n  \"mode\": \"" << (batch ? "batch" : "incremental")
		     << "\",\n  \"chi2\": " << finalChi2 << ",\n  \"iterations\": " << iterations << ",\n  \"total_s\": " << seconds
		     << ",\n  \"steps\": " << timing.count << ",\n  \"step_ms\": {\"median\": " << timing.median_ms
		     << ", \"p99\": " << timing.p99_ms << ", \"max\": " << timing.max_ms << "},\n  \"folds\": " << stats.folds
		     << ",\n  \"relinearizations\": " << stats.relinearizations << ",\n  \"fill_rebuilds\": " << stats.fill_rebuilds
		     << ",\n  \"compactions\": " << stats.compactions << ",\n  \"rejected_factors\": " << stats.rejected_factors
		     << ",\n  \"arena_peak_bytes\": " << stats.peak_scalars * 8 << ",\n  \"peak_rss_kib\": " << peakResidentKiB()
		     << "\n}\n";
		if (!json) {
			std::fprintf(stderr, "wayword smooth: %s: cannot write stats\n", statsPath->c_str());
			return 1;
		}
	}
	return 0;
}

} /* namespace wayword::app */
