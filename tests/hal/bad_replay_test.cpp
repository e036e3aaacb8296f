#include <gtest/gtest.h>

#include <filesystem>
#include <functional>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "temp_dir.h"
#include "wayword/hal/replay_source.h"

namespace wayword::hal {
namespace {

namespace fs = std::filesystem;

/*
 * Every broken replay must fail with one message that names the file (and, for list
 * files, the line) at fault: when opening, or at the latest while playing back.
 */
Status openAndPlay(const std::string &dir)
{
	Expected<std::unique_ptr<ReplaySource>> source = ReplaySource::open(dir);
	if (!source)
		return source.status();
	Sample sample;
	for (;;) {
		Status status = (*source)->next(sample);
		if (status.code() == StatusCode::kEndOfStream)
			return Status::ok();
		if (!status)
			return status;
	}
}

void replaceInFile(const std::string &path, const std::string &from, const std::string &to)
{
	std::string text = test::readText(path);
	const std::size_t at = text.find(from);
	ASSERT_NE(at, std::string::npos) << from << " not in " << path;
	text.replace(at, from.size(), to);
	test::writeText(path, text);
}

class BadReplay : public ::testing::Test
{
protected:
	void SetUp() override
	{
		replay_ = dir_ / "replay";
		test::copyTree(test::tinyReplayDir(), replay_);
	}

	void expectError(const std::string &needle)
	{
		Status status = openAndPlay(replay_);
		ASSERT_FALSE(status.isOk()) << "a broken replay was accepted";
		EXPECT_NE(status.message().find(needle), std::string::npos)
			<< "message: " << status.message() << "\nexpected to contain: " << needle;
	}

	std::string file(const std::string &name) const { return replay_ + "/" + name; }

	test::TempDir dir_;
	std::string replay_;
};

TEST_F(BadReplay, GoodCopyPlays)
{
	EXPECT_TRUE(openAndPlay(replay_).isOk());
}

TEST_F(BadReplay, MissingFieldNamesFileAndLine)
{
	replaceInFile(file("rgb.txt"), "1305031102.375304 rgb/1305031102.375304.png",
		      "1305031102.375304");
	expectError("rgb.txt:5: expected 2 fields");
}

TEST_F(BadReplay, TextWhereANumberBelongs)
{
	replaceInFile(file("odometry.txt"), "1305031102.208637 0.0168", "1305031102.208637 zero");
	expectError("odometry.txt:4: tx 'zero' is not a finite number");
}

TEST_F(BadReplay, NonFiniteNumber)
{
	replaceInFile(file("imu.txt"), "-9.80665", "nan");
	expectError("imu.txt:2: ay 'nan' is not a finite number");
}

TEST_F(BadReplay, BadTimestamp)
{
	replaceInFile(file("depth.txt"), "1305031102.188304 ", "1305031102.18x304 ");
	expectError("depth.txt:4: timestamp '1305031102.18x304' is not a number");
}

TEST_F(BadReplay, TimestampsGoingBackwards)
{
	replaceInFile(file("imu.txt"), "1305031102.180304 ", "1305031101.180304 ");
	expectError("imu.txt:3: timestamp 1305031101.180304 goes backwards");
}

TEST_F(BadReplay, MissingImage)
{
	fs::remove(file("rgb/1305031102.575304.png"));
	expectError("rgb.txt:6: image rgb/1305031102.575304.png is missing");
}

TEST_F(BadReplay, UnreadableImage)
{
	test::writeText(file("rgb/1305031102.575304.png"), "this is not a PNG");
	expectError("rgb.txt:6: image rgb/1305031102.575304.png cannot be decoded");
}

TEST_F(BadReplay, TruncatedJpeg)
{
	cv::Mat image(48, 64, CV_8UC3, cv::Scalar(10, 200, 30));
	std::vector<std::uint8_t> jpeg;
	ASSERT_TRUE(cv::imencode(".jpg", image, jpeg));
	test::writeText(file("rgb/1305031102.575304.png"),
			std::string(jpeg.begin(), jpeg.begin() + static_cast<long>(jpeg.size() * 2 / 3)));
	expectError("rgb.txt:6: image rgb/1305031102.575304.png cannot be decoded: JPEG is truncated");
}

TEST_F(BadReplay, TruncatedImage)
{
	const std::string path = file("depth/1305031102.388304.png");
	const std::string bytes = test::readText(path);
	test::writeText(path, bytes.substr(0, bytes.size() / 2));
	expectError("depth.txt:5: image depth/1305031102.388304.png cannot be decoded");
}

TEST_F(BadReplay, EightBitDepth)
{
	cv::Mat eightBit(24, 32, CV_8UC1, cv::Scalar(100));
	ASSERT_TRUE(cv::imwrite(file("depth/1305031102.188304.png"), eightBit));
	expectError("depth.txt:4: image depth/1305031102.188304.png is a 8-bit PNG");
}

TEST_F(BadReplay, WrongImageSize)
{
	cv::Mat big(96, 128, CV_8UC3, cv::Scalar(1, 2, 3));
	ASSERT_TRUE(cv::imwrite(file("rgb/1305031102.175304.png"), big));
	expectError("rgb.txt:4: image rgb/1305031102.175304.png is 128x96 but calibration.yaml says rgb is 64x48");
}

TEST_F(BadReplay, MissingCalibrationKey)
{
	replaceInFile(file("calibration.yaml"), "   cy: 11.5\n", "");
	expectError("calibration.yaml: key 'depth.cy' is missing");
}

TEST_F(BadReplay, MissingRequiredFile)
{
	fs::remove(file("depth.txt"));
	expectError("depth.txt: required file is missing");
}

TEST_F(BadReplay, TruncatedListFile)
{
	const std::string text = test::readText(file("odometry.txt"));
	/* Cut in the middle of the last line, as a crash during recording would. */
	test::writeText(file("odometry.txt"), text.substr(0, text.size() - 20));
	expectError("odometry.txt:62: expected 8 fields");
}

TEST_F(BadReplay, EmptyListFile)
{
	test::writeText(file("rgb.txt"), "# color images\n");
	expectError("rgb.txt: lists no images");
}

TEST_F(BadReplay, BadQuaternion)
{
	replaceInFile(file("groundtruth.txt"), "-0.500000  0.500000  -0.500000  0.500000",
		      "-0.500000  0.500000  -0.500000  0.900000");
	expectError("groundtruth.txt:3: quaternion norm");
}

TEST_F(BadReplay, MalformedWordsLine)
{
	replaceInFile(file("words.txt"), "FOUR 10 20", "FOUR 10");
	expectError("words.txt:2: expected 10 fields");
}

TEST_F(BadReplay, MalformedLandmarksLine)
{
	replaceInFile(file("landmarks_gt.txt"), "FOUR 2.0", "FOUR two");
	expectError("landmarks_gt.txt:2: x 'two' is not a finite number");
}

TEST(BadReplayDirectory, EmptyDirectory)
{
	test::TempDir dir;
	Status status = openAndPlay(dir.path());
	ASSERT_FALSE(status.isOk());
	EXPECT_NE(status.message().find("directory is empty"), std::string::npos) << status.message();
}

TEST(BadReplayDirectory, NotADirectory)
{
	Status status = openAndPlay("/nonexistent/replay");
	ASSERT_FALSE(status.isOk());
	EXPECT_EQ(status.code(), StatusCode::kNotFound);
	EXPECT_NE(status.message().find("/nonexistent/replay"), std::string::npos);
}

} /* namespace */
} /* namespace wayword::hal */
