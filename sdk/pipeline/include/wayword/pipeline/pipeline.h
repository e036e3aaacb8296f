#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "wayword/core/stage_timer.h"
#include "wayword/core/status.h"
#include "wayword/geometry/pinhole_camera.h"
#include "wayword/hal/source.h"
#include "wayword/textspot/wall_rectifier.h"
#include "wayword/mapping/text_mapper.h"
#include "wayword/pipeline/pipeline_config.h"

namespace wayword::pipeline {

/* A HAL pose (translation, Hamilton quaternion x y z w) as an Eigen transform. */
Eigen::Isometry3d toIsometry(const hal::Pose &pose);
/* Gravity's direction in the camera frame of a VIO pose T_world_camera (the VIO world is gravity-aligned, z up). */
Eigen::Vector3d gravityInCamera(const Eigen::Isometry3d &T_world_camera);

/* The pose at t between a (at ta) and b (at tb): linear in translation, slerp in rotation; clamped to [ta, tb]. */
Eigen::Isometry3d interpolatePose(Timestamp ta, const Eigen::Isometry3d &a, Timestamp tb, const Eigen::Isometry3d &b, Timestamp t);

/*
 * The frame's motion blur: how far (px, image x and y) a point `depth` metres ahead of
 * the camera moves in the image over an exposure of `exposure` seconds centred on the
 * frame, with the camera moving as it did from VIO pose a (at ta) to b (at tb), held
 * constant (turn rate and speed). (0, 0) when tb <= ta.
 */
Eigen::Vector2d motionStreak(Timestamp ta, const Eigen::Isometry3d &a, Timestamp tb, const Eigen::Isometry3d &b, double exposure, double fx, double fy,
			     double depth = 3.0);

/* A HAL camera calibration as the geometry's camera model. */
geometry::PinholeCamera cameraOf(const hal::CameraIntrinsics &intrinsics);
/* A HAL 4x4 row-major transform as an Eigen transform. */
Eigen::Isometry3d transformOf(const hal::Transform4 &m);
/* The spotter's wall rectifier for a device's calibration (RGB, depth, T_rgb_depth). */
textspot::WallRectifier makeRectifier(const hal::Calibration &calibration, const geometry::WordPointConfig &depth, const textspot::RectifierConfig &config = {});

/* A landmark as publishers see it. */
struct LandmarkState {
	int id = -1;
	int word = -1;
	mapping::WordText text;
	Eigen::Vector3d position = Eigen::Vector3d::Zero();   /* world, m */
	Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero(); /* m^2 */
	int observations = 0;
	Timestamp last_seen = 0;
};

/*
 * PipelineSink: where the publisher thread delivers the live results (a DDS
 * publisher, a recorder, a test). All calls come from the publisher thread, in
 * order; a sink must not block for long (it delays later updates, never the
 * camera: the publisher queue drops the oldest update when full, counted).
 */
class PipelineSink
{
public:
	virtual ~PipelineSink() = default;
	/* The camera pose of an RGB frame (best estimate when the frame was mapped). */
	virtual void onPose(Timestamp timestamp, const Eigen::Isometry3d &T_world_camera) = 0;
	/* One accepted word of a frame, or a near miss the map verified (detection.near_miss). */
	virtual void onDetection(const mapping::WordObservation &detection) = 0;
	/* A landmark's new state; a batch of them ends with onMapComplete. */
	virtual void onLandmark(const LandmarkState &landmark) = 0;
	/* Every landmark of the map has been sent (after a change): the map is whole. */
	virtual void onMapComplete(Timestamp timestamp) = 0;
};

struct PipelineStats {
	std::uint64_t rgb_frames = 0;
	std::uint64_t depth_frames = 0;
	std::uint64_t vio_poses = 0;
	std::uint64_t vio_gaps = 0;               /* VIO silent for longer than vio.max_gap */
	std::uint64_t frames_without_depth = 0;   /* spotted, but no word gets a 3D point */
	std::uint64_t frames_without_vio = 0;     /* mapped with the last VIO pose (a VIO gap) */
	std::uint64_t frames_dropped_spotter = 0; /* frame queue full: oldest dropped */
	std::uint64_t words_dropped = 0;          /* word queue full: oldest dropped */
	std::uint64_t events_dropped = 0;         /* event queue full: oldest dropped */
	std::uint64_t updates_dropped = 0;        /* publish queue full: oldest dropped */
	std::uint64_t source_pool_drops = 0;      /* the source had no free frame buffer */
	std::uint64_t spotted_frames = 0;
	std::uint64_t detections = 0;
	std::uint64_t spot_failures = 0;          /* frames the spotter could not take (size, format) */
	std::uint64_t words_no_depth = 0;
	std::uint64_t words_depth_edge = 0;
	std::uint64_t words_bad_quad = 0;
	std::uint64_t near_misses = 0;            /* refused readings handed to the map to verify */
	std::uint64_t near_misses_no_point = 0;   /* of those, without a 3D point (not verifiable) */
	std::uint64_t near_misses_verified = 0;   /* of those, verified by a landmark of their word: published as detections */
	std::uint64_t tracked = 0;                /* signs read by the tracker where the spotter did not (SignTracker): published as detections */
	std::uint64_t tracked_duplicates = 0;     /* tracker readings where a word of theirs was published already (a verified near miss): not published */
	std::uint64_t mapper_errors = 0;
	std::uint64_t published_updates = 0;
	bool flow_blocking = false;               /* the source waited for the spotter (replay) */
	double wall_seconds = 0.0;
	double stream_seconds = 0.0;              /* device time the source covered */
};

/*
 * Pipeline: the whole of text-SLAM on one source. A source thread reads the HAL
 * source, pairs each RGB frame with its depth frame and its VIO pose; the spotter
 * thread finds the lexicon's words and their 3D points; the mapper thread keeps
 * the TextMapper (keyframes, association, loop closures, smoother); the publisher
 * thread hands poses, detections and landmark updates to the sinks. Each stage is
 * a PinnedThread on its configured core, and stages talk through SpscQueues that
 * drop the oldest element when full and count it. All buffers are allocated in
 * create().
 *
 * Thread contract: create(), run(), the accessors after run() returned, and
 * requestStop() (from any thread, e.g. a signal handler's watcher) on the owner.
 * Ownership: the pipeline does not own the source or the sinks; both must outlive
 * run(). It owns the mapper, whose final state the accessors expose.
 */
class Pipeline
{
public:
	static Expected<std::unique_ptr<Pipeline>> create(hal::Source &source, const PipelineConfig &config);
	~Pipeline();
	Pipeline(const Pipeline &) = delete;
	Pipeline &operator=(const Pipeline &) = delete;

	/* Adds a sink before run(); the pipeline does not own it. */
	void addSink(PipelineSink *sink);
	/*
	 * Runs until the source ends (or requestStop), then drains every queue and
	 * re-linearises the map once. progress (optional) is called from the source
	 * thread about every second with the device time reached and the frames spotted
	 * and words accepted so far.
	 */
	using Progress = void (*)(void *context, double stream_seconds, std::uint64_t spotted_frames, std::uint64_t detections);
	Status run(Progress progress = nullptr, void *context = nullptr);
	void requestStop() { stop_.store(true, std::memory_order_relaxed); }

	const mapping::TextMapper &mapper() const;
	const PipelineStats &stats() const { return stats_; }
	const PipelineConfig &config() const { return config_; }
	const StageTimer &spotTimer() const { return spotTimer_; }
	const StageTimer &depthTimer() const { return depthTimer_; }
	const StageTimer &mapTimer() const { return mapTimer_; }
	const StageTimer &trackTimer() const { return trackTimer_; }
	/* The tracker's counts (valid after run()). */
	const TrackerStats &trackerStats() const;
	/* Frame entering the pipeline -> its landmarks handed to the sinks (wall time). */
	const StageTimer &latencyTimer() const { return latencyTimer_; }
	const textspot::TextSpotter &spotter() const;

private:
	struct Impl;
	explicit Pipeline(std::unique_ptr<Impl> impl, const PipelineConfig &config);
	std::unique_ptr<Impl> impl_;
	PipelineConfig config_;
	PipelineStats stats_;
	std::atomic<bool> stop_{false};
	StageTimer spotTimer_{"spot", 4096}, depthTimer_{"depth", 4096}, mapTimer_{"map", 4096}, trackTimer_{"track", 4096}, latencyTimer_{"frame_to_published", 4096};
};

} /* namespace wayword::pipeline */
