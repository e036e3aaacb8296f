#include <gtest/gtest.h>

#include "temp_dir.h"
#include "wayword/hal/open_source.h"

namespace wayword::hal {
namespace {

TEST(OpenSource, PlainDirectoryAndReplaySchemeOpenTheReplay)
{
	for (const std::string &uri : {test::tinyReplayDir(), "replay:" + test::tinyReplayDir(),
				       "replay:" + test::tinyReplayDir() + "?speed=0"}) {
		Expected<std::unique_ptr<Source>> source = openSource(uri);
		ASSERT_TRUE(source) << uri << ": " << source.status().toString();
		EXPECT_EQ((*source)->info().calibration.rgb.width, 64);
		Sample sample;
		EXPECT_TRUE((*source)->next(sample).isOk());
	}
}

TEST(OpenSource, BadUrisNameTheProblem)
{
	Expected<std::unique_ptr<Source>> scheme = openSource("v4l9:/dev/video0");
	ASSERT_FALSE(scheme);
	EXPECT_NE(scheme.status().message().find("unknown scheme 'v4l9'"), std::string::npos);
	Expected<std::unique_ptr<Source>> option = openSource("replay:" + test::tinyReplayDir() + "?sped=2");
	ASSERT_FALSE(option);
	EXPECT_NE(option.status().message().find("unknown replay option 'sped'"), std::string::npos);
	Expected<std::unique_ptr<Source>> missing = openSource("/nonexistent/replay");
	ASSERT_FALSE(missing);
	EXPECT_EQ(missing.status().code(), StatusCode::kNotFound);
}

TEST(OpenSource, SimScheme)
{
	Expected<std::unique_ptr<Source>> source = openSource("sim:seed=2,duration=1,ideal");
#ifdef WAYWORD_HAVE_SIM
	ASSERT_TRUE(source) << source.status().toString();
	EXPECT_EQ((*source)->info().calibration.rgb.width, 1280);
	Sample sample;
	EXPECT_TRUE((*source)->next(sample).isOk());
	Expected<std::unique_ptr<Source>> bad = openSource("sim:sed=2");
	ASSERT_FALSE(bad);
	EXPECT_NE(bad.status().message().find("unknown sim option 'sed'"), std::string::npos);
#else
	ASSERT_FALSE(source);
	EXPECT_EQ(source.status().code(), StatusCode::kUnavailable);
	GTEST_SKIP() << "this build has no simulator (Eigen or OpenCV freetype missing, as in the arm64 sysroot)";
#endif
}

} /* namespace */
} /* namespace wayword::hal */
