#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>

#include "temp_dir.h"
#include "wayword/hal/recorder.h"
#include "wayword/hal/replay_source.h"

namespace wayword::hal {
namespace {

namespace fs = std::filesystem;

/* Plays `from` into a recorder at `to`, side files included. */
void copyReplay(const std::string &from, const std::string &to)
{
	Expected<std::unique_ptr<ReplaySource>> source = ReplaySource::open(from);
	ASSERT_TRUE(source) << source.status().toString();
	const ReplayDataset &dataset = (*source)->dataset();
	Expected<std::unique_ptr<Recorder>> recorder = Recorder::create(to, dataset.calibration());
	ASSERT_TRUE(recorder) << recorder.status().toString();
	Sample sample;
	for (;;) {
		Status status = (*source)->next(sample);
		if (status.code() == StatusCode::kEndOfStream)
			break;
		ASSERT_TRUE(status.isOk()) << status.toString();
		ASSERT_TRUE((*recorder)->write(sample).isOk());
	}
	ASSERT_TRUE((*recorder)->writeLexicon(dataset.lexicon()).isOk());
	ASSERT_TRUE((*recorder)->writeGroundTruth(dataset.groundTruth()).isOk());
	ASSERT_TRUE((*recorder)->writeWords(dataset.words()).isOk());
	ASSERT_TRUE((*recorder)->writeLandmarksGt(dataset.landmarksGt()).isOk());
	ASSERT_TRUE((*recorder)->close().isOk());
}

std::vector<std::string> relativeFiles(const std::string &root)
{
	std::vector<std::string> files;
	for (const auto &entry : fs::recursive_directory_iterator(root))
		if (entry.is_regular_file())
			files.push_back(fs::relative(entry.path(), root).string());
	std::sort(files.begin(), files.end());
	return files;
}

TEST(Recorder, RecordingOfARecordingIsByteIdentical)
{
	test::TempDir dir;
	copyReplay(test::tinyReplayDir(), dir / "a");
	copyReplay(dir / "a", dir / "b");
	const std::vector<std::string> a = relativeFiles(dir / "a");
	const std::vector<std::string> b = relativeFiles(dir / "b");
	ASSERT_EQ(a, b);
	EXPECT_EQ(a.size(), 9u + 20u); /* 9 text files and 20 images */
	for (const std::string &file : a)
		EXPECT_EQ(test::readText(dir / ("a/" + file)), test::readText(dir / ("b/" + file))) << file;
}

TEST(Recorder, RecordingPreservesEverySample)
{
	test::TempDir dir;
	copyReplay(test::tinyReplayDir(), dir / "a");
	Expected<ReplayDataset> original = ReplayDataset::open(test::tinyReplayDir());
	Expected<ReplayDataset> copy = ReplayDataset::open(dir / "a");
	ASSERT_TRUE(original && copy) << copy.status().toString();
	EXPECT_EQ(copy->calibration(), original->calibration());
	EXPECT_EQ(copy->odometry(), original->odometry());
	EXPECT_EQ(copy->imu(), original->imu());
	EXPECT_EQ(copy->groundTruth(), original->groundTruth());
	EXPECT_EQ(copy->lexicon(), original->lexicon());
	EXPECT_EQ(copy->words(), original->words());
	EXPECT_EQ(copy->landmarksGt(), original->landmarksGt());
	ASSERT_EQ(copy->rgb().size(), original->rgb().size());
	for (std::size_t i = 0; i < copy->rgb().size(); ++i) {
		EXPECT_EQ(copy->rgb()[i].timestamp, original->rgb()[i].timestamp);
		/* Same names as the TUM-style original: images are named by timestamp. */
		EXPECT_EQ(copy->rgb()[i].path, original->rgb()[i].path);
	}

	/* Pixels: decode both and compare the streams. */
	auto a = std::move(*ReplaySource::open(test::tinyReplayDir()));
	auto b = std::move(*ReplaySource::open(dir / "a"));
	Sample sa, sb;
	while (a->next(sa).isOk()) {
		ASSERT_TRUE(b->next(sb).isOk());
		ASSERT_EQ(sa.index(), sb.index());
		ASSERT_EQ(sampleTimestamp(sa), sampleTimestamp(sb));
		if (auto *fa = std::get_if<RgbFrame>(&sa)) {
			auto &fb = std::get<RgbFrame>(sb);
			EXPECT_EQ(0, std::memcmp(fa->buffer.data(), fb.buffer.data(), fa->buffer.size()));
		} else if (auto *da = std::get_if<DepthFrame>(&sa)) {
			auto &db = std::get<DepthFrame>(sb);
			EXPECT_EQ(0, std::memcmp(da->buffer.data(), db.buffer.data(), da->buffer.size()));
		}
	}
	EXPECT_EQ(b->next(sb).code(), StatusCode::kEndOfStream);
}

TEST(Recorder, RefusesToOverwriteAReplay)
{
	test::TempDir dir;
	copyReplay(test::tinyReplayDir(), dir / "a");
	Expected<ReplayDataset> dataset = ReplayDataset::open(dir / "a");
	ASSERT_TRUE(dataset);
	Expected<std::unique_ptr<Recorder>> again = Recorder::create(dir / "a", dataset->calibration());
	ASSERT_FALSE(again);
	EXPECT_EQ(again.status().code(), StatusCode::kFailedPrecondition);
}

TEST(Recorder, RejectsBackwardTimestampsAndWrongSizes)
{
	test::TempDir dir;
	Calibration calibration;
	calibration.rgb.width = 4;
	calibration.rgb.height = 2;
	calibration.depth.width = 2;
	calibration.depth.height = 2;
	Expected<std::unique_ptr<Recorder>> recorder = Recorder::create(dir / "r", calibration);
	ASSERT_TRUE(recorder);
	ASSERT_TRUE((*recorder)->write(ImuSample{2000, {}, {}}).isOk());
	Status back = (*recorder)->write(ImuSample{1000, {}, {}});
	EXPECT_EQ(back.code(), StatusCode::kInvalidArgument);
	RgbFrame wrong;
	wrong.width = 8;
	wrong.height = 2;
	EXPECT_EQ((*recorder)->write(wrong).code(), StatusCode::kInvalidArgument);
	EXPECT_FALSE((*recorder)->close().isOk()) << "close reports the first error";
}

} /* namespace */
} /* namespace wayword::hal */
