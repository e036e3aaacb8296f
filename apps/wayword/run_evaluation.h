#pragma once

// How good a run was, where ground truth exists (a simulated session, or a replay
// with groundtruth.txt and landmarks_gt.txt): absolute trajectory error of
// text-SLAM and of the VIO alone, the first paper's relative error (eq. 1), and the
// map against the true signs. The pipeline never sees any of this.

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "wayword/hal/replay_dataset.h"
#include "wayword/mapping/text_mapper.h"

namespace wayword::app {

struct GroundTruth {
	std::vector<hal::VioPose> poses;
	std::vector<hal::LandmarkTruth> landmarks;
	bool empty() const { return poses.empty(); }
};

/* The true T_world_camera at t (interpolated); false outside the recorded span. */
bool truePose(const GroundTruth &truth, Timestamp t, Eigen::Isometry3d &out);

/*
 * The angle (degrees, 0: head-on) between the true ray from the camera to the sign a
 * true word is on and that sign's normal; -1 where the frame has no true pose or no
 * sign of the word's text is in front of the camera. Of several signs of its text,
 * the one whose centre projects (pinhole `rgb`, distortion left out) nearest the
 * centre of the word's box.
 */
double trueIncidence(const GroundTruth &truth, const hal::CameraIntrinsics &rgb, const hal::WordTruth &word);

struct FrameError {
	double t = 0.0;          /* s since the first frame */
	double slam = 0.0;       /* m, position error of text-SLAM */
	double vio = 0.0;        /* m, of the VIO alone */
};

struct TrajectoryEvaluation {
	std::vector<FrameError> frames;
	double ate_slam = 0.0, ate_vio = 0.0;           /* RMS position error, m */
	double max_slam = 0.0, max_vio = 0.0;
	double relative_slam = 0.0, relative_vio = 0.0; /* eq. 1: sum of squared (delta ominus delta*) */
	double late_slam = 0.0, late_vio = 0.0;         /* RMS over the last third: bounded or growing */
};

struct LandmarkMatch {
	int landmark = -1;
	int truth = -1;         /* index into GroundTruth::landmarks; -1: no sign of that text near it */
	double error = 0.0;     /* m */
};

/*
 * The readings that went into the map as measurements of a landmark (mapped, closing a
 * loop, or promoting a candidate), each placed with the true pose, against the true
 * centre of the sign its landmark is on, by the angle between the camera's ray and the
 * sign's normal: how a reading's error grows as the wall is seen more obliquely.
 * Each error is also whitened by the covariance the reading came with (the Mahalanobis
 * distance): were that covariance right, the distances would follow a chi distribution
 * of 3 degrees of freedom, median 1.54 and 90th percentile 2.50, in every bin.
 */
struct IncidenceBin {
	double from_deg = 0.0, to_deg = 0.0;
	int readings = 0;
	double median_error = 0.0, p90_error = 0.0; /* m */
	double median_mahalanobis = 0.0, p90_mahalanobis = 0.0;
};

struct MapEvaluation {
	std::vector<LandmarkMatch> matches;
	int signs = 0;            /* true signs whose text is in the lexicon */
	int mapped_signs = 0;     /* of those, mapped at least once */
	int duplicates = 0;       /* landmarks beyond the first on one sign */
	int spurious = 0;         /* landmarks on no sign of their text */
	double median_error = 0.0;
	double max_error = 0.0;
	int loop_closures = 0;
	int wrong_loop_closures = 0; /* a closure whose reading was of another sign */
	std::vector<IncidenceBin> readings_by_incidence; /* 0-45, 45-60, 60-70, 70-90 degrees */
};

TrajectoryEvaluation evaluateTrajectory(const mapping::TextMapper &mapper, const GroundTruth &truth);
MapEvaluation evaluateMap(const mapping::TextMapper &mapper, const GroundTruth &truth, const std::vector<std::string> &lexicon);

} /* namespace wayword::app */
