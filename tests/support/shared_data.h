#pragma once

// The shared test data (../shared/data) is read in place, never copied into the
// repository; a test that needs it skips, saying so, where it is absent.

#include <filesystem>
#include <string>

namespace wayword::test {

inline std::string sharedDataPath(const std::string &relative)
{
	return std::string(WAYWORD_SHARED_DATA_DIR) + "/" + relative;
}

/* A file of the SLAM datasets (../shared/data/slam). */
inline std::string slamDataPath(const std::string &relative) { return sharedDataPath("slam/" + relative); }

} /* namespace wayword::test */

#define WAYWORD_SKIP_WITHOUT(path)                                                               \
	if (!std::filesystem::exists(path))                                                      \
	GTEST_SKIP() << (path) << " is absent: the shared test data is not on this machine"
