#pragma once

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "wayword/core/status.h"
#include "wayword/hal/calibration.h"
#include "wayword/hal/replay_dataset.h"
#include "wayword/hal/samples.h"

namespace wayword::hal {

struct RecorderOptions {
	/* ".png" (lossless, default) or ".jpg" for colour frames; depth is always PNG. */
	std::string rgb_extension = ".png";
	int png_compression = 1; /* 0..9: 1 is fast and still lossless */
	int jpeg_quality = 95;
	/* Refuse to write into a directory that already holds a replay unless set. */
	bool overwrite = false;
};

/*
 * Recorder: writes a stream of samples as a replay directory in exactly
 * REPLAY_FORMAT.md, so that ReplaySource (or any TUM RGB-D tool) reads it back.
 *
 * Timestamps are written as decimal seconds with 6 digits (9 when the value has
 * sub-microsecond digits) and numbers in their shortest exact form, so reading a
 * recording and recording it again gives byte-identical files. Images are named by
 * their timestamp, as in TUM sequences (rgb/1305031102.175304.png).
 *
 * Thread contract: thread-bound.
 * Ownership: owns its open files; close() (or the destructor) flushes them.
 */
class Recorder
{
public:
	static Expected<std::unique_ptr<Recorder>> create(const std::string &directory,
							   const Calibration &calibration,
							   RecorderOptions options = {});
	~Recorder();
	Recorder(const Recorder &) = delete;
	Recorder &operator=(const Recorder &) = delete;

	/* Appends one sample; timestamps per stream must not go backwards. */
	Status write(const Sample &sample);

	/* The session's side files (evaluation data and the task lexicon). */
	Status writeLexicon(const std::vector<std::string> &lexicon);
	Status writeGroundTruth(const std::vector<VioPose> &poses);
	Status writeWords(const std::vector<WordTruth> &words);
	Status writeLandmarksGt(const std::vector<LandmarkTruth> &landmarks);

	/* Flushes and closes every file; the first write error, if any, is returned. */
	Status close();

	std::uint64_t rgbCount() const { return rgbCount_; }
	std::uint64_t depthCount() const { return depthCount_; }
	std::uint64_t odometryCount() const { return odometryCount_; }
	std::uint64_t imuCount() const { return imuCount_; }

private:
	Recorder(std::string directory, RecorderOptions options);

	Status writeRgb(const RgbFrame &frame);
	Status writeDepth(const DepthFrame &frame);
	Status writeOdometry(const VioPose &pose);
	Status writeImu(const ImuSample &sample);
	Status openList(const char *name, const char *header, std::FILE *&file);
	Status checkOrder(Timestamp t, Timestamp &last, const char *stream);
	std::string imageName(const char *folder, Timestamp t, bool repeatsPrevious, int &repeat,
			      const char *extension);

	std::string directory_;
	RecorderOptions options_;
	Calibration calibration_;
	std::FILE *rgbList_ = nullptr;
	std::FILE *depthList_ = nullptr;
	std::FILE *odometryList_ = nullptr;
	std::FILE *imuList_ = nullptr;
	Timestamp lastRgb_ = 0, lastDepth_ = 0, lastOdometry_ = 0, lastImu_ = 0;
	int rgbRepeat_ = 0, depthRepeat_ = 0;
	std::uint64_t rgbCount_ = 0, depthCount_ = 0, odometryCount_ = 0, imuCount_ = 0;
	Status firstError_;
};

} /* namespace wayword::hal */
