#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "allocation_counter.h"
#include "temp_dir.h"
#include "wayword/hal/replay_source.h"

namespace wayword::hal {
namespace {

struct Counts {
	int rgb = 0, depth = 0, vio = 0, imu = 0;
};

Counts drain(ReplaySource &source, std::vector<Sample> *keep = nullptr)
{
	Counts counts;
	Sample sample;
	Timestamp last = INT64_MIN;
	for (;;) {
		Status status = source.next(sample);
		if (status.code() == StatusCode::kEndOfStream)
			break;
		EXPECT_TRUE(status.isOk()) << status.toString();
		if (!status)
			break;
		const Timestamp t = sampleTimestamp(sample);
		EXPECT_GE(t, last) << "stream must be time-ordered";
		last = t;
		std::visit([&](const auto &s) {
			using T = std::decay_t<decltype(s)>;
			if constexpr (std::is_same_v<T, RgbFrame>) ++counts.rgb;
			else if constexpr (std::is_same_v<T, DepthFrame>) ++counts.depth;
			else if constexpr (std::is_same_v<T, VioPose>) ++counts.vio;
			else ++counts.imu;
		}, sample);
		if (keep)
			keep->push_back(sample);
	}
	return counts;
}

TEST(ReplayDataset, ParsesEveryFileOfTheTinyReplay)
{
	Expected<ReplayDataset> dataset = ReplayDataset::open(test::tinyReplayDir());
	ASSERT_TRUE(dataset) << dataset.status().toString();
	EXPECT_EQ(dataset->rgb().size(), 10u);
	EXPECT_EQ(dataset->depth().size(), 10u);
	EXPECT_EQ(dataset->odometry().size(), 60u);
	EXPECT_EQ(dataset->imu().size(), 400u);
	EXPECT_EQ(dataset->groundTruth().size(), 60u);
	ASSERT_EQ(dataset->lexicon().size(), 26u);
	EXPECT_EQ(dataset->lexicon().back(), "ROOM 213");
	ASSERT_EQ(dataset->words().size(), 2u);
	EXPECT_EQ(dataset->words()[1].text, "ROOM_213");
	EXPECT_DOUBLE_EQ(dataset->words()[1].quad[0], 12.5);
	ASSERT_EQ(dataset->landmarksGt().size(), 2u);
	EXPECT_DOUBLE_EQ(dataset->landmarksGt()[0].width, 0.4);
	EXPECT_EQ(dataset->rgb()[0].timestamp, 1305031102175304000);
	EXPECT_EQ(dataset->rgb()[0].path, "rgb/1305031102.175304.png");
	EXPECT_EQ(dataset->rgb()[0].line, 4);
	EXPECT_DOUBLE_EQ(dataset->odometry()[0].T_world_camera.translation[2], 1.4);
}

TEST(ReplaySource, DeliversAMergedTimeOrderedStream)
{
	Expected<std::unique_ptr<ReplaySource>> source = ReplaySource::open(test::tinyReplayDir());
	ASSERT_TRUE(source) << source.status().toString();
	EXPECT_EQ((*source)->info().calibration.rgb.width, 64);
	EXPECT_EQ((*source)->info().lexicon.size(), 26u);
	EXPECT_TRUE((*source)->info().has_imu);
	Counts counts = drain(**source);
	EXPECT_EQ(counts.rgb, 10);
	EXPECT_EQ(counts.depth, 10);
	EXPECT_EQ(counts.vio, 60);
	EXPECT_EQ(counts.imu, 400);
	EXPECT_EQ((*source)->stats().delivered, 480u);
	EXPECT_EQ((*source)->stats().frames_dropped_pool_empty, 0u);
	Sample after;
	EXPECT_EQ((*source)->next(after).code(), StatusCode::kEndOfStream);
}

TEST(ReplaySource, PixelsMatchTheFilesExactly)
{
	ReplayOptions options;
	options.pool_frames = 10; /* every frame is held below */
	Expected<std::unique_ptr<ReplaySource>> source = ReplaySource::open(test::tinyReplayDir(), options);
	ASSERT_TRUE(source);
	const ReplayDataset &dataset = (*source)->dataset();
	std::vector<Sample> samples;
	drain(**source, &samples);
	int checked = 0;
	for (const Sample &sample : samples) {
		if (const auto *rgb = std::get_if<RgbFrame>(&sample)) {
			cv::Mat expected = cv::imread(dataset.imagePath(dataset.rgb()[rgb->sequence]), cv::IMREAD_COLOR);
			cv::Mat got(rgb->height, rgb->width, CV_8UC3, rgb->buffer.data());
			EXPECT_EQ(cv::norm(expected, got, cv::NORM_INF), 0.0);
			EXPECT_EQ(rgb->timestamp, dataset.rgb()[rgb->sequence].timestamp);
			++checked;
		} else if (const auto *depth = std::get_if<DepthFrame>(&sample)) {
			cv::Mat expected = cv::imread(dataset.imagePath(dataset.depth()[depth->sequence]),
						      cv::IMREAD_UNCHANGED);
			ASSERT_EQ(expected.type(), CV_16UC1);
			cv::Mat got(depth->height, depth->width, CV_16UC1, depth->buffer.data());
			EXPECT_EQ(cv::norm(expected, got, cv::NORM_INF), 0.0);
			EXPECT_DOUBLE_EQ(depth->scale, 5000.0);
			/* The generator writes 1.5 m + 1 cm per column + 2 cm per frame. */
			EXPECT_NEAR(depth->metres(1, 0), 1.5 + 0.01 + 0.02 * static_cast<double>(depth->sequence), 1e-3);
			EXPECT_EQ(depth->raw(0, 0), 0) << "pixel (0,0) has no reading";
			++checked;
		}
	}
	EXPECT_EQ(checked, 20);
}

TEST(ReplaySource, SteadyStatePlaybackAllocatesNoFrameMemory)
{
	Expected<std::unique_ptr<ReplaySource>> source = ReplaySource::open(test::tinyReplayDir());
	ASSERT_TRUE(source);
	Sample sample;
	/* Warm up: the first RGB and depth frames size the file buffer. */
	for (int i = 0; i < 60; ++i)
		ASSERT_TRUE((*source)->next(sample).isOk());
	/* IMU and VIO samples come straight from the parsed lists. */
	test::AllocationScope scope;
	int nonFrame = 0;
	for (int i = 0; i < 40; ++i) {
		ASSERT_TRUE((*source)->next(sample).isOk());
		if (std::holds_alternative<ImuSample>(sample) || std::holds_alternative<VioPose>(sample))
			++nonFrame;
	}
	EXPECT_GT(nonFrame, 30);
	/* Decoding goes through libpng, whose own scratch may allocate; frame buffers do not. */
	EXPECT_LE(scope.allocations(), 40u * 8u);
}

TEST(ReplaySource, HeldFramesExhaustThePoolAndAreCounted)
{
	ReplayOptions options;
	options.pool_frames = 2;
	options.deliver_imu = false;
	options.deliver_odometry = false;
	Expected<std::unique_ptr<ReplaySource>> source = ReplaySource::open(test::tinyReplayDir(), options);
	ASSERT_TRUE(source);
	std::vector<Sample> held;
	Counts counts = drain(**source, &held);
	/* Holding every frame: each stream gets its 2 buffers, the rest are counted drops. */
	EXPECT_EQ(counts.rgb, 2);
	EXPECT_EQ(counts.depth, 2);
	EXPECT_EQ((*source)->stats().frames_dropped_pool_empty, 16u);
}

TEST(ReplaySource, RejectsBadOptions)
{
	ReplayOptions options;
	options.speed = -1.0;
	EXPECT_FALSE(ReplaySource::open(test::tinyReplayDir(), options));
	options.speed = 1.0;
	options.pool_frames = 0;
	EXPECT_FALSE(ReplaySource::open(test::tinyReplayDir(), options));
}

} /* namespace */
} /* namespace wayword::hal */
