#pragma once

#include <cstdint>
#include <memory>
#include <span>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "wayword/core/clock.h"
#include "wayword/core/fixed_vector.h"
#include "wayword/core/stage_timer.h"
#include "wayword/core/status.h"
#include "wayword/mapping/vio_noise.h"
#include "wayword/mapping/word_observation.h"
#include "wayword/smoother/incremental_smoother.h"

namespace wayword::mapping {

struct MapperConfig {
	/* Capacities (everything is allocated from these at construction). */
	/*
	 * Sized for an hour of walking: the default 10-minute session peaks at 1600
	 * keyframes and 0.36 M scalars of the square-root factor (docs/RESULTS.md).
	 */
	int max_frames = 18000;     /* RGB frames whose poses the run keeps (an hour at 5 Hz) */
	int max_keyframes = 6000;
	int max_landmarks = 512;
	int max_candidates = 128;   /* words seen too few times to be mapped yet */
	int max_factors = 48000;
	std::size_t smoother_nonzeros = std::size_t{1} << 21;
	int max_association_log = 65536;

	/* Keyframes: a new one after this much motion or time. */
	double keyframe_distance = 0.3; /* m */
	double keyframe_angle = 0.15;   /* rad */
	double keyframe_interval = 1.0; /* s */
	VioNoiseModel vio;

	/* Data association. */
	double gate_chi2 = 11.34;          /* Mahalanobis gate: chi2 with 3 dof at 99 % */
	double max_association_distance = 5.0; /* m: candidates further away are not even tested */
	double candidate_radius = 0.5;     /* m: a repeated reading of a new word within this joins it */
	/*
	 * m: two signs are never this close, so a candidate of another text this near a
	 * landmark read more often, or with its latest reading inside that landmark's gate
	 * (the pose drifted since), is a misreading of that sign (OUR read inside FOUR) and
	 * is not mapped; two texts confirmed this close in one frame wait until one is read
	 * more often. 0: all of it off.
	 */
	double exclusion_radius = 0.1;
	double candidate_timeout = 10.0;   /* s: a candidate not seen again for this long is dropped */
	int confirm_observations = 3;      /* readings (in distinct frames) before a word is mapped */
	double loop_closure_gap = 20.0;    /* s: re-reading a landmark unseen this long closes a loop */
	double text_match_coverage = 0.6;  /* free OCR strings: LCS coverage (the second paper) */
	double observation_huber = 2.0;    /* sigmas: robust kernel on landmark measurements */
	double frame_offset_sigma = 0.005; /* m: VIO between a frame and its keyframe */
	/*
	 * 1: near misses (WordObservation::near_miss) the map verified inside a landmark's
	 * gate are also measurements of it (and then none closes a loop); 0: they are only
	 * reported, a word verified for the user. Measured, they made the default
	 * session's map a little worse (ATE 0.013 -> 0.014 m; docs/RESULTS.md), and the
	 * loop rule then costs recall (0.710 -> 0.678): the readings the decoder is least
	 * sure of frame their word worst.
	 */
	int near_miss_measurements = 0;

	smoother::SmootherOptions smoother;
};

/* A mapped text landmark. */
struct TextLandmark {
	int id = -1;
	int word = -1;
	WordText text;
	int variable = -1;            /* the Point3 in the smoother */
	int observations = 0;         /* times read (a candidate keeps at most its first 8 readings as factors) */
	Timestamp first_seen = 0;
	Timestamp last_seen = 0;
	int loop_closures = 0;
};

/* One RGB frame the mapper has seen: its keyframe and the VIO from there. */
struct FrameRecord {
	Timestamp timestamp = 0;
	int keyframe = -1;
	Eigen::Isometry3d vio = Eigen::Isometry3d::Identity();        /* T_world_camera from the VIO */
	Eigen::Isometry3d T_keyframe_frame = Eigen::Isometry3d::Identity();
};

struct KeyframeRecord {
	Timestamp timestamp = 0;
	int variable = -1;
	int drift_variable = -1; /* the VIO's drift rate from here to the next keyframe (Point3); -1: not modelled */
	int frame = -1;
	Eigen::Isometry3d vio = Eigen::Isometry3d::Identity();
};

enum class AssociationOutcome : std::uint8_t {
	kMapped,          /* a measurement of an existing landmark */
	kLoopClosure,     /* the same, after the landmark was not seen for loop_closure_gap */
	kPromoted,        /* a candidate reached confirm_observations and became a landmark */
	kRejected,        /* same text nearby but outside the gate: landmark is the nearest such, in Mahalanobis terms */
	kVerified,        /* a near miss inside the gate of a landmark of its word (a measurement with config.near_miss_measurements) */
};

/* A measurement that went into the map (or was gated out of it), for evaluation and the map's history. */
struct AssociationRecord {
	Timestamp timestamp = 0;
	int landmark = -1;
	AssociationOutcome outcome = AssociationOutcome::kMapped;
	float mahalanobis2 = 0.0f;
	Eigen::Vector3f point_camera = Eigen::Vector3f::Zero();
	Eigen::Matrix3f covariance_camera = Eigen::Matrix3f::Zero(); /* the reading's own, as the spotter gave it (m^2) */
};

/* What became of each observation handed to addObservations. */
enum class ObservationFate : std::uint8_t {
	kNoPoint,      /* no depth, or its frame was never announced: counted, not mapped */
	kMeasured,     /* a measurement of a landmark (a loop closure among them) */
	kCandidate,    /* joined or started a candidate: not mapped yet */
	kDuplicate,    /* a second reading of one landmark in one frame: dropped */
	kVerified,     /* a near miss inside the gate of a landmark of its word */
	kUnverified,   /* a near miss on no landmark of its word (measured ones: or one unseen for loop_closure_gap): dropped */
};

struct MapperStats {
	std::uint64_t frames = 0;
	std::uint64_t keyframes = 0;
	std::uint64_t observations = 0;          /* every observation handed in */
	std::uint64_t observations_without_point = 0; /* no depth: counted, not mapped */
	std::uint64_t observations_unknown_frame = 0; /* for a frame never announced (or out of capacity) */
	std::uint64_t measurements = 0;          /* landmark factors added */
	std::uint64_t loop_closures = 0;
	std::uint64_t rejected_associations = 0; /* same text nearby, but outside the gate */
	std::uint64_t duplicate_in_frame = 0;    /* a second reading of one landmark in one frame */
	std::uint64_t near_misses = 0;           /* near misses handed in for an announced frame */
	std::uint64_t near_misses_verified = 0;  /* inside the gate of a landmark of their word */
	std::uint64_t near_misses_stale = 0;     /* measured near misses refused: their landmark was unseen for loop_closure_gap (they close no loop) */
	std::uint64_t near_misses_along_ray = 0; /* of the verified, without a point: a landmark of their word lies inside their quad's ray cone */
	std::uint64_t candidates_created = 0;
	std::uint64_t candidates_promoted = 0;
	std::uint64_t candidates_expired = 0;    /* never confirmed: false positives, mostly */
	std::uint64_t candidates_evicted = 0;    /* pushed out by a full candidate pool */
	std::uint64_t candidates_excluded = 0;   /* on a landmark of another text read more often: a misreading */
	std::uint64_t promotions_deferred = 0;   /* confirmed, but another text read as often at the same place */
	std::uint64_t candidate_readings_dropped = 0; /* readings of a promoted candidate beyond the ones it keeps (kMaxPending) */
	std::uint64_t vio_jumps = 0;             /* steps or gaps beyond the noise model's limits */
	std::uint64_t frames_over_capacity = 0;
	std::uint64_t landmarks_over_capacity = 0;
	std::uint64_t log_over_capacity = 0;
	std::uint64_t smoother_errors = 0;
};

/*
 * TextMapper: text-SLAM on top of the device VIO (the first paper's section IV.C,
 * with the second paper's association rules).
 *
 * Every RGB frame is announced in time order with its VIO pose (addFrame). After
 * enough motion a frame becomes a keyframe, a Pose3 in the smoother tied to the
 * previous one by the VIO's relative pose; other frames keep their VIO offset from
 * their keyframe, so that a session of hours keeps a bounded graph. Word
 * observations of any announced frame may come later and in any order
 * (addObservations). Each one is associated with a landmark of the same text
 * (lexicon index, or the second paper's OCR rule for free text) only if the
 * Mahalanobis distance of the measurement, under the smoother's joint marginal of
 * the keyframe and the landmark, passes the gate; the best passing landmark wins. A
 * word that matches no landmark starts a candidate, which is mapped only after
 * confirm_observations consistent readings, so isolated false positives never enter
 * the graph. Two signs with the same text stay two landmarks: only the gate decides.
 *
 * Thread contract: thread-bound (the mapper thread). Ownership: owns the smoother
 * and every buffer, all allocated in the constructor; addFrame and addObservations
 * do not allocate (tests count).
 */
class TextMapper
{
public:
	explicit TextMapper(const MapperConfig &config = {});
	~TextMapper();
	TextMapper(const TextMapper &) = delete;
	TextMapper &operator=(const TextMapper &) = delete;

	/*
	 * The next RGB frame, in time order, with the VIO's T_world_camera at its time.
	 * vio_gap: the pose was bridged over a VIO outage, so the step is trusted like a jump.
	 */
	Status addFrame(Timestamp timestamp, const Eigen::Isometry3d &vio_T_world_camera, bool vio_gap = false);
	/*
	 * Words of an announced frame; other frames' words may have come in between.
	 * `fates`, when given (as long as observations, or shorter), receives what became of each.
	 */
	Status addObservations(std::span<const WordObservation> observations, std::span<ObservationFate> fates = {});
	/* Folds what was added into the estimate (one smoother update). */
	Status update();
	/* A final re-linearisation of everything (end of a run). */
	Status finish();

	/* The latest estimate of frame i's T_world_camera. */
	Eigen::Isometry3d framePose(int frame) const;
	Eigen::Isometry3d keyframePose(int keyframe) const;
	/* The VIO's drift rate at the latest keyframe (m per m walked, world frame); zero where it is not modelled (vio.drift_rate_sigma 0). */
	Eigen::Vector3d vioDriftRate() const;
	/* Marginal covariance of a keyframe's position (world frame, m^2). */
	Status keyframePositionCovariance(int keyframe, Eigen::Matrix3d &out) const;
	Eigen::Vector3d landmarkPosition(int landmark) const;
	Status landmarkCovariance(int landmark, Eigen::Matrix3d &out) const;

	std::span<const FrameRecord> frames() const { return {frames_.data(), frames_.size()}; }
	std::span<const KeyframeRecord> keyframes() const { return {keyframes_.data(), keyframes_.size()}; }
	std::span<const TextLandmark> landmarks() const { return {landmarks_.data(), landmarks_.size()}; }
	std::span<const AssociationRecord> associations() const { return {log_.data(), log_.size()}; }
	const MapperStats &stats() const { return stats_; }
	const smoother::IncrementalSmoother &smoother() const { return *smoother_; }
	const StageTimer &updateTimer() const { return updateTimer_; }
	const MapperConfig &config() const { return config_; }
	/* Landmarks changed since the last call (ids), for publishers; clears the list. */
	std::span<const int> takeChangedLandmarks();

private:
	struct Measurement {
		int keyframe = -1;
		Eigen::Vector3d point_keyframe = Eigen::Vector3d::Zero();
		Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();
		Timestamp timestamp = 0;
		Eigen::Vector3f point_camera = Eigen::Vector3f::Zero();
		Eigen::Matrix3f covariance_camera = Eigen::Matrix3f::Zero();
	};
	static constexpr int kMaxPending = 8;
	struct Candidate {
		bool live = false;
		int word = -1;
		WordText text;
		Eigen::Vector3d sum_world = Eigen::Vector3d::Zero();
		int count = 0;
		Timestamp last_seen = 0;
		Timestamp last_frame = -1;
		bool deferred = false; /* tied with another text at its place in this round of promotions */
		Measurement pending[kMaxPending];
	};

	int findFrame(Timestamp timestamp) const;
	bool sameText(int word_a, std::string_view text_a, int word_b, std::string_view text_b) const;
	Status observe(const WordObservation &observation, ObservationFate &fate);
	Status addMeasurement(int landmark, const Measurement &measurement);
	bool gate(int landmark, const Measurement &measurement, double &mahalanobis2) const;
	Status promote(Candidate &candidate);
	/* Maps the confirmed candidates of the frame's readings, the most read first. */
	Status promoteConfirmed();
	void log(const Measurement &measurement, int landmark, AssociationOutcome outcome, double mahalanobis2);
	/*
	 * A near miss without a point: verified (never measured) when exactly one landmark
	 * of its word lies inside its ray's cone (in front, within max_association_distance).
	 */
	Status verifyAlongRay(const WordObservation &observation, ObservationFate &fate);
	/* A near miss inside the gate of landmarkId: verified, and measured by config (then not where it would close a loop). */
	Status verifyNearMiss(int landmarkId, const Measurement &measurement, bool closure, double mahalanobis2, ObservationFate &fate);
	/* The VIO's drift rate at a new keyframe: its prior at the first (previous null), else the previous one's, walked on. */
	Status addDriftRate(const KeyframeRecord *previous, double walked, KeyframeRecord &record);
	void markChanged(int landmark);

	MapperConfig config_;
	std::unique_ptr<smoother::IncrementalSmoother> smoother_;
	FixedVector<FrameRecord> frames_;
	FixedVector<KeyframeRecord> keyframes_;
	FixedVector<TextLandmark> landmarks_;
	FixedVector<Timestamp> landmarkLastFrame_;
	FixedVector<Candidate> candidates_;
	FixedVector<AssociationRecord> log_;
	FixedVector<int> changed_, changedOut_;
	FixedVector<char> changedFlag_;
	MapperStats stats_;
	StageTimer updateTimer_{"mapper_update", 4096};
	bool dirty_ = false;
};

} /* namespace wayword::mapping */
