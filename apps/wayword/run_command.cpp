// wayword run: text-SLAM end to end on a replay or the simulated device, with the
// result files of REPLAY_FORMAT.md, pictures and a report.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "command_line.h"
#include "commands.h"
#include "result_format.h"
#include "run_evaluation.h"
#include "run_spotting.h"
#include "svg_plot.h"
#include "wayword/hal/open_source.h"
#include "wayword/hal/replay_dataset.h"
#include "wayword/pipeline/pipeline.h"
#include "wayword/smoother/odometry_composer.h"
#ifdef WAYWORD_HAVE_SIM
#include "wayword/hal/sim/sim_source.h"
#endif
#ifdef WAYWORD_HAVE_PUBSUB
#include "dds_sink.h"
#endif

namespace wayword::app {

namespace {

const std::vector<OptionSpec> kRunOptions = {
	{"out", "DIR", "write the results here (required)"},
	{"config", "FILE", "pipeline configuration (YAML; docs/CONFIGURATION.md); omitted keys keep their defaults"},
	{"write-config", "FILE", "write the configuration in effect (defaults and --config) and exit"},
	{"paced", nullptr, "replay at real time (as a live device would deliver) instead of as fast as possible"},
	{"decoder", "NAME", "junction (default) or tesseract: overrides spotter.decoder"},
	{"models", "FILE", "junction-decoder models from `wayword train`: overrides spotter.models"},
	{"proposals", "SOURCE", "junctions (default), regions or both: word proposals from junction windows, extremal regions on the walls, or both; overrides spotter.proposals"},
	{"assume-walls", "LIST", "degrees, e.g. 0 or 0,77,-77: walls assumed where the depth shows none under a window (default: 0,77,-77, head-on and past the depth camera's grazing limit; none: no wall); overrides spotter.assumed_walls"},
	{"no-publish", nullptr, "do not publish over DDS (default: pose, detections and map on rt/wayword/...)"},
	{"prefix", "PREFIX", "DDS topic prefix (default rt/wayword)"},
	{"quiet", nullptr, "no progress line"},
	{"help", nullptr, "show this help"},
};

void writePose(std::FILE *out, Timestamp t, const Eigen::Isometry3d &T)
{
	const Eigen::Quaterniond q(T.rotation());
	std::fprintf(out, "%s %.6f %.6f %.6f %.9f %.9f %.9f %.9f\n", hal::formatTimestamp(t).c_str(), T.translation().x(), T.translation().y(),
		     T.translation().z(), q.x(), q.y(), q.z(), q.w());
}

/*
 * detections.txt, written on the publisher thread as words are accepted, and the
 * words kept for scoring the run against the true words where there are any.
 */
class DetectionWriter final : public pipeline::PipelineSink
{
public:
	explicit DetectionWriter(std::FILE *out) : out_(out) {}
	void onPose(Timestamp, const Eigen::Isometry3d &) override {}
	void onDetection(const mapping::WordObservation &d) override
	{
		std::fprintf(out_, "%s %s\n", hal::formatTimestamp(d.timestamp).c_str(), detectionFields(d.text.view(), d.score, d.quad).c_str());
		published_.push_back({d.timestamp, std::string(d.text.view()), d.quad, d.near_miss, d.tracked});
	}
	const std::vector<SpottedWord> &published() const { return published_; }
	void onLandmark(const pipeline::LandmarkState &) override { ++landmarkUpdates_; }
	void onMapComplete(Timestamp) override { ++maps_; }
	std::uint64_t landmarkUpdates() const { return landmarkUpdates_; }
	std::uint64_t maps() const { return maps_; }

private:
	std::FILE *out_;
	std::vector<SpottedWord> published_;
	std::uint64_t landmarkUpdates_ = 0, maps_ = 0;
};

struct Progress {
	bool quiet = false;
};

void showProgress(void *context, double streamSeconds, std::uint64_t frames, std::uint64_t detections)
{
	if (static_cast<Progress *>(context)->quiet)
		return;
	std::fprintf(stderr, "\rrun: %.0f s of the session, %llu frames spotted, %llu words accepted   ", streamSeconds,
		     static_cast<unsigned long long>(frames), static_cast<unsigned long long>(detections));
}

/* The 3-sigma bound of the VIO alone: its noise model composed along the keyframes, and the drift its rate gathers. */
std::vector<double> vioSigmaBounds(const mapping::TextMapper &mapper)
{
	std::vector<double> bounds;
	smoother::OdometryComposer composer(smoother::VariableType::kPose3);
	const auto keyframes = mapper.keyframes();
	double walked = 0.0;
	for (std::size_t k = 0; k < keyframes.size(); ++k) {
		if (k > 0) {
			const Eigen::Isometry3d relative = keyframes[k - 1].vio.inverse() * keyframes[k].vio;
			const Eigen::Quaterniond q(relative.rotation());
			(void)composer.add(smoother::pose3Value(relative.translation(), q),
					   mapping::vioRelativeCovariance(keyframes[k - 1].vio, keyframes[k].vio, mapper.config().vio, false));
			walked += relative.translation().norm();
		}
		const double drift = 2.0 * mapping::vioDriftVariance(mapper.config().vio, walked); /* two horizontal axes */
		bounds.push_back(k == 0 ? 0.0 : 3.0 * std::sqrt(composer.covariance().topLeftCorner<3, 3>().trace() + drift));
	}
	return bounds;
}

/* Every reading the mapper took or gated out, in the order it decided: why the map is what it is. */
bool writeAssociations(const std::string &path, const mapping::TextMapper &mapper)
{
	std::FILE *f = std::fopen(path.c_str(), "w");
	if (!f)
		return false;
	std::fprintf(f, "# the mapper's decision on each reading with depth, in the order taken\n"
			"# timestamp OUTCOME landmark TEXT mahalanobis2 x y z (camera frame, m)\n"
			"# OUTCOME: mapped, loop_closure, promoted (a candidate became the landmark), verified (a reading\n"
			"# the spotter refused for its score alone, inside the gate of this landmark of its word), rejected\n"
			"# (outside the gate of this landmark, the nearest of its text; the reading became a candidate)\n");
	for (const mapping::AssociationRecord &r : mapper.associations()) {
		const char *outcome = "mapped";
		switch (r.outcome) {
		case mapping::AssociationOutcome::kMapped: break;
		case mapping::AssociationOutcome::kLoopClosure: outcome = "loop_closure"; break;
		case mapping::AssociationOutcome::kPromoted: outcome = "promoted"; break;
		case mapping::AssociationOutcome::kRejected: outcome = "rejected"; break;
		case mapping::AssociationOutcome::kVerified: outcome = "verified"; break;
		}
		const mapping::TextLandmark &l = mapper.landmarks()[static_cast<std::size_t>(r.landmark)];
		std::fprintf(f, "%s %s %d %s %.3f %.4f %.4f %.4f\n", hal::formatTimestamp(r.timestamp).c_str(), outcome, r.landmark,
			     l.text.view().data(), static_cast<double>(r.mahalanobis2), static_cast<double>(r.point_camera.x()),
			     static_cast<double>(r.point_camera.y()), static_cast<double>(r.point_camera.z()));
	}
	return std::fclose(f) == 0;
}

} /* namespace */

int runCommand(const std::vector<std::string> &args)
{
	static const char *kUsage = "SOURCE --out DIR [--config FILE] [--paced] [--decoder junction|tesseract] [--proposals junctions|regions|both]";
	static const char *kDescription =
		"Runs text-SLAM on SOURCE, a replay directory or the simulated device ('sim:' or\n"
		"'sim:seed=3,laps=2'): the spotter, mapper and publisher threads of the pipeline, the\n"
		"device VIO corrected by text landmarks in the incremental smoother. Writes into DIR:\n"
		"trajectory.txt, odometry_used.txt, detections.txt, landmarks.txt, stats.json,\n"
		"associations.txt (the mapper's decision on each reading); where\n"
		"ground truth exists also report.txt, trajectory.svg (from above, with the landmarks)\n"
		"and error.svg (error over time with the smoother's 3-sigma bound); where the true\n"
		"words are known (words.txt, or the simulator), report.txt and stats.json also say\n"
		"how many of them were read, by the spotter alone and with the near misses the map\n"
		"verified, and spotting.svg shows each view of each sign over time and how it was\n"
		"read; with the true poses and signs too, by the incidence each sign was seen at\n"
		"(spotting_by_incidence.svg; docs/PIPELINE.md).";
	int exitCode = 0;
	const std::optional<CommandLine> line = parseCommand({"run", kUsage, kDescription, kRunOptions}, args, exitCode);
	if (!line)
		return exitCode;
	pipeline::PipelineConfig config;
	if (const auto path = line->value("config")) {
		Expected<pipeline::PipelineConfig> read = pipeline::readPipelineConfig(*path);
		if (!read) {
			std::fprintf(stderr, "wayword run: %s\n", read.status().toString().c_str());
			return 1;
		}
		config = std::move(*read);
	}
	if (const auto decoder = line->value("decoder"))
		config.decoder = *decoder;
	if (const auto models = line->value("models"))
		config.models = *models;
	if (const auto proposals = line->value("proposals"))
		config.proposals = *proposals;
	if (const auto walls = line->value("assume-walls"))
		config.assumed_walls = *walls;
	if (Status valid = pipeline::validatePipelineConfig(config); !valid) {
		std::fprintf(stderr, "wayword run: %s\n", valid.toString().c_str());
		return 2;
	}
	if (const auto path = line->value("write-config")) {
		Status written = pipeline::writePipelineConfig(*path, config);
		if (!written) {
			std::fprintf(stderr, "wayword run: %s\n", written.toString().c_str());
			return 1;
		}
		std::printf("wrote %s\n", path->c_str());
		return 0;
	}
	if (line->positional().size() != 1 || !line->value("out")) {
		std::fprintf(stderr, "wayword run: expected one SOURCE and --out DIR (see --help)\n");
		return 2;
	}
	std::string uri = line->positional()[0];
	const bool directory = std::filesystem::is_directory(uri);
	GroundTruth truth;
	std::vector<hal::WordTruth> trueWords; /* words.txt, where there is one */
	if (directory) {
		Expected<hal::ReplayDataset> dataset = hal::ReplayDataset::open(uri);
		if (!dataset) {
			std::fprintf(stderr, "wayword run: %s\n", dataset.status().toString().c_str());
			return 1;
		}
		truth.poses = dataset->groundTruth();
		truth.landmarks = dataset->landmarksGt();
		trueWords = dataset->words();
		uri = "replay:" + uri;
	}
	if (line->has("paced")) {
		if (uri.rfind("replay:", 0) != 0) {
			std::fprintf(stderr, "wayword run: --paced applies to replay directories (the simulator renders as fast as it can)\n");
			return 2;
		}
		uri += "?speed=1";
	}
	Expected<std::unique_ptr<hal::Source>> source = hal::openSource(uri);
	if (!source) {
		std::fprintf(stderr, "wayword run: %s\n", source.status().toString().c_str());
		return 1;
	}
	Expected<std::unique_ptr<pipeline::Pipeline>> created = pipeline::Pipeline::create(**source, config);
	if (!created) {
		std::fprintf(stderr, "wayword run: %s\n", created.status().toString().c_str());
		return 1;
	}
	pipeline::Pipeline &run = **created;
	if (const std::uint64_t notKept = run.spotter().decoder().modelsDroppedAtLoad(); notKept > 0)
		std::fprintf(stderr, "wayword run: %s: %llu models not kept: their word had more than spotter.max_models_per_word (%d) and keeps those that stand in best for the rest\n", config.models.c_str(),
			     static_cast<unsigned long long>(notKept), config.spotter.decoder.max_models_per_word);
	const std::string out = *line->value("out");
	std::filesystem::create_directories(out);
	std::FILE *detections = std::fopen((out + "/detections.txt").c_str(), "w");
	if (!detections) {
		std::fprintf(stderr, "wayword run: cannot write into %s\n", out.c_str());
		return 1;
	}
	std::fprintf(detections, "# words accepted by the spotter, and the readings it refused for their score that the map verified\n"
				 "# timestamp TEXT score u0 v0 u1 v1 u2 v2 u3 v3\n");
	Progress progress{line->has("quiet")};
	DetectionWriter writer(detections);
	run.addSink(&writer);
	/* DDS is optional for a run: without it the results are still written, and stats.json says why. */
	std::string ddsStatus = "off (--no-publish)";
#ifdef WAYWORD_HAVE_PUBSUB
	std::unique_ptr<DdsSink> dds;
	if (!line->has("no-publish")) {
		pubsub::PubsubConfig pubsubConfig;
		pubsubConfig.topic_prefix = line->value("prefix").value_or(pubsubConfig.topic_prefix);
		pubsubConfig.max_landmarks = config.mapper.max_landmarks;
		Expected<std::unique_ptr<pubsub::MapPublisher>> publisher = pubsub::MapPublisher::create(pubsubConfig);
		if (publisher) {
			dds = std::make_unique<DdsSink>(std::move(*publisher), config.mapper.max_landmarks);
			run.addSink(dds.get());
			ddsStatus = "publishing on domain " + std::to_string(dds->domain()) + ", " + pubsubConfig.topic_prefix + "/...";
		} else {
			ddsStatus = "unavailable: " + publisher.status().toString();
			std::fprintf(stderr, "wayword run: not publishing: %s (the results are still written)\n", publisher.status().toString().c_str());
		}
	}
#else
	if (!line->has("no-publish"))
		ddsStatus = "unavailable: this build has no Cyclone DDS";
#endif
	if (!progress.quiet)
		std::fprintf(stderr, "run: DDS %s\n", ddsStatus.c_str());
	const Status status = run.run(showProgress, &progress);
	std::fclose(detections);
	if (!progress.quiet)
		std::fprintf(stderr, "\n");
	if (!status) {
		std::fprintf(stderr, "wayword run: %s\n", status.toString().c_str());
		return 1;
	}
#ifdef WAYWORD_HAVE_SIM
	if (auto *sim = dynamic_cast<hal::sim::SimSource *>(source->get())) {
		truth.poses = sim->groundTruth();
		truth.landmarks = sim->landmarks();
		trueWords = sim->words();
	}
#endif
	const mapping::TextMapper &mapper = run.mapper();
	const auto frames = mapper.frames();

	std::FILE *trajectory = std::fopen((out + "/trajectory.txt").c_str(), "w");
	std::FILE *odometry = std::fopen((out + "/odometry_used.txt").c_str(), "w");
	std::FILE *landmarks = std::fopen((out + "/landmarks.txt").c_str(), "w");
	if (!trajectory || !odometry || !landmarks) {
		std::fprintf(stderr, "wayword run: cannot write into %s\n", out.c_str());
		return 1;
	}
	std::fprintf(trajectory, "# text-SLAM estimate of T_world_camera at every RGB frame\n# timestamp tx ty tz qx qy qz qw\n");
	std::fprintf(odometry, "# the VIO poses the run used, at the same times\n# timestamp tx ty tz qx qy qz qw\n");
	for (std::size_t i = 0; i < frames.size(); ++i) {
		writePose(trajectory, frames[i].timestamp, mapper.framePose(static_cast<int>(i)));
		writePose(odometry, frames[i].timestamp, frames[i].vio);
	}
	std::fprintf(landmarks, "# text landmarks: world position (m) and marginal variances (m^2)\n# id TEXT x y z sxx syy szz\n");
	for (const mapping::TextLandmark &l : mapper.landmarks()) {
		Eigen::Matrix3d covariance = Eigen::Matrix3d::Constant(std::nan(""));
		(void)mapper.landmarkCovariance(l.id, covariance);
		const Eigen::Vector3d p = mapper.landmarkPosition(l.id);
		std::fprintf(landmarks, "%d %s %.4f %.4f %.4f %.6g %.6g %.6g\n", l.id, l.text.view().data(), p.x(), p.y(), p.z(), covariance(0, 0),
			     covariance(1, 1), covariance(2, 2));
	}
	std::fclose(trajectory);
	std::fclose(odometry);
	std::fclose(landmarks);
	if (!writeAssociations(out + "/associations.txt", mapper)) {
		std::fprintf(stderr, "wayword run: cannot write into %s\n", out.c_str());
		return 1;
	}

	const pipeline::PipelineStats &s = run.stats();
	const mapping::MapperStats &ms = mapper.stats();
	const pipeline::TrackerStats &ts = run.trackerStats();
	const TrajectoryEvaluation te = evaluateTrajectory(mapper, truth);
	const MapEvaluation me = evaluateMap(mapper, truth, (*source)->info().lexicon);
	const long peakKiB = peakResidentKiB();
	std::vector<Timestamp> mappedFrames;
	for (const mapping::FrameRecord &f : frames)
		mappedFrames.push_back(f.timestamp);
	const hal::CameraIntrinsics rgbCamera = (*source)->info().calibration.rgb;
	const IncidenceOf incidenceOf = truth.empty() || truth.landmarks.empty() ? IncidenceOf{} : IncidenceOf([&](const hal::WordTruth &w) { return trueIncidence(truth, rgbCamera, w); });
	const SpottingEvaluation se = evaluateSpotting(writer.published(), trueWords, mappedFrames, 24.0, incidenceOf);

	std::FILE *stats = std::fopen((out + "/stats.json").c_str(), "w");
	if (!stats) {
		std::fprintf(stderr, "wayword run: cannot write into %s\n", out.c_str());
		return 1;
	}
	std::fprintf(stats, "{\n  \"source\": \"%s\",\n  \"decoder\": \"%s\",\n  \"proposals\": \"%s\",\n  \"wall_seconds\": %.3f,\n  \"stream_seconds\": %.3f,\n",
		     uri.c_str(), config.decoder.c_str(), config.proposals.c_str(), s.wall_seconds, s.stream_seconds);
	std::fprintf(stats, "  \"faster_than_real_time\": %.2f,\n  \"flow_control\": \"%s\",\n",
		     s.wall_seconds > 0 ? s.stream_seconds / s.wall_seconds : 0.0, s.flow_blocking ? "block" : "drop");
	std::fprintf(stats, "  \"stages\": {\n");
	writeStageTiming(stats, run.spotter().junctionTimer(), ",");
	writeStageTiming(stats, run.spotter().proposalTimer(), ",");
	writeStageTiming(stats, run.spotter().regionTimer(), ",");
	writeStageTiming(stats, run.spotter().decodeTimer(), ",");
	writeStageTiming(stats, run.spotTimer(), ",");
	writeStageTiming(stats, run.depthTimer(), ",");
	writeStageTiming(stats, run.trackTimer(), ",");
	writeStageTiming(stats, run.mapTimer(), ",");
	writeStageTiming(stats, mapper.updateTimer(), ",");
	writeStageTiming(stats, run.latencyTimer(), "");
	std::fprintf(stats, "  },\n  \"counts\": {\n");
	const std::pair<const char *, std::uint64_t> counts[] = {
		{"rgb_frames", s.rgb_frames}, {"depth_frames", s.depth_frames}, {"vio_poses", s.vio_poses}, {"vio_gaps", s.vio_gaps},
		{"spotted_frames", s.spotted_frames}, {"detections", s.detections},
		{"frames_without_depth", s.frames_without_depth}, {"frames_without_vio", s.frames_without_vio},
		{"frames_dropped_spotter", s.frames_dropped_spotter}, {"words_dropped", s.words_dropped},
		{"events_dropped", s.events_dropped}, {"updates_dropped", s.updates_dropped}, {"source_pool_drops", s.source_pool_drops},
		{"spot_failures", s.spot_failures}, {"words_no_depth", s.words_no_depth}, {"words_depth_edge", s.words_depth_edge},
		{"words_bad_quad", s.words_bad_quad}, {"mapper_errors", s.mapper_errors}, {"published_updates", s.published_updates},
		{"proposals_dropped_detections", run.spotter().dropped()},
		{"words_cut_by_frame", run.spotter().cutByFrame()}, {"words_too_narrow", run.spotter().tooNarrow()}, {"words_inside_longer", run.spotter().insideLonger()},
		{"words_occluded", run.spotter().occluded()}, {"near_misses", s.near_misses}, {"near_misses_no_point", s.near_misses_no_point},
		{"near_misses_verified", s.near_misses_verified}, {"near_misses_along_ray", ms.near_misses_along_ray}, {"near_misses_stale", ms.near_misses_stale},
		{"near_misses_dropped", run.spotter().nearMissesDropped()}, {"readings_refused_letter_count", run.spotter().decoder().refusedByLetterCount()},
		{"readings_refused_counter_example", run.spotter().decoder().refusedByCounterExample()},
		{"near_misses_accepted_by_verifier", run.spotter().decoder().acceptedByVerifier()},
		{"models_not_kept", run.spotter().decoder().modelsDroppedAtLoad()},
		{"tracked", s.tracked}, {"tracked_duplicates", s.tracked_duplicates}, {"tracker_reads", ts.reads}, {"tracker_read_forward", ts.read_forward}, {"tracker_read_back", ts.read_back},
		{"tracker_tracks_started", ts.tracks_started}, {"tracker_tracks_renewed", ts.tracks_renewed}, {"tracker_tracks_let_go", ts.tracks_let_go},
		{"tracker_seeds_without_plane", ts.seeds_without_plane}, {"tracker_seeds_on_remembered", ts.seeds_on_remembered}, {"tracker_seeds_refused", ts.seeds_refused}, {"tracker_off_frame", ts.off_frame}, {"tracker_occluded", ts.occluded}, {"tracker_readings_dropped", ts.readings_dropped},
		{"keyframes", ms.keyframes}, {"observations", ms.observations}, {"observations_without_point", ms.observations_without_point},
		{"observations_unknown_frame", ms.observations_unknown_frame}, {"measurements", ms.measurements},
		{"loop_closures", ms.loop_closures}, {"rejected_associations", ms.rejected_associations},
		{"duplicate_in_frame", ms.duplicate_in_frame}, {"candidates_created", ms.candidates_created},
		{"candidates_promoted", ms.candidates_promoted}, {"candidates_expired", ms.candidates_expired},
		{"candidates_evicted", ms.candidates_evicted}, {"candidates_excluded", ms.candidates_excluded}, {"promotions_deferred", ms.promotions_deferred}, {"candidate_readings_dropped", ms.candidate_readings_dropped}, {"landmarks", mapper.landmarks().size()}, {"vio_jumps", ms.vio_jumps},
		{"frames_over_capacity", ms.frames_over_capacity}, {"landmarks_over_capacity", ms.landmarks_over_capacity},
		{"log_over_capacity", ms.log_over_capacity}, {"smoother_errors", ms.smoother_errors},
		{"smoother_rejected_factors", mapper.smoother().stats().rejected_factors},
		{"smoother_peak_scalars", mapper.smoother().stats().peak_scalars}, {"smoother_relinearizations", mapper.smoother().stats().relinearizations},
	};
	for (std::size_t i = 0; i < std::size(counts); ++i)
		std::fprintf(stats, "    \"%s\": %llu%s\n", counts[i].first, static_cast<unsigned long long>(counts[i].second),
			     i + 1 < std::size(counts) ? "," : "");
	std::fprintf(stats, "  },\n");
	if (!truth.empty())
		std::fprintf(stats,
			     "  \"evaluation\": {\"ate_slam_m\": %.4f, \"ate_vio_m\": %.4f, \"ate_ratio\": %.3f, \"relative_error_slam\": %.4f, "
			     "\"relative_error_vio\": %.4f, \"signs\": %d, \"mapped_signs\": %d, \"duplicates\": %d, \"spurious\": %d, "
			     "\"median_landmark_error_m\": %.4f, \"wrong_loop_closures\": %d, \"reading_error_by_incidence\": [",
			     te.ate_slam, te.ate_vio, te.ate_vio > 0 ? te.ate_slam / te.ate_vio : 0.0, te.relative_slam, te.relative_vio, me.signs,
			     me.mapped_signs, me.duplicates, me.spurious, me.median_error, me.wrong_loop_closures);
	for (std::size_t b = 0; !truth.empty() && b < me.readings_by_incidence.size(); ++b) {
		const IncidenceBin &bin = me.readings_by_incidence[b];
		std::fprintf(stats, "%s{\"from_deg\": %.0f, \"to_deg\": %.0f, \"readings\": %d, \"median_m\": %.4f, \"p90_m\": %.4f, \"median_mahalanobis\": %.2f, \"p90_mahalanobis\": %.2f}",
			     b ? ", " : "", bin.from_deg, bin.to_deg, bin.readings, bin.median_error, bin.p90_error, bin.median_mahalanobis, bin.p90_mahalanobis);
	}
	if (!truth.empty())
		std::fprintf(stats, "]},\n");
	if (!trueWords.empty())
		std::fprintf(stats,
			     "  \"spotting\": {\"frames\": %d, \"words\": %d, \"recall_spotter\": %.4f, \"recall_with_map\": %.4f, "
			     "\"legible_words\": %d, \"legible_recall_spotter\": %.4f, \"legible_recall_with_map\": %.4f, "
			     "\"accepted\": %d, \"precision_accepted\": %.4f, \"near_misses_verified\": %d, \"precision_near_misses\": %.4f, "
			     "\"tracked\": %d, \"precision_tracked\": %.4f, \"precision_with_map\": %.4f",
			     se.frames, se.all.words, se.all.recallBySpotter(), se.all.recallWithMap(), se.legible.words, se.legible.recallBySpotter(),
			     se.legible.recallWithMap(), se.accepted, se.precisionAccepted(), se.near_misses, se.precisionNearMisses(), se.tracked,
			     se.precisionTracked(), se.precision());
	if (!trueWords.empty() && !se.by_incidence.empty()) {
		std::fprintf(stats, ", \"within_70_deg_words\": %d, \"within_70_deg_recall_spotter\": %.4f, \"within_70_deg_recall_with_map\": %.4f, \"recall_by_incidence\": [",
			     se.within_70_deg.words, se.within_70_deg.recallBySpotter(), se.within_70_deg.recallWithMap());
		for (std::size_t b = 0; b < se.by_incidence.size(); ++b) {
			const IncidenceRecall &bin = se.by_incidence[b];
			std::fprintf(stats, "%s{\"from_deg\": %.0f, \"to_deg\": %.0f, \"words\": %d, \"recall_spotter\": %.4f, \"recall_with_map\": %.4f}", b ? ", " : "",
				     bin.from_deg, bin.to_deg, bin.counts.words, bin.counts.recallBySpotter(), bin.counts.recallWithMap());
		}
		std::fprintf(stats, "]");
	}
	if (!trueWords.empty())
		std::fprintf(stats, "},\n");
	std::fprintf(stats, "  \"dds\": {\"status\": \"%s\"", ddsStatus.c_str());
#ifdef WAYWORD_HAVE_PUBSUB
	if (dds)
		std::fprintf(stats, ", \"poses\": %llu, \"detections\": %llu, \"maps\": %llu, \"write_errors\": %llu, \"landmarks_truncated\": %llu",
			     static_cast<unsigned long long>(dds->stats().poses), static_cast<unsigned long long>(dds->stats().detections),
			     static_cast<unsigned long long>(dds->stats().maps), static_cast<unsigned long long>(dds->stats().write_errors),
			     static_cast<unsigned long long>(dds->stats().landmarks_truncated));
#endif
	std::fprintf(stats, "},\n  \"peak_rss_kib\": %ld\n}\n", peakKiB);
	std::fclose(stats);

	std::printf("run: %llu frames in %.1f s (%.1fx real time), %llu words accepted, %zu landmarks, %llu loop closures, "
		    "%llu associations rejected by the gate\n",
		    static_cast<unsigned long long>(s.spotted_frames), s.wall_seconds, s.wall_seconds > 0 ? s.stream_seconds / s.wall_seconds : 0.0,
		    static_cast<unsigned long long>(s.detections), mapper.landmarks().size(), static_cast<unsigned long long>(ms.loop_closures),
		    static_cast<unsigned long long>(ms.rejected_associations));
	if (truth.empty()) {
		std::printf("run: results in %s (no ground truth: no report or plots)\n", out.c_str());
		return 0;
	}

	/* Pictures: the run from above (the paper's Fig. 8) and the error over time (Fig. 9). */
	SvgPlot top("Trajectories from above: VIO alone, text-SLAM, ground truth", "x (m)", "y (m)", true);
	SvgPlot::Points gt, vio, slam;
	for (const hal::VioPose &p : truth.poses)
		gt.emplace_back(p.T_world_camera.translation[0], p.T_world_camera.translation[1]);
	for (std::size_t i = 0; i < frames.size(); ++i) {
		vio.emplace_back(frames[i].vio.translation().x(), frames[i].vio.translation().y());
		const Eigen::Vector3d p = mapper.framePose(static_cast<int>(i)).translation();
		slam.emplace_back(p.x(), p.y());
	}
	top.addLine(gt, "#222222", 1.0, "ground truth");
	top.addLine(vio, "#3b7dd8", 1.0, "VIO alone");
	top.addLine(slam, "#e4572e", 1.2, "text-SLAM");
	SvgPlot::Points signs, mapped;
	for (const hal::LandmarkTruth &l : truth.landmarks)
		signs.emplace_back(l.position[0], l.position[1]);
	top.addMarkers(signs, "#222222", 5, "true signs", true);
	for (const mapping::TextLandmark &l : mapper.landmarks()) {
		const Eigen::Vector3d p = mapper.landmarkPosition(l.id);
		mapped.emplace_back(p.x(), p.y());
		top.addLabel(p.x(), p.y(), std::string(l.text.view()), "#a02c10");
	}
	top.addMarkers(mapped, "#e4572e", 3, "text landmarks");
	Status wroteTop = top.write(out + "/trajectory.svg");

	SvgPlot error("Position error over time, with 3-sigma bounds", "time (s)", "error (m)", false, 960, 420);
	SvgPlot::Points slamError, vioError, slamUpper, vioUpper, zeroSlam, zeroVio;
	const std::vector<double> vioBounds = vioSigmaBounds(mapper);
	const auto keyframes = mapper.keyframes();
	for (std::size_t k = 0; k < keyframes.size(); k += std::max<std::size_t>(1, keyframes.size() / 600)) {
		const double t = toSeconds(keyframes[k].timestamp - frames.front().timestamp);
		Eigen::Matrix3d covariance;
		if (mapper.keyframePositionCovariance(static_cast<int>(k), covariance)) {
			zeroSlam.emplace_back(t, 0.0);
			slamUpper.emplace_back(t, 3.0 * std::sqrt(covariance.trace()));
		}
		zeroVio.emplace_back(t, 0.0);
		vioUpper.emplace_back(t, vioBounds[k]);
	}
	for (const FrameError &f : te.frames)
		slamError.emplace_back(f.t, f.slam), vioError.emplace_back(f.t, f.vio);
	/*
	 * The VIO's bound holds a device's 1 % drift, far above what this VIO did; drawn whole,
	 * it would flatten both errors to the axis, so it is cut at 1.5 times the VIO's largest.
	 */
	const double vioCap = 1.5 * te.max_vio;
	bool capped = false;
	for (auto &point : vioUpper)
		if (vioCap > 0.0 && point.second > vioCap)
			point.second = vioCap, capped = true;
	error.addBand(zeroVio, vioUpper, "#3b7dd8", 0.15, capped ? "VIO 3-sigma, cut" : "VIO 3-sigma");
	error.addBand(zeroSlam, slamUpper, "#e4572e", 0.25, "text-SLAM 3-sigma");
	error.addLine(vioError, "#3b7dd8", 1.2, "VIO alone");
	error.addLine(slamError, "#e4572e", 1.2, "text-SLAM");
	Status wroteError = error.write(out + "/error.svg");
	/* How each view of each sign was read, over the walk: where the map's prior reads what the spotter refused. */
	Status wroteSpotting = Status::ok();
	if (!se.views.empty()) {
		SvgPlot reading("Each view of a sign (words >= 24 px) and how it was read", "t (s)", "sign (its word written at its first view)", false, 1200, 720);
		const std::vector<std::string> &lexicon = (*source)->info().lexicon;
		SvgPlot::Points unread, bySpotter, byMap, byTracker;
		std::vector<bool> labelled(lexicon.size(), false);
		for (const ViewOutcome &v : se.views) {
			const auto word = std::find(lexicon.begin(), lexicon.end(), v.text);
			const double row = static_cast<double>(word - lexicon.begin());
			const double t = toSeconds(v.timestamp - frames.front().timestamp);
			(v.read == ViewOutcome::Read::kBySpotter ? bySpotter
			 : v.read == ViewOutcome::Read::kByMap   ? byMap
			 : v.read == ViewOutcome::Read::kByTracker ? byTracker
								   : unread)
				.emplace_back(t, row);
			if (word != lexicon.end() && !labelled[static_cast<std::size_t>(row)]) {
				labelled[static_cast<std::size_t>(row)] = true;
				reading.addLabel(t, row, v.text, "#444444");
			}
		}
		reading.addMarkers(unread, "#9a9a9a", 2.0, "not read", true);
		reading.addMarkers(bySpotter, "#3b7dd8", 2.0, "read by the spotter");
		reading.addMarkers(byMap, "#e4572e", 2.5, "verified by the map");
		reading.addMarkers(byTracker, "#2a9d5c", 2.5, "read by the tracker");
		wroteSpotting = reading.write(out + "/spotting.svg");
	}
	/* Recall against the incidence the sign was seen at: where reading gives out as a wall turns away. */
	Status wroteIncidence = Status::ok();
	if (!se.by_incidence.empty()) {
		SvgPlot curve("Words >= 24 px read, by the incidence their sign was seen at", "incidence (degrees off the sign's normal)",
			      "share of views (5-degree bins)", false, 960, 480);
		const std::vector<IncidenceRecall> bins = recallByIncidence(se.views, 5.0);
		int fullest = 0;
		for (const IncidenceRecall &b : bins)
			fullest = std::max(fullest, b.counts.words);
		SvgPlot::Points bySpotter, withMap, views;
		for (const IncidenceRecall &b : bins) {
			const double centre = 0.5 * (b.from_deg + b.to_deg);
			views.emplace_back(centre, fullest > 0 ? static_cast<double>(b.counts.words) / fullest : 0.0);
			if (b.counts.words < 10) /* too few to draw a share from */
				continue;
			bySpotter.emplace_back(centre, b.counts.recallBySpotter());
			withMap.emplace_back(centre, b.counts.recallWithMap());
		}
		curve.addLine(views, "#9a9a9a", 1.0, "views (peak " + std::to_string(fullest) + " = 1)");
		curve.addLine(bySpotter, "#3b7dd8", 1.6, "read by the spotter");
		curve.addLine(withMap, "#e4572e", 1.6, "with the map");
		curve.addMarkers(withMap, "#e4572e", 2.5, "");
		wroteIncidence = curve.write(out + "/spotting_by_incidence.svg");
	}

	std::FILE *report = std::fopen((out + "/report.txt").c_str(), "w");
	if (!report || !wroteTop || !wroteError || !wroteSpotting || !wroteIncidence) {
		std::fprintf(stderr, "wayword run: cannot write into %s\n", out.c_str());
		return 1;
	}
	const TimingSummary latency = run.latencyTimer().summary(), spot = run.spotTimer().summary(), map = run.mapTimer().summary();
	std::string incidenceLines;
	for (const IncidenceBin &bin : me.readings_by_incidence) {
		char text[160];
		std::snprintf(text, sizeof text, "    %2.0f-%2.0f degrees       %5d readings, %.3f / %.3f, whitened %.2f / %.2f\n", bin.from_deg, bin.to_deg,
			      bin.readings, bin.median_error, bin.p90_error, bin.median_mahalanobis, bin.p90_mahalanobis);
		incidenceLines += text;
	}
	std::string spottingLines;
	if (!trueWords.empty()) {
		char text[768];
		std::snprintf(text, sizeof text,
			      "  true words >= 24 px   %d in %d frames: read %.3f by the spotter, %.3f with the map's near misses and the tracker\n"
			      "  of those, legible     %d (>= 12 px a letter): %.3f, %.3f\n"
			      "  precision             accepted %.3f (%d of %d), near misses verified %.3f (%d of %d), tracked %.3f (%d of %d), together %.3f\n",
			      se.all.words, se.frames, se.all.recallBySpotter(), se.all.recallWithMap(), se.legible.words, se.legible.recallBySpotter(),
			      se.legible.recallWithMap(), se.precisionAccepted(), se.accepted_right, se.accepted, se.precisionNearMisses(), se.near_misses_right,
			      se.near_misses, se.precisionTracked(), se.tracked_right, se.tracked, se.precision());
		spottingLines = text;
		if (!se.by_incidence.empty()) {
			std::snprintf(text, sizeof text, "  by the sign's incidence (the true pose; read by the spotter, with the map and the tracker)\n");
			spottingLines += text;
			for (const IncidenceRecall &bin : se.by_incidence) {
				std::snprintf(text, sizeof text, "    %2.0f-%2.0f degrees       %5d words, %.3f, %.3f\n", bin.from_deg, bin.to_deg, bin.counts.words,
					      bin.counts.recallBySpotter(), bin.counts.recallWithMap());
				spottingLines += text;
			}
			std::snprintf(text, sizeof text, "  within 70 degrees      %d words: %.3f, %.3f\n", se.within_70_deg.words, se.within_70_deg.recallBySpotter(),
				      se.within_70_deg.recallWithMap());
			spottingLines += text;
		}
	}
	std::fprintf(report,
		     "Wayword run report\n==================\nsource            %s\ndecoder           %s, proposals from %s\n"
		     "session           %.1f s, %llu RGB frames, run in %.1f s (%.1fx real time)\n\n"
		     "Trajectory (position error against ground truth, m)\n"
		     "                  ATE (RMS)   last third   max      relative error (eq. 1)\n"
		     "  VIO alone       %8.3f   %8.3f   %8.3f   %10.4f\n"
		     "  text-SLAM       %8.3f   %8.3f   %8.3f   %10.4f\n"
		     "  ratio           %8.3f\n\n"
		     "Map\n  signs of the lexicon   %d, mapped %d, duplicate landmarks %d, spurious landmarks %d\n"
		     "  landmark error         median %.3f m, max %.3f m\n"
		     "  loop closures          %d (wrong: %d), associations rejected by the gate: %llu\n"
		     "  candidates             %llu started, %llu mapped, %llu expired unconfirmed, %llu misreadings of a mapped sign\n"
		     "  readings' error by the wall's incidence (the true pose; median / 90th percentile, m; whitened by each reading's covariance, 1.54 / 2.50 if it is right)\n%s\n"
		     "Spotter\n  words accepted         %llu in %llu frames; %llu without depth, %llu on depth edges\n"
		     "  near misses            %llu handed to the map, %llu verified by a landmark of their word; %llu readings passed by their word's verifier instead\n%s\n"
		     "Timing (ms: median / p99 / max)\n"
		     "  spot a frame           %.2f / %.2f / %.2f\n"
		     "  map a frame or words   %.2f / %.2f / %.2f\n"
		     "  frame to map published %.2f / %.2f / %.2f\n\n"
		     "Drops: frames %llu, words %llu, events %llu, updates %llu, pool %llu\n"
		     "Peak resident memory: %.1f MiB\n",
		     uri.c_str(), config.decoder.c_str(), config.proposals.c_str(), s.stream_seconds, static_cast<unsigned long long>(s.rgb_frames),
		     s.wall_seconds, s.wall_seconds > 0 ? s.stream_seconds / s.wall_seconds : 0.0, te.ate_vio, te.late_vio, te.max_vio, te.relative_vio,
		     te.ate_slam, te.late_slam, te.max_slam, te.relative_slam, te.ate_vio > 0 ? te.ate_slam / te.ate_vio : 0.0, me.signs,
		     me.mapped_signs, me.duplicates, me.spurious, me.median_error, me.max_error, me.loop_closures, me.wrong_loop_closures,
		     static_cast<unsigned long long>(ms.rejected_associations), static_cast<unsigned long long>(ms.candidates_created),
		     static_cast<unsigned long long>(ms.candidates_promoted), static_cast<unsigned long long>(ms.candidates_expired),
		     static_cast<unsigned long long>(ms.candidates_excluded), incidenceLines.c_str(), static_cast<unsigned long long>(s.detections), static_cast<unsigned long long>(s.spotted_frames),
		     static_cast<unsigned long long>(s.words_no_depth), static_cast<unsigned long long>(s.words_depth_edge),
		     static_cast<unsigned long long>(s.near_misses), static_cast<unsigned long long>(s.near_misses_verified),
		     static_cast<unsigned long long>(run.spotter().decoder().acceptedByVerifier()), spottingLines.c_str(), spot.median_ms,
		     spot.p99_ms, spot.max_ms, map.median_ms, map.p99_ms, map.max_ms, latency.median_ms, latency.p99_ms, latency.max_ms,
		     static_cast<unsigned long long>(s.frames_dropped_spotter), static_cast<unsigned long long>(s.words_dropped),
		     static_cast<unsigned long long>(s.events_dropped), static_cast<unsigned long long>(s.updates_dropped),
		     static_cast<unsigned long long>(s.source_pool_drops), static_cast<double>(peakKiB) / 1024.0);
	std::fclose(report);
	std::printf("run: ATE text-SLAM %.3f m, VIO alone %.3f m (ratio %.2f); %d of %d signs mapped, %d duplicates, %d spurious, "
		    "median landmark error %.3f m, %d wrong loop closures\n",
		    te.ate_slam, te.ate_vio, te.ate_vio > 0 ? te.ate_slam / te.ate_vio : 0.0, me.mapped_signs, me.signs, me.duplicates, me.spurious,
		    me.median_error, me.wrong_loop_closures);
	if (!trueWords.empty() && se.all.words > 0)
		std::printf("run: %d true words >= 24 px: read %.3f by the spotter, %.3f with the map's near misses; precision %.3f of %d words published\n",
			    se.all.words, se.all.recallBySpotter(), se.all.recallWithMap(), se.precision(), se.published());
	else if (!trueWords.empty())
		std::printf("run: no true word >= 24 px in the frames mapped: no reading score\n");
	if (se.within_70_deg.words > 0)
		std::printf("run: %d of them seen within 70 degrees of head-on: read %.3f by the spotter, %.3f with the map\n", se.within_70_deg.words,
			    se.within_70_deg.recallBySpotter(), se.within_70_deg.recallWithMap());
	std::printf("run: results, report.txt, trajectory.svg and error.svg%s%s in %s\n", se.views.empty() ? "" : ", spotting.svg",
		    se.by_incidence.empty() ? "" : ", spotting_by_incidence.svg", out.c_str());
	return 0;
}

} /* namespace wayword::app */
