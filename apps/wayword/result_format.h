#pragma once

// What several commands write the same way: a detection's fields (detections.txt
// and `spot` on images), a stage's timing in stats.json, the peak resident memory.

#include <array>
#include <cstdio>
#include <string>
#include <string_view>

#include "wayword/core/stage_timer.h"

namespace wayword::app {

/* "TEXT score u0 v0 u1 v1 u2 v2 u3 v3" (REPLAY_FORMAT.md's detections.txt after the time). */
std::string detectionFields(std::string_view text, float score, const std::array<float, 8> &quad);

/* '    "name": {"count": .., "median_ms": .., "p99_ms": .., "max_ms": ..}' + suffix + newline. */
void writeStageTiming(std::FILE *out, const StageTimer &timer, const char *suffix);

/* Peak resident memory of this process so far, KiB (getrusage). */
long peakResidentKiB();

} /* namespace wayword::app */
