#include "wayword/pipeline/pipeline.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <variant>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "wayword/core/clock.h"
#include "wayword/core/fixed_vector.h"
#include "wayword/core/spsc_queue.h"
#include "wayword/core/thread.h"
#include "wayword/geometry/word_point.h"
#include "wayword/textspot/placement_check.h"

namespace wayword::pipeline {

namespace {

constexpr int kMaxWordsPerFrame = 64;
/* Published words the mapper thread remembers to keep a tracked reading from repeating one: a few frames' worth. */
constexpr std::size_t kRecentPublished = 512;
constexpr int kMaxPendingTicks = 32;
constexpr Duration kDepthPairing = 100'000'000; /* a depth frame up to 100 ms after its RGB frame */

/* Source -> mapper: an RGB frame's time and its VIO pose, or the end of the stream. */
struct SourceEvent {
	enum class Kind : std::uint8_t { kFrame, kEnd } kind = Kind::kFrame;
	Timestamp timestamp = 0;
	Eigen::Isometry3d vio = Eigen::Isometry3d::Identity();
	bool vio_gap = false; /* interpolated across a gap longer than vio.max_gap */
};

/* Source -> spotter: a frame with its depth frame (when one came). */
struct FrameJob {
	hal::RgbFrame rgb;
	hal::DepthFrame depth;
	bool has_depth = false;
	/* Gravity in the RGB camera frame from the latest VIO pose (the scene priors' vertical); the image's down before any. */
	Eigen::Vector3d down_rgb = Eigen::Vector3d(0, 1, 0);
	/* The motion blur (px) over the exposure, from the VIO segment around the frame (or the last before it); zero: none known. */
	Eigen::Vector2f streak = Eigen::Vector2f::Zero();
	bool streak_bracketed = false; /* from the VIO poses either side of the frame's time */
	/* T_world_camera at the frame's time: the VIO poses either side interpolated (vio_bracketed), else the latest. */
	Eigen::Isometry3d vio = Eigen::Isometry3d::Identity();
	bool has_vio = false, vio_bracketed = false;
	Timestamp entered = 0; /* wall clock when the source delivered it */
};

/* Spotter -> mapper: the accepted words of one frame, then its near misses, then (not for the mapper) the tracker's readings. */
struct FrameWords {
	Timestamp timestamp = 0;
	Timestamp entered = 0;
	int count = 0;   /* words [0, count): for the mapper */
	int tracked = 0; /* words [count, count + tracked): the tracker's, of this frame or kept ones, published as they are */
	std::array<mapping::WordObservation, kMaxWordsPerFrame> words;
};

/* Mapper -> publisher. */
struct PublishMessage {
	enum class Kind : std::uint8_t { kPose, kDetection, kLandmark, kMapComplete } kind = Kind::kPose;
	Timestamp timestamp = 0;
	Timestamp entered = 0;
	Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
	mapping::WordObservation detection;
	LandmarkState landmark;
};


/* The ray through a quad's centre (unit, camera frame) and the angle from it to the farthest corner. */
void rayOf(const geometry::PinholeCamera &camera, const std::array<float, 8> &quad, Eigen::Vector3d &ray, double &radius)
{
	const auto rayAt = [&](double u, double v) {
		const Eigen::Vector2d n = camera.undistortPixel(Eigen::Vector2d(u, v));
		return Eigen::Vector3d(n.x(), n.y(), 1.0).normalized();
	};
	double u = 0.0, v = 0.0;
	for (std::size_t c = 0; c < 4; ++c)
		u += 0.25 * static_cast<double>(quad[2 * c]), v += 0.25 * static_cast<double>(quad[2 * c + 1]);
	ray = rayAt(u, v);
	radius = 0.0;
	for (std::size_t c = 0; c < 4; ++c)
		radius = std::max(radius, std::acos(std::clamp(ray.dot(rayAt(static_cast<double>(quad[2 * c]), static_cast<double>(quad[2 * c + 1]))), -1.0, 1.0)));
}

/* One writer, any readers: a counter bumped by its stage thread. */
void bump(std::uint64_t &counter) { __atomic_store_n(&counter, __atomic_load_n(&counter, __ATOMIC_RELAXED) + 1, __ATOMIC_RELAXED); }

} /* namespace */

geometry::PinholeCamera cameraOf(const hal::CameraIntrinsics &in)
{
	geometry::PinholeCamera camera;
	camera.width = in.width, camera.height = in.height;
	camera.fx = in.fx, camera.fy = in.fy, camera.cx = in.cx, camera.cy = in.cy;
	camera.distortion = in.distortion;
	return camera;
}

Eigen::Isometry3d transformOf(const hal::Transform4 &m)
{
	Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
	for (int r = 0; r < 3; ++r)
		for (int c = 0; c < 4; ++c)
			T.matrix()(r, c) = m[static_cast<std::size_t>(4 * r + c)];
	return T;
}

textspot::WallRectifier makeRectifier(const hal::Calibration &calibration, const geometry::WordPointConfig &depth, const textspot::RectifierConfig &config)
{
	return textspot::WallRectifier(cameraOf(calibration.rgb), cameraOf(calibration.depth), transformOf(calibration.T_rgb_depth), depth, config);
}

Eigen::Isometry3d toIsometry(const hal::Pose &pose)
{
	Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
	T.linear() = Eigen::Quaterniond(pose.rotation[3], pose.rotation[0], pose.rotation[1], pose.rotation[2]).normalized().toRotationMatrix();
	T.translation() = Eigen::Vector3d(pose.translation[0], pose.translation[1], pose.translation[2]);
	return T;
}

Eigen::Vector3d gravityInCamera(const Eigen::Isometry3d &T_world_camera)
{
	return T_world_camera.rotation().transpose() * Eigen::Vector3d(0, 0, -1);
}

Eigen::Isometry3d interpolatePose(Timestamp ta, const Eigen::Isometry3d &a, Timestamp tb, const Eigen::Isometry3d &b, Timestamp t)
{
	if (tb <= ta)
		return b;
	const double s = std::clamp(static_cast<double>(t - ta) / static_cast<double>(tb - ta), 0.0, 1.0);
	Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
	T.linear() = Eigen::Quaterniond(a.rotation()).slerp(s, Eigen::Quaterniond(b.rotation())).toRotationMatrix();
	T.translation() = (1.0 - s) * a.translation() + s * b.translation();
	return T;
}

Eigen::Vector2d motionStreak(Timestamp ta, const Eigen::Isometry3d &a, Timestamp tb, const Eigen::Isometry3d &b, double exposure, double fx, double fy,
			     double depth)
{
	if (tb <= ta)
		return Eigen::Vector2d::Zero();
	/* b's camera in a's frame, then that motion over a time s: the turn scaled along its axis, the move along its line. */
	const Eigen::Isometry3d step = a.inverse() * b;
	const Eigen::AngleAxisd turn(step.rotation());
	const double dt = static_cast<double>(tb - ta) * 1e-9;
	const Eigen::Vector3d point(0.0, 0.0, depth);
	const auto seenAt = [&](double s) {
		const Eigen::Matrix3d R = Eigen::AngleAxisd(turn.angle() * s / dt, turn.axis()).toRotationMatrix();
		const Eigen::Vector3d X = R.transpose() * (point - step.translation() * (s / dt));
		return Eigen::Vector2d(fx * X.x() / X.z(), fy * X.y() / X.z());
	};
	return seenAt(0.5 * exposure) - seenAt(-0.5 * exposure);
}

/* A quad grown about its centre by `across` of its width each side and `up` of its height above and below. */
std::array<float, 8> grown(const std::array<float, 8> &q, float across, float up)
{
	const float cx = 0.25f * (q[0] + q[2] + q[4] + q[6]), cy = 0.25f * (q[1] + q[3] + q[5] + q[7]);
	std::array<float, 8> g = q;
	const float sx = 1.0f + 2.0f * across, sy = 1.0f + 2.0f * up;
	for (int k = 0; k < 4; ++k) {
		g[static_cast<std::size_t>(2 * k)] = cx + (q[static_cast<std::size_t>(2 * k)] - cx) * sx;
		g[static_cast<std::size_t>(2 * k + 1)] = cy + (q[static_cast<std::size_t>(2 * k + 1)] - cy) * sy;
	}
	return g;
}

/* The tracker a pipeline runs: config.tracker, its words kept off the frame's edge as the spotter's are. */
TrackerConfig trackerConfigOf(const PipelineConfig &config)
{
	TrackerConfig tracker = config.tracker;
	tracker.reader.frame_margin = config.spotter.frame_margin;
	return tracker;
}

struct Pipeline::Impl {
	hal::Source &source;
	textspot::TextSpotter spotter;
	geometry::PinholeCamera rgbCamera;
	geometry::WordPointEstimator points;
	textspot::WallRectifier rectifier;
	bool rectify = true;
	mapping::TextMapper mapper;
	SignTracker tracker;
	std::unique_ptr<SpscQueue<FrameJob>> frames;
	std::unique_ptr<SpscQueue<FrameWords>> words;
	std::unique_ptr<SpscQueue<SourceEvent>> events;
	std::unique_ptr<SpscQueue<PublishMessage>> updates;
	std::vector<PipelineSink *> sinks;
	FixedVector<Eigen::Matrix3d> covariances;
	cv::Mat gray;
	bool block = false;
	Status sourceError;

	Impl(hal::Source &s, const PipelineConfig &config)
		: source(s), spotter(s.info().lexicon, spotterConfigOf(config)), rgbCamera(cameraOf(s.info().calibration.rgb)),
		  points(cameraOf(s.info().calibration.rgb), cameraOf(s.info().calibration.depth),
			 transformOf(s.info().calibration.T_rgb_depth), config.depth),
		  rectifier(makeRectifier(s.info().calibration, config.depth, rectifierConfigOf(config))), rectify(config.rectify != 0), mapper(config.mapper),
		  tracker(cameraOf(s.info().calibration.rgb), cameraOf(s.info().calibration.depth), transformOf(s.info().calibration.T_rgb_depth), s.info().lexicon.size(), config.spotter.junctions.max_width, config.spotter.junctions.max_height, trackerConfigOf(config)),
		  covariances(static_cast<std::size_t>(config.mapper.max_landmarks)),
		  gray(config.spotter.junctions.max_height, config.spotter.junctions.max_width, CV_8UC1)
	{
		for (int i = 0; i < config.mapper.max_landmarks; ++i)
			(void)covariances.push_back(Eigen::Matrix3d::Zero());
	}
};

Expected<std::unique_ptr<Pipeline>> Pipeline::create(hal::Source &source, const PipelineConfig &config)
{
	WAYWORD_RETURN_IF_ERROR(validatePipelineConfig(config));
	const hal::SourceInfo &info = source.info();
	if (!info.has_odometry)
		return makeError(StatusCode::kFailedPrecondition, info.uri, ": the source has no VIO (odometry.txt): text-SLAM needs it");
	if (info.lexicon.empty())
		return makeError(StatusCode::kFailedPrecondition, info.uri, ": the source has no lexicon (lexicon.txt): nothing to spot");
	if (info.calibration.rgb.width > config.spotter.junctions.max_width || info.calibration.rgb.height > config.spotter.junctions.max_height)
		return makeError(StatusCode::kInvalidArgument, info.uri, ": RGB frames of ", info.calibration.rgb.width, "x",
				 info.calibration.rgb.height, " exceed the spotter's ", config.spotter.junctions.max_width, "x",
				 config.spotter.junctions.max_height);
	if (config.spotter.max_detections + config.spotter.max_near_misses + config.tracker.max_readings > kMaxWordsPerFrame)
		return makeError(StatusCode::kOutOfRange, "spotter.max_detections + spotter.max_near_misses + tracker.max_readings: at most ", kMaxWordsPerFrame, " a frame");
	auto impl = std::make_unique<Impl>(source, config);
	if (!config.models.empty())
		WAYWORD_RETURN_IF_ERROR(impl->spotter.decoder().loadModels(config.models));
	WAYWORD_RETURN_IF_ERROR(impl->tracker.setModels(impl->spotter.decoder().signReaders()));
	if (config.decoder == "tesseract") {
#ifdef WAYWORD_HAVE_TESSERACT
		WAYWORD_RETURN_IF_ERROR(impl->spotter.useTesseract());
#else
		return makeError(StatusCode::kUnavailable, "spotter.decoder: tesseract: this build has the junction decoder only");
#endif
	}
	const OverflowPolicy drop = OverflowPolicy::kDropOldest;
	Expected<std::unique_ptr<SpscQueue<FrameJob>>> frames = SpscQueue<FrameJob>::create(static_cast<std::size_t>(config.stages.frame_queue), drop);
	Expected<std::unique_ptr<SpscQueue<FrameWords>>> words = SpscQueue<FrameWords>::create(static_cast<std::size_t>(config.stages.word_queue), drop);
	Expected<std::unique_ptr<SpscQueue<SourceEvent>>> events = SpscQueue<SourceEvent>::create(static_cast<std::size_t>(config.stages.event_queue), drop);
	Expected<std::unique_ptr<SpscQueue<PublishMessage>>> updates =
		SpscQueue<PublishMessage>::create(static_cast<std::size_t>(config.stages.publish_queue), drop);
	if (!frames || !words || !events || !updates)
		return makeError(StatusCode::kInvalidArgument, "stages: a queue capacity is out of range");
	impl->frames = std::move(*frames);
	impl->words = std::move(*words);
	impl->events = std::move(*events);
	impl->updates = std::move(*updates);
	const bool paced = info.uri.find("speed=") != std::string::npos && info.uri.find("speed=0") == std::string::npos;
	const bool replay = info.uri.rfind("replay:", 0) == 0 || info.uri.rfind("sim:", 0) == 0;
	impl->block = config.flow_control == "block" || (config.flow_control == "auto" && replay && !paced);
	return std::unique_ptr<Pipeline>(new Pipeline(std::move(impl), config));
}

Pipeline::Pipeline(std::unique_ptr<Impl> impl, const PipelineConfig &config) : impl_(std::move(impl)), config_(config)
{
	stats_.flow_blocking = impl_->block;
}

Pipeline::~Pipeline() = default;

void Pipeline::addSink(PipelineSink *sink) { impl_->sinks.push_back(sink); }

const mapping::TextMapper &Pipeline::mapper() const { return impl_->mapper; }
const textspot::TextSpotter &Pipeline::spotter() const { return impl_->spotter; }
const TrackerStats &Pipeline::trackerStats() const { return impl_->tracker.stats(); }

Status Pipeline::run(Progress progress, void *context)
{
	Impl &m = *impl_;
	const Timestamp wallStart = MonotonicClock::now();

	/* Pushes with the configured flow control: a replay may wait, a device never does. */
	auto push = [this, &m](auto &queue, auto &&value, std::uint64_t &dropped) {
		if (m.block)
			while (queue.sizeApprox() >= queue.capacity() && !stop_.load(std::memory_order_relaxed))
				sleepUntil(MonotonicClock::now() + 200'000);
		if (queue.push(std::move(value)) == PushResult::kPushedDroppedOldest)
			bump(dropped);
	};

	auto sourceBody = [&] {
		std::optional<FrameJob> pending;
		std::array<Timestamp, kMaxPendingTicks> ticks{};
		int tickCount = 0;
		bool haveVio = false, havePrevious = false;
		Timestamp vioTime = 0, previousTime = 0, firstTime = -1, lastTime = 0;
		Eigen::Isometry3d vio = Eigen::Isometry3d::Identity(), previous = Eigen::Isometry3d::Identity();
		Timestamp nextProgress = MonotonicClock::now() + kNanosecondsPerSecond;
		const double exposure = config_.deblur_exposure_ms * 1e-3;
		auto streakOver = [&](Timestamp ta, const Eigen::Isometry3d &a, Timestamp tb, const Eigen::Isometry3d &b) -> Eigen::Vector2f {
			if (exposure <= 0.0)
				return Eigen::Vector2f::Zero();
			return motionStreak(ta, a, tb, b, exposure, m.rgbCamera.fx, m.rgbCamera.fy).cast<float>();
		};

		auto emitTick = [&](Timestamp t, bool fallback) {
			SourceEvent event;
			event.timestamp = t;
			if (!haveVio) {
				bump(stats_.frames_without_vio);
				return; /* nothing to place it with: the frame cannot be mapped */
			}
			if (fallback) {
				bump(stats_.frames_without_vio);
				event.vio = vio;
			} else {
				event.vio = havePrevious ? interpolatePose(previousTime, previous, vioTime, vio, t) : vio;
				event.vio_gap = havePrevious && t > previousTime &&
						toSeconds(vioTime - previousTime) > config_.mapper.vio.max_gap;
			}
			push(*m.events, std::move(event), stats_.events_dropped);
		};
		auto flushTicks = [&](Timestamp now, bool all) {
			int kept = 0;
			for (int i = 0; i < tickCount; ++i) {
				const Timestamp t = ticks[static_cast<std::size_t>(i)];
				if (haveVio && vioTime >= t)
					emitTick(t, false);
				else if (all || now - t > static_cast<Duration>(config_.mapper.vio.max_gap * 1e9) || kept == kMaxPendingTicks - 1)
					emitTick(t, true);
				else
					ticks[static_cast<std::size_t>(kept++)] = t;
			}
			tickCount = kept;
		};
		auto flushJob = [&] {
			if (!pending)
				return;
			if (!pending->has_depth)
				bump(stats_.frames_without_depth);
			push(*m.frames, std::move(*pending), stats_.frames_dropped_spotter);
			pending.reset();
		};

		hal::Sample sample;
		while (!stop_.load(std::memory_order_relaxed)) {
			Status status = m.source.next(sample);
			if (status.code() == StatusCode::kEndOfStream)
				break;
			if (!status) {
				m.sourceError = std::move(status);
				break;
			}
			const Timestamp t = hal::sampleTimestamp(sample);
			if (firstTime < 0)
				firstTime = t;
			lastTime = std::max(lastTime, t);
			if (auto *pose = std::get_if<hal::VioPose>(&sample)) {
				bump(stats_.vio_poses);
				if (haveVio && toSeconds(pose->timestamp - vioTime) > config_.mapper.vio.max_gap)
					bump(stats_.vio_gaps);
				previous = vio, previousTime = vioTime, havePrevious = haveVio;
				vio = toIsometry(pose->T_world_camera), vioTime = pose->timestamp, haveVio = true;
				if (pending && !pending->vio_bracketed && havePrevious && previousTime <= pending->rgb.timestamp && pending->rgb.timestamp <= vioTime) {
					pending->vio = interpolatePose(previousTime, previous, vioTime, vio, pending->rgb.timestamp);
					pending->has_vio = pending->vio_bracketed = true;
				}
				if (pending && !pending->streak_bracketed && havePrevious && previousTime <= pending->rgb.timestamp &&
				    pending->rgb.timestamp <= vioTime) {
					pending->streak = streakOver(previousTime, previous, vioTime, vio);
					pending->streak_bracketed = true;
				}
				flushTicks(t, false);
			} else if (auto *rgb = std::get_if<hal::RgbFrame>(&sample)) {
				bump(stats_.rgb_frames);
				flushJob();
				flushTicks(t, false);
				if (tickCount < kMaxPendingTicks)
					ticks[static_cast<std::size_t>(tickCount++)] = rgb->timestamp;
				FrameJob job;
				job.rgb = std::move(*rgb);
				if (haveVio) {
					job.down_rgb = gravityInCamera(vio);
					job.vio = vio, job.has_vio = true;
				}
				if (havePrevious)
					job.streak = streakOver(previousTime, previous, vioTime, vio);
				job.entered = MonotonicClock::now();
				pending = std::move(job);
			} else if (auto *depth = std::get_if<hal::DepthFrame>(&sample)) {
				bump(stats_.depth_frames);
				if (pending && !pending->has_depth && depth->timestamp >= pending->rgb.timestamp &&
				    depth->timestamp - pending->rgb.timestamp <= kDepthPairing) {
					pending->depth = std::move(*depth);
					pending->has_depth = true;
					flushJob();
				}
			}
			if (progress && MonotonicClock::now() >= nextProgress) {
				nextProgress = MonotonicClock::now() + kNanosecondsPerSecond;
				progress(context, toSeconds(lastTime - firstTime), __atomic_load_n(&stats_.spotted_frames, __ATOMIC_RELAXED),
					 __atomic_load_n(&stats_.detections, __ATOMIC_RELAXED));
			}
		}
		flushJob();
		flushTicks(lastTime, true);
		stats_.source_pool_drops = m.source.stats().frames_dropped_pool_empty;
		stats_.stream_seconds = firstTime >= 0 ? toSeconds(lastTime - firstTime) : 0.0;
		SourceEvent end;
		end.kind = SourceEvent::Kind::kEnd;
		push(*m.events, std::move(end), stats_.events_dropped);
		m.events->close();
		m.frames->close();
	};

	/* A lexicon word read at a quad, as the mapper and publishers take it (no point yet: depth is looked up by the caller). */
	auto fillWord = [&m](mapping::WordObservation &word, Timestamp timestamp, int index, float score, const std::array<float, 8> &quad) {
		word = mapping::WordObservation{};
		word.timestamp = timestamp;
		word.word = index;
		word.text.assign(m.spotter.lexicon()[static_cast<std::size_t>(index)]);
		word.score = score;
		word.quad = quad;
		rayOf(m.rgbCamera, quad, word.ray_camera, word.ray_radius);
	};

	auto spotterBody = [&] {
		FrameJob job;
		FrameWords out;
		for (;;) {
			const PopResult r = m.frames->popWait(job, 50'000'000);
			if (r == PopResult::kClosed)
				break;
			if (r == PopResult::kTimeout)
				continue;
			const hal::RgbFrame &rgb = job.rgb;
			out.timestamp = rgb.timestamp;
			out.entered = job.entered;
			out.count = 0;
			out.tracked = 0;
			bool ok = rgb.width <= m.gray.cols && rgb.height <= m.gray.rows && rgb.buffer &&
				  (rgb.format == hal::PixelFormat::kBgr8 || rgb.format == hal::PixelFormat::kGray8);
			cv::Mat view;
			if (ok) {
				view = m.gray(cv::Rect(0, 0, rgb.width, rgb.height));
				if (rgb.format == hal::PixelFormat::kBgr8)
					cv::cvtColor(cv::Mat(rgb.height, rgb.width, CV_8UC3, rgb.buffer.data(), rgb.strideBytes()), view, cv::COLOR_BGR2GRAY);
				else
					cv::Mat(rgb.height, rgb.width, CV_8UC1, rgb.buffer.data(), rgb.strideBytes()).copyTo(view);
				StageTimer::Scope timed(spotTimer_);
				m.rectifier.setDepth({job.has_depth ? job.depth.pixels() : nullptr, job.depth.width, job.depth.height, job.depth.scale});
				m.rectifier.setDown(job.down_rgb);
				m.spotter.setMotionStreak(job.streak.x(), job.streak.y());
				ok = m.rectify ? m.spotter.spot(view, &m.rectifier) : m.spotter.spot(view);
			}
			if (!ok) {
				bump(stats_.spot_failures);
				job = FrameJob{};
				continue;
			}
			bump(stats_.spotted_frames);
			const geometry::DepthImageView depth{job.has_depth ? job.depth.pixels() : nullptr, job.depth.width, job.depth.height,
							     job.depth.scale};
			const bool tracking = m.tracker.active() && job.has_vio;
			if (tracking) {
				StageTimer::Scope timed(trackTimer_);
				m.tracker.beginFrame(view, rgb.timestamp, job.vio, depth);
			}
			{ /* the depth lookups alone, not the wait for the mapper's queue */
				StageTimer::Scope timed(depthTimer_);
				const auto observe = [&](const textspot::Detection &d, bool nearMiss) {
					if (out.count == kMaxWordsPerFrame)
						return;
					mapping::WordObservation &word = out.words[static_cast<std::size_t>(out.count++)];
					fillWord(word, rgb.timestamp, d.word, d.score, d.quad);
					word.near_miss = nearMiss;
					geometry::WordPoint point;
					switch (m.points.estimate(d.quad.data(), depth, point)) {
					case geometry::WordPointOutcome::kOk:
						word.has_point = true;
						word.point_camera = point.point_camera;
						word.covariance = point.covariance;
						if (tracking && !nearMiss) {
							/* A word too small for a plane of its own: the wall around it (the quad grown) gives the normal. */
							if (point.normal_camera.isZero()) {
								geometry::WordPoint around;
								if (m.points.estimate(grown(d.quad, 1.0f, 1.0f).data(), depth, around) == geometry::WordPointOutcome::kOk)
									point.normal_camera = around.normal_camera;
							}
							m.tracker.accepted(d.word, d.quad, &point.point_camera, &point.normal_camera);
						}
						break;
					case geometry::WordPointOutcome::kNoDepth: bump(nearMiss ? stats_.near_misses_no_point : stats_.words_no_depth); break;
					case geometry::WordPointOutcome::kDepthEdge: bump(nearMiss ? stats_.near_misses_no_point : stats_.words_depth_edge); break;
					case geometry::WordPointOutcome::kBadQuad: bump(nearMiss ? stats_.near_misses_no_point : stats_.words_bad_quad); break;
					}
					if (tracking && !nearMiss && !word.has_point)
						m.tracker.accepted(d.word, d.quad, nullptr, nullptr);
					bump(nearMiss ? stats_.near_misses : stats_.detections);
				};
				for (const textspot::Detection &d : m.spotter.detections())
					observe(d, false);
				for (const textspot::Detection &d : m.spotter.nearMisses())
					observe(d, true);
			}
			if (tracking) {
				StageTimer::Scope timed(trackTimer_);
				m.tracker.finishFrame();
				for (const TrackedReading &reading : m.tracker.readings()) {
					if (out.count + out.tracked == kMaxWordsPerFrame)
						break;
					mapping::WordObservation &word = out.words[static_cast<std::size_t>(out.count + out.tracked++)];
					fillWord(word, reading.timestamp, reading.word, 1.0f / (1.0f + std::exp(-reading.logit)), reading.quad);
					word.tracked = true;
				}
			}
			job = FrameJob{}; /* the frame buffers go back to the source's pools now */
			push(*m.words, std::move(out), stats_.words_dropped);
		}
		m.words->close();
	};

	auto publish = [&](PublishMessage &&message) { push(*m.updates, std::move(message), stats_.updates_dropped); };

	auto mapperBody = [&] {
		FrameWords words;
		SourceEvent event;
		bool haveWords = false, sourceEnded = false, wordsEnded = false;
		Timestamp lastFrame = -1;
		auto handleEvent = [&](const SourceEvent &e) {
			if (e.kind == SourceEvent::Kind::kEnd) {
				sourceEnded = true;
				return;
			}
			StageTimer::Scope timed(mapTimer_);
			if (!m.mapper.addFrame(e.timestamp, e.vio, e.vio_gap) || !m.mapper.update())
				bump(stats_.mapper_errors);
			lastFrame = e.timestamp;
			if (!m.mapper.frames().empty() && m.mapper.frames().back().timestamp == e.timestamp) {
				PublishMessage pose;
				pose.kind = PublishMessage::Kind::kPose;
				pose.timestamp = e.timestamp;
				pose.pose = m.mapper.framePose(static_cast<int>(m.mapper.frames().size()) - 1);
				publish(std::move(pose));
			}
		};
		std::array<mapping::ObservationFate, kMaxWordsPerFrame> fates{};
		/* The words published lately, so that a tracked reading of a word read there already (a near miss the map verified) is not published twice. */
		struct Published {
			Timestamp timestamp = 0;
			int word = -1;
			std::array<float, 8> quad{};
		};
		std::array<Published, kRecentPublished> recent{};
		std::size_t recentNext = 0;
		auto publishedAlready = [&](const mapping::WordObservation &o) {
			return std::any_of(recent.begin(), recent.end(), [&](const Published &p) {
				return p.word == o.word && p.timestamp == o.timestamp && textspot::boxOverlap(p.quad, o.quad) > 0.3f;
			});
		};
		auto publishDetection = [&](const FrameWords &w, int i) {
			const mapping::WordObservation &o = w.words[static_cast<std::size_t>(i)];
			recent[recentNext] = Published{o.timestamp, o.word, o.quad};
			recentNext = (recentNext + 1) % recent.size();
			PublishMessage detection;
			detection.kind = PublishMessage::Kind::kDetection;
			detection.timestamp = w.timestamp;
			detection.detection = w.words[static_cast<std::size_t>(i)];
			publish(std::move(detection));
		};
		auto handleWords = [&](const FrameWords &w) {
			StageTimer::Scope timed(mapTimer_);
			/* Accepted words are shown at once; a near miss only once the map verified it. */
			for (int i = 0; i < w.count; ++i)
				if (!w.words[static_cast<std::size_t>(i)].near_miss)
					publishDetection(w, i);
			if (!m.mapper.addObservations({w.words.data(), static_cast<std::size_t>(w.count)}, fates) || !m.mapper.update())
				bump(stats_.mapper_errors);
			for (int i = 0; i < w.count; ++i)
				if (w.words[static_cast<std::size_t>(i)].near_miss && fates[static_cast<std::size_t>(i)] == mapping::ObservationFate::kVerified) {
					bump(stats_.near_misses_verified);
					publishDetection(w, i);
				}
			for (int i = w.count; i < w.count + w.tracked; ++i) {
				if (publishedAlready(w.words[static_cast<std::size_t>(i)])) {
					bump(stats_.tracked_duplicates);
					continue;
				}
				bump(stats_.tracked);
				publishDetection(w, i);
			}
			const std::span<const int> changed = m.mapper.takeChangedLandmarks();
			if (changed.empty())
				return;
			for (const int id : changed)
				if (!m.mapper.landmarkCovariance(id, m.covariances[static_cast<std::size_t>(id)]))
					bump(stats_.mapper_errors);
			/* The whole map: a loop closure moves landmarks that were not measured now. */
			for (const mapping::TextLandmark &l : m.mapper.landmarks()) {
				PublishMessage message;
				message.kind = PublishMessage::Kind::kLandmark;
				message.timestamp = w.timestamp;
				LandmarkState &s = message.landmark;
				s.id = l.id, s.word = l.word, s.text = l.text, s.observations = l.observations, s.last_seen = l.last_seen;
				s.position = m.mapper.landmarkPosition(l.id);
				s.covariance = m.covariances[static_cast<std::size_t>(l.id)];
				publish(std::move(message));
			}
			PublishMessage complete;
			complete.kind = PublishMessage::Kind::kMapComplete;
			complete.timestamp = w.timestamp;
			complete.entered = w.entered;
			publish(std::move(complete));
		};
		for (;;) {
			if (!haveWords && !wordsEnded) {
				const PopResult r = m.words->popWait(words, sourceEnded ? 50'000'000 : 0);
				if (r == PopResult::kPopped)
					haveWords = true;
				else if (r == PopResult::kClosed)
					wordsEnded = true;
			}
			if (haveWords && (lastFrame >= words.timestamp || sourceEnded)) {
				handleWords(words);
				haveWords = false;
				continue;
			}
			if (!sourceEnded) {
				const PopResult r = m.events->popWait(event, 2'000'000);
				if (r == PopResult::kPopped)
					handleEvent(event);
				else if (r == PopResult::kClosed)
					sourceEnded = true;
				continue;
			}
			if (wordsEnded && !haveWords)
				break;
		}
		m.updates->close();
	};

	auto publisherBody = [&] {
		PublishMessage message;
		for (;;) {
			const PopResult r = m.updates->popWait(message, 50'000'000);
			if (r == PopResult::kClosed)
				break;
			if (r == PopResult::kTimeout)
				continue;
			bump(stats_.published_updates);
			for (PipelineSink *sink : m.sinks) {
				switch (message.kind) {
				case PublishMessage::Kind::kPose: sink->onPose(message.timestamp, message.pose); break;
				case PublishMessage::Kind::kDetection: sink->onDetection(message.detection); break;
				case PublishMessage::Kind::kLandmark: sink->onLandmark(message.landmark); break;
				case PublishMessage::Kind::kMapComplete: sink->onMapComplete(message.timestamp); break;
				}
			}
			if (message.kind == PublishMessage::Kind::kMapComplete)
				latencyTimer_.record(MonotonicClock::now() - message.entered);
		}
	};

	const StageConfig &s = config_.stages;
	Expected<PinnedThread> publisher = PinnedThread::start({"ww-publish", s.publisher_core}, publisherBody);
	if (!publisher)
		return publisher.status();
	Expected<PinnedThread> mapperThread = PinnedThread::start({"ww-mapper", s.mapper_core}, mapperBody);
	if (!mapperThread) {
		m.updates->close();
		return mapperThread.status();
	}
	Expected<PinnedThread> spotterThread = PinnedThread::start({"ww-spotter", s.spotter_core}, spotterBody);
	if (!spotterThread) {
		m.words->close();
		m.events->close();
		return spotterThread.status();
	}
	Expected<PinnedThread> sourceThread = PinnedThread::start({"ww-source", s.source_core}, sourceBody);
	if (!sourceThread) {
		m.frames->close();
		m.events->close();
		return sourceThread.status();
	}
	sourceThread->join();
	spotterThread->join();
	mapperThread->join();
	publisher->join();
	Status finished = m.mapper.finish();
	stats_.wall_seconds = toSeconds(MonotonicClock::now() - wallStart);
	if (!m.sourceError)
		return m.sourceError;
	return finished;
}

} /* namespace wayword::pipeline */
