// The pipeline's four threads on a real replay source (tests/data/tiny_replay) and
// faulty variants of it: missing depth, a VIO gap, a stalled publisher.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "temp_dir.h"
#include "wayword/hal/open_source.h"
#include "wayword/pipeline/pipeline.h"

using namespace wayword;
using namespace wayword::pipeline;

namespace {

const std::string kTiny = std::string(WAYWORD_TEST_DATA_DIR) + "/tiny_replay";

/* A copy of the tiny replay whose `file` keeps only the lines `keep` accepts. */
std::string variant(const test::TempDir &dir, const std::string &file, bool (*keep)(int line, const std::string &text))
{
	const std::string copy = dir.path() + "/replay";
	std::filesystem::copy(kTiny, copy, std::filesystem::copy_options::recursive);
	std::ifstream in(kTiny + "/" + file);
	std::ostringstream kept;
	int n = 0;
	for (std::string line; std::getline(in, line);)
		if (line.empty() || line[0] == '#' || keep(n++, line))
			kept << line << '\n';
	std::ofstream(copy + "/" + file) << kept.str();
	return copy;
}

/* Counts what the publisher stage hands out; optionally slow, to stall its stage. */
class CountingSink final : public PipelineSink
{
public:
	explicit CountingSink(int delay_ms = 0) : delay_(delay_ms) {}
	void onPose(Timestamp, const Eigen::Isometry3d &) override { ++poses; wait(); }
	void onDetection(const mapping::WordObservation &d) override
	{
		++detections;
		if (d.near_miss)
			nearMisses.emplace_back(d.text.view());
	}
	void onLandmark(const LandmarkState &) override { ++landmarks; }
	void onMapComplete(Timestamp) override { ++maps; }
	int poses = 0, detections = 0, landmarks = 0, maps = 0;
	std::vector<std::string> nearMisses; /* texts of the near misses published (verified by the map) */

private:
	void wait() const
	{
		if (delay_)
			std::this_thread::sleep_for(std::chrono::milliseconds(delay_));
	}
	int delay_;
};

struct PipelineRun {
	std::unique_ptr<hal::Source> source;
	std::unique_ptr<Pipeline> pipeline;
};

PipelineRun runOn(const std::string &uri, const PipelineConfig &config, PipelineSink *sink)
{
	PipelineRun run;
	Expected<std::unique_ptr<hal::Source>> source = hal::openSource(uri);
	EXPECT_TRUE(source) << source.status().toString();
	if (!source)
		return run;
	run.source = std::move(*source);
	Expected<std::unique_ptr<Pipeline>> pipeline = Pipeline::create(*run.source, config);
	EXPECT_TRUE(pipeline) << pipeline.status().toString();
	if (!pipeline)
		return run;
	run.pipeline = std::move(*pipeline);
	if (sink)
		run.pipeline->addSink(sink);
	const Status status = run.pipeline->run();
	EXPECT_TRUE(status) << status.toString();
	return run;
}

} /* namespace */

TEST(Pipeline, EveryFrameThroughAllStages)
{
	CountingSink sink;
	const PipelineRun run = runOn("replay:" + kTiny, PipelineConfig{}, &sink);
	ASSERT_TRUE(run.pipeline);
	const PipelineStats &s = run.pipeline->stats();
	EXPECT_TRUE(s.flow_blocking); /* a replay as fast as possible waits for the spotter */
	EXPECT_EQ(s.rgb_frames, 10u);
	EXPECT_EQ(s.spotted_frames, 10u);
	EXPECT_EQ(s.frames_dropped_spotter + s.words_dropped + s.events_dropped + s.updates_dropped, 0u);
	EXPECT_EQ(run.pipeline->mapper().frames().size(), 10u);
	EXPECT_EQ(sink.poses, 10);
	EXPECT_EQ(sink.detections, static_cast<int>(s.detections + s.near_misses_verified));
	EXPECT_EQ(s.frames_without_depth, 0u);
	EXPECT_EQ(run.pipeline->spotTimer().summary().count, 10u);
}

TEST(Pipeline, MissingDepthIsCountedNotFatal)
{
	test::TempDir dir;
	const std::string replay = variant(dir, "depth.txt", [](int line, const std::string &) { return line % 2 == 0; });
	const PipelineRun run = runOn("replay:" + replay, PipelineConfig{}, nullptr);
	ASSERT_TRUE(run.pipeline);
	EXPECT_EQ(run.pipeline->stats().frames_without_depth, 5u);
	EXPECT_EQ(run.pipeline->stats().spotted_frames, 10u);
	EXPECT_EQ(run.pipeline->mapper().frames().size(), 10u);
}

TEST(Pipeline, VioGapIsBridgedAndCounted)
{
	test::TempDir dir;
	/* No VIO for the middle second: frames there are placed with the last pose, then a jump. */
	const std::string replay = variant(dir, "odometry.txt", [](int line, const std::string &) { return line < 20 || line > 50; });
	const PipelineRun run = runOn("replay:" + replay, PipelineConfig{}, nullptr);
	ASSERT_TRUE(run.pipeline);
	const mapping::TextMapper &mapper = run.pipeline->mapper();
	EXPECT_EQ(mapper.frames().size(), 10u);
	EXPECT_EQ(run.pipeline->stats().vio_gaps, 1u);
	EXPECT_GE(mapper.stats().vio_jumps, 1u); /* the steps bridged across the gap are trusted like jumps */
	for (int i = 0; i < static_cast<int>(mapper.frames().size()); ++i)
		EXPECT_TRUE(mapper.framePose(i).translation().allFinite());
}

TEST(Pipeline, StalledPublisherDropsOldestUpdatesCounted)
{
	PipelineConfig config;
	config.flow_control = "drop";
	config.stages.publish_queue = 1;
	CountingSink slow(30);
	const PipelineRun run = runOn("replay:" + kTiny, config, &slow);
	ASSERT_TRUE(run.pipeline);
	const PipelineStats &s = run.pipeline->stats();
	EXPECT_FALSE(s.flow_blocking);
	/* Ten poses into a queue of one behind a 30 ms sink: most are dropped, every drop counted. */
	EXPECT_GT(s.updates_dropped, 0u);
	EXPECT_EQ(static_cast<std::uint64_t>(slow.poses + slow.detections + slow.landmarks + slow.maps) + s.updates_dropped,
		  s.published_updates + s.updates_dropped);
	EXPECT_EQ(run.pipeline->mapper().frames().size(), 10u); /* the map is complete regardless */
}

TEST(Pipeline, RefusesSourcesItCannotMap)
{
	test::TempDir dir;
	const std::string replay = dir.path() + "/replay";
	std::filesystem::copy(kTiny, replay, std::filesystem::copy_options::recursive);
	std::filesystem::remove(replay + "/odometry.txt");
	Expected<std::unique_ptr<hal::Source>> source = hal::openSource("replay:" + replay);
	ASSERT_TRUE(source);
	Expected<std::unique_ptr<Pipeline>> pipeline = Pipeline::create(**source, PipelineConfig{});
	ASSERT_FALSE(pipeline);
	EXPECT_NE(pipeline.status().message().find("no VIO"), std::string::npos);
	PipelineConfig bad;
	bad.stages.frame_queue = 0;
	Expected<std::unique_ptr<hal::Source>> again = hal::openSource("replay:" + kTiny);
	ASSERT_TRUE(again);
	EXPECT_FALSE(Pipeline::create(**again, bad));
}

#ifdef WAYWORD_HAVE_SIM
/*
 * Thirty seconds of the simulated walk: the spotter hands on near misses, the map
 * verifies some against the landmarks it holds, and only those are published, each
 * of a word the map holds; without near misses asked for, none is handed on.
 */
TEST(Pipeline, PublishesOnlyTheNearMissesTheMapVerified)
{
	CountingSink sink;
	const PipelineRun run = runOn("sim:duration=30", PipelineConfig{}, &sink);
	ASSERT_TRUE(run.pipeline);
	const PipelineStats &s = run.pipeline->stats();
	EXPECT_GT(s.near_misses, 0u);
	EXPECT_GT(s.near_misses_verified, 0u);
	EXPECT_LT(s.near_misses_verified, s.near_misses);
	ASSERT_EQ(sink.nearMisses.size(), s.near_misses_verified);
	EXPECT_EQ(sink.detections, static_cast<int>(s.detections + s.near_misses_verified));
	for (const std::string &text : sink.nearMisses) {
		bool mapped = false;
		for (const mapping::TextLandmark &l : run.pipeline->mapper().landmarks())
			mapped = mapped || l.text.view() == text;
		EXPECT_TRUE(mapped) << text << ": a near miss published for a word the map does not hold";
	}
	EXPECT_EQ(run.pipeline->mapper().stats().near_misses_verified, s.near_misses_verified);

	PipelineConfig off;
	off.spotter.max_near_misses = 0;
	CountingSink plain;
	const PipelineRun without = runOn("sim:duration=30", off, &plain);
	ASSERT_TRUE(without.pipeline);
	EXPECT_EQ(without.pipeline->stats().near_misses, 0u);
	EXPECT_TRUE(plain.nearMisses.empty());
	EXPECT_EQ(without.pipeline->stats().detections, s.detections) << "near misses must not change what the spotter accepts";
}
#endif

/* A frame's motion blur from the VIO: a head turn streaks it along its rows, a walk straight on barely at all. */
TEST(Pipeline, MotionStreakFollowsTheTurnTheVioShows)
{
	const double fx = 1040.0, fy = 1040.0, exposure = 0.012;
	const Timestamp ta = 1'000'000'000, tb = ta + 33'333'333; /* two VIO poses at 30 Hz */
	Eigen::Isometry3d a = Eigen::Isometry3d::Identity();
	/* Turning about the camera's y axis (down) at 1 rad/s: a point ahead moves along x by fx tan(rate * exposure). */
	Eigen::Isometry3d b = a;
	b.linear() = Eigen::AngleAxisd(1.0 * 1e-9 * static_cast<double>(tb - ta), Eigen::Vector3d::UnitY()).toRotationMatrix();
	const Eigen::Vector2d turn = motionStreak(ta, a, tb, b, exposure, fx, fy);
	EXPECT_NEAR(std::abs(turn.x()), fx * std::tan(exposure), 0.01);
	EXPECT_NEAR(turn.y(), 0.0, 1e-9);
	EXPECT_LT(turn.x(), 0.0); /* turning right (about +y), the scene moves left in the image */
	/* Twice the rate, twice the streak. */
	Eigen::Isometry3d faster = a;
	faster.linear() = Eigen::AngleAxisd(2.0 * 1e-9 * static_cast<double>(tb - ta), Eigen::Vector3d::UnitY()).toRotationMatrix();
	EXPECT_NEAR(motionStreak(ta, a, tb, faster, exposure, fx, fy).x(), 2.0 * turn.x(), 0.02);
	/* Pitching (about x) streaks along the columns. */
	Eigen::Isometry3d pitch = a;
	pitch.linear() = Eigen::AngleAxisd(1.0 * 1e-9 * static_cast<double>(tb - ta), Eigen::Vector3d::UnitX()).toRotationMatrix();
	const Eigen::Vector2d nod = motionStreak(ta, a, tb, pitch, exposure, fx, fy);
	EXPECT_NEAR(std::abs(nod.y()), fy * std::tan(exposure), 0.01);
	EXPECT_NEAR(nod.x(), 0.0, 1e-9);
	/* Walking straight on at 1.4 m/s: the centre does not move at all. */
	Eigen::Isometry3d ahead = a;
	ahead.translation() = Eigen::Vector3d(0.0, 0.0, 1.4 * 1e-9 * static_cast<double>(tb - ta));
	EXPECT_NEAR(motionStreak(ta, a, tb, ahead, exposure, fx, fy).norm(), 0.0, 1e-9);
	/* No segment (the same time, or backwards): no streak. */
	EXPECT_EQ(motionStreak(ta, a, ta, b, exposure, fx, fy), Eigen::Vector2d::Zero());
	EXPECT_EQ(motionStreak(tb, b, ta, a, exposure, fx, fy), Eigen::Vector2d::Zero());
}
