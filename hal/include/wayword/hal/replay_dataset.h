#pragma once

#include <array>
#include <string>
#include <vector>

#include "wayword/core/status.h"
#include "wayword/hal/calibration.h"
#include "wayword/hal/samples.h"

namespace wayword::hal {

/* An image listed in rgb.txt or depth.txt. */
struct ImageEntry {
	Timestamp timestamp = 0;
	std::string path; /* as written in the list, relative to the replay directory */
	int line = 0;     /* 1-based line of the list file, for messages */
};

/* A words.txt line: a lexicon word fully visible in the RGB frame at `timestamp`. */
struct WordTruth {
	Timestamp timestamp = 0;
	std::string text;           /* one token: spaces written as '_' */
	std::array<double, 8> quad{}; /* u0 v0 .. u3 v3: TL, TR, BR, BL in pixels */

	bool operator==(const WordTruth &) const = default;
};

/* A landmarks_gt.txt line: a word's centre, outward wall normal and size (m). */
struct LandmarkTruth {
	std::string text;
	std::array<double, 3> position{};
	std::array<double, 3> normal{};
	double width = 0.0;
	double height = 0.0;

	bool operator==(const LandmarkTruth &) const = default;
};

/*
 * ReplayDataset: everything in a recorded session directory (REPLAY_FORMAT.md),
 * parsed and validated up front, without decoding images.
 *
 * open() reads every text file and the calibration and checks each line: field
 * counts, numbers (finite), timestamps never going backwards, listed images
 * existing. The first problem is returned with the file and line. Optional files
 * that are absent leave their lists empty and their has*() false.
 *
 * Thread contract: immutable after open(); safe to read from any thread.
 */
class ReplayDataset
{
public:
	static Expected<ReplayDataset> open(const std::string &directory);

	const std::string &directory() const { return directory_; }
	const Calibration &calibration() const { return calibration_; }

	const std::vector<ImageEntry> &rgb() const { return rgb_; }
	const std::vector<ImageEntry> &depth() const { return depth_; }
	const std::vector<VioPose> &odometry() const { return odometry_; }
	const std::vector<ImuSample> &imu() const { return imu_; }
	const std::vector<VioPose> &groundTruth() const { return groundTruth_; }
	const std::vector<std::string> &lexicon() const { return lexicon_; }
	const std::vector<WordTruth> &words() const { return words_; }
	const std::vector<LandmarkTruth> &landmarksGt() const { return landmarksGt_; }

	bool hasOdometry() const { return hasOdometry_; }
	bool hasImu() const { return hasImu_; }
	bool hasGroundTruth() const { return hasGroundTruth_; }
	bool hasLexicon() const { return hasLexicon_; }
	bool hasWords() const { return hasWords_; }
	bool hasLandmarksGt() const { return hasLandmarksGt_; }

	/* Absolute path of a listed image. */
	std::string imagePath(const ImageEntry &entry) const;

	/* Earliest and latest timestamp over the sensor streams (not ground truth). */
	Timestamp firstTimestamp() const;
	Timestamp lastTimestamp() const;

private:
	std::string directory_;
	Calibration calibration_;
	std::vector<ImageEntry> rgb_;
	std::vector<ImageEntry> depth_;
	std::vector<VioPose> odometry_;
	std::vector<ImuSample> imu_;
	std::vector<VioPose> groundTruth_;
	std::vector<std::string> lexicon_;
	std::vector<WordTruth> words_;
	std::vector<LandmarkTruth> landmarksGt_;
	bool hasOdometry_ = false;
	bool hasImu_ = false;
	bool hasGroundTruth_ = false;
	bool hasLexicon_ = false;
	bool hasWords_ = false;
	bool hasLandmarksGt_ = false;
};

} /* namespace wayword::hal */
