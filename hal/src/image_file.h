#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "wayword/core/status.h"

namespace wayword::hal {

/*
 * Reads a whole file into `buffer`, reusing its capacity: after the largest image of
 * a session has been read once, reading allocates nothing.
 */
Status readFileInto(const std::string &path, std::vector<std::uint8_t> &buffer, std::size_t &size);

/* PNG bit depth and colour type from the IHDR chunk; false if not a PNG. */
bool pngHeader(const std::uint8_t *data, std::size_t size, int &bitDepth, int &colourType,
	       int &width, int &height);

} /* namespace wayword::hal */
