#include <gtest/gtest.h>

#include "temp_dir.h"
#include "wayword/hal/calibration.h"

namespace wayword::hal {
namespace {

TEST(Calibration, ReadsTheTinyReplay)
{
	Expected<Calibration> calibration = readCalibration(test::tinyReplayDir() + "/calibration.yaml");
	ASSERT_TRUE(calibration) << calibration.status().toString();
	EXPECT_EQ(calibration->rgb.width, 64);
	EXPECT_EQ(calibration->rgb.height, 48);
	EXPECT_DOUBLE_EQ(calibration->rgb.fx, 52.5);
	EXPECT_DOUBLE_EQ(calibration->rgb.distortion[1], -0.05);
	EXPECT_EQ(calibration->depth.width, 32);
	EXPECT_DOUBLE_EQ(calibration->depth_scale, 5000.0);
	EXPECT_DOUBLE_EQ(calibration->T_rgb_depth[3], 0.025);
	EXPECT_DOUBLE_EQ(calibration->T_camera_imu[8], 1.0);
}

TEST(Calibration, WriteThenReadIsIdentical)
{
	test::TempDir dir;
	Expected<Calibration> original = readCalibration(test::tinyReplayDir() + "/calibration.yaml");
	ASSERT_TRUE(original);
	ASSERT_TRUE(writeCalibration(dir / "a.yaml", *original).isOk());
	Expected<Calibration> back = readCalibration(dir / "a.yaml");
	ASSERT_TRUE(back) << back.status().toString();
	EXPECT_EQ(*back, *original);
	ASSERT_TRUE(writeCalibration(dir / "b.yaml", *back).isOk());
	EXPECT_EQ(test::readText(dir / "a.yaml"), test::readText(dir / "b.yaml"));
}

/* Each broken calibration must name the key at fault. */
struct BrokenCalibration {
	const char *name;
	const char *from;
	const char *to;
	const char *expected;
};

class CalibrationErrors : public ::testing::TestWithParam<BrokenCalibration> {};

TEST_P(CalibrationErrors, NameTheKey)
{
	const BrokenCalibration &c = GetParam();
	test::TempDir dir;
	std::string text = test::readText(test::tinyReplayDir() + "/calibration.yaml");
	const std::size_t at = text.find(c.from);
	ASSERT_NE(at, std::string::npos) << c.from;
	text.replace(at, std::string(c.from).size(), c.to);
	test::writeText(dir / "calibration.yaml", text);
	Expected<Calibration> calibration = readCalibration(dir / "calibration.yaml");
	ASSERT_FALSE(calibration);
	EXPECT_NE(calibration.status().message().find(c.expected), std::string::npos)
		<< calibration.status().message();
	EXPECT_NE(calibration.status().message().find("calibration.yaml"), std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(
	Keys, CalibrationErrors,
	::testing::Values(
		BrokenCalibration{"MissingFx", "   fx: 52.5\n", "", "'rgb.fx' is missing"},
		BrokenCalibration{"TextWidth", "   width: 64", "   width: wide", "'rgb.width' must be an integer"},
		BrokenCalibration{"ZeroWidth", "   width: 32", "   width: 0", "'depth.width' is 0"},
		BrokenCalibration{"MissingScale", "   scale: 5000.\n", "", "'depth.scale' is missing"},
		BrokenCalibration{"ShortDistortion", "[ 0.1, -0.05, 0., 0., 0.01 ]", "[ 0.1 ]",
				  "'rgb.distortion' must be a list of 5"},
		BrokenCalibration{"MissingTransform", "T_camera_imu", "T_cam_imu", "'T_camera_imu' is missing"},
		BrokenCalibration{"NotRigid", "data: [ 1., 0., 0., 0.025", "data: [ 2., 0., 0., 0.025",
				  "'T_rgb_depth' has a rotation block that is not orthonormal"},
		BrokenCalibration{"NotYaml", "rgb:\n", "rgb: [\n", "not valid OpenCV YAML"}),
	[](const auto &test_info) { return std::string(test_info.param.name); });

TEST(Calibration, MissingFileIsNotFound)
{
	Expected<Calibration> calibration = readCalibration("/nonexistent/calibration.yaml");
	ASSERT_FALSE(calibration);
	EXPECT_EQ(calibration.status().code(), StatusCode::kNotFound);
}

} /* namespace */
} /* namespace wayword::hal */
