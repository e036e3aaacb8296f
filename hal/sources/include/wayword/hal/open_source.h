#pragma once

#include <memory>
#include <string>

#include "wayword/core/status.h"
#include "wayword/hal/source.h"

namespace wayword::hal {

/*
 * Opens a source by URI, the way users name devices on the command line:
 *   DIR or replay:DIR[?speed=1]          a recorded session (REPLAY_FORMAT.md)
 *   sim: or sim:seed=3,laps=2,duration=60,scene=FILE,ideal
 *                                        the simulated device, rendered on the fly
 * An unknown scheme or option is kInvalidArgument naming it; a backend this build
 * lacks (the simulator where Eigen or OpenCV freetype were missing) is kUnavailable.
 */
Expected<std::unique_ptr<Source>> openSource(const std::string &uri);

} /* namespace wayword::hal */
