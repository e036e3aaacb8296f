#pragma once

// Word labels for `wayword train` from a run of the pipeline instead of ground truth:
// the readings the map kept (REPLAY_FORMAT.md's detections.txt, associations.txt and
// landmarks.txt of a `wayword run` output directory), so that a building with no
// ground truth can teach the decoder its own signs.

#include <cstdint>
#include <string>
#include <vector>

#include "wayword/core/status.h"
#include "wayword/hal/replay_dataset.h"

namespace wayword::app {

struct RunLabels {
	std::vector<hal::WordTruth> words;  /* in time order, as words.txt would hold them */
	std::vector<std::string> map_texts; /* the texts of the landmarks used (each sign's word) */
	std::uint64_t readings = 0;         /* detections in the run */
	std::uint64_t without_landmark = 0; /* not kept by the map (no depth, gated out, an unconfirmed candidate) */
	std::uint64_t weak_landmark = 0;    /* of a landmark read fewer than min_readings times */
};

/*
 * Reads RUN_DIR/detections.txt, associations.txt and landmarks.txt. A detection
 * becomes a label when the mapper placed it (mapped, loop_closure or promoted) on a
 * landmark that is in the final map and was read at least min_readings times: a
 * landmark that two readings made may be a misread plate. Errors name the file and
 * line; a detection without an association is counted, not an error.
 */
Expected<RunLabels> readRunLabels(const std::string &runDir, int minReadings);

} /* namespace wayword::app */
