// DDS on loopback only (tests/data/cyclonedds_loopback.xml: interface lo, no
// multicast), a domain and topic prefix of its own per test, bounded waits.

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>
#include <unistd.h>

#include "wayword/core/clock.h"
#include "wayword/pubsub/map_publisher.h"
#include "wayword/pubsub/map_subscriber.h"

using namespace wayword;
using namespace wayword::pubsub;

namespace {

PubsubConfig testConfig(const char *name)
{
	setenv("CYCLONEDDS_URI", "file://" WAYWORD_DDS_LOOPBACK_CONFIG, 1);
	PubsubConfig config;
	config.domain = 100 + static_cast<int>(getpid() % 100);
	config.topic_prefix = std::string("rt/wayword_test_") + name + "_" + std::to_string(getpid());
	config.max_landmarks = 8;
	return config;
}

std::vector<LandmarkMessage> someLandmarks(int n)
{
	std::vector<LandmarkMessage> map(static_cast<std::size_t>(n));
	for (int i = 0; i < n; ++i) {
		LandmarkMessage &l = map[static_cast<std::size_t>(i)];
		l.id = static_cast<std::uint32_t>(i);
		l.setText(i % 2 ? "EXIT" : "ROOM 213");
		l.position = {1.0 * i, 2.0, 1.5};
		l.covariance = {0.01, 0, 0, 0, 0.01, 0, 0, 0, 0.02};
		l.observations = static_cast<std::uint32_t>(3 + i);
		l.last_seen = 1000 * kNanosecondsPerSecond + i;
	}
	return map;
}

/* Polls until `done` or ten seconds: discovery on loopback takes some milliseconds. */
template<typename Done>
bool pollUntil(MapSubscriber &subscriber, Done done)
{
	const Timestamp deadline = MonotonicClock::now() + 10 * kNanosecondsPerSecond;
	while (MonotonicClock::now() < deadline) {
		if (!subscriber.poll(50'000'000))
			return false;
		if (done())
			return true;
	}
	return false;
}

} /* namespace */

TEST(MapPubsub, LateSubscriberGetsTheWholeMapAtOnce)
{
	const PubsubConfig config = testConfig("late");
	Expected<std::unique_ptr<MapPublisher>> publisher = MapPublisher::create(config);
	ASSERT_TRUE(publisher) << publisher.status().toString();
	ASSERT_TRUE((*publisher)->publishMap(5 * kNanosecondsPerSecond, someLandmarks(3)));
	ASSERT_TRUE((*publisher)->publishMap(6 * kNanosecondsPerSecond, someLandmarks(5)));
	/* The subscriber joins after both maps were written: it gets the last one only. */
	Expected<std::unique_ptr<MapSubscriber>> subscriber = MapSubscriber::create(config);
	ASSERT_TRUE(subscriber) << subscriber.status().toString();
	ASSERT_TRUE(pollUntil(**subscriber, [&] { return (*subscriber)->stats().maps > 0; }));
	const auto &map = (*subscriber)->map();
	ASSERT_EQ(map.size(), 5u);
	EXPECT_EQ((*subscriber)->mapStamp(), 6 * kNanosecondsPerSecond);
	EXPECT_EQ(map[1].textView(), "EXIT");
	EXPECT_EQ(map[0].textView(), "ROOM 213");
	EXPECT_DOUBLE_EQ(map[4].position[0], 4.0);
	EXPECT_DOUBLE_EQ(map[2].covariance[8], 0.02);
	EXPECT_EQ(map[4].observations, 7u);
	EXPECT_EQ((*subscriber)->stats().maps, 1u);
}

TEST(MapPubsub, EveryReliableMapUpdateArrives)
{
	const PubsubConfig config = testConfig("reliable");
	Expected<std::unique_ptr<MapPublisher>> publisher = MapPublisher::create(config);
	Expected<std::unique_ptr<MapSubscriber>> subscriber = MapSubscriber::create(config);
	ASSERT_TRUE(publisher && subscriber);
	const Timestamp deadline = MonotonicClock::now() + 10 * kNanosecondsPerSecond;
	while ((*publisher)->mapSubscribers() == 0 && MonotonicClock::now() < deadline)
		sleepUntil(MonotonicClock::now() + 5'000'000);
	ASSERT_EQ((*publisher)->mapSubscribers(), 1);
	/* Depth 1: a slow reader sees the newest map; read after each write, it sees all. */
	for (int k = 1; k <= 20; ++k) {
		ASSERT_TRUE((*publisher)->publishMap(k * kNanosecondsPerSecond, someLandmarks(1 + k % 8)));
		ASSERT_TRUE(pollUntil(**subscriber, [&] { return (*subscriber)->mapStamp() == k * kNanosecondsPerSecond; })) << k;
		EXPECT_EQ((*subscriber)->map().size(), static_cast<std::size_t>(1 + k % 8));
	}
	EXPECT_EQ((*subscriber)->stats().maps, 20u);
	EXPECT_GT((*subscriber)->latency().summary().count, 0u);
	/* More landmarks than the message holds: truncated and counted, not a crash. */
	ASSERT_TRUE((*publisher)->publishMap(30 * kNanosecondsPerSecond, someLandmarks(12)));
	EXPECT_EQ((*publisher)->stats().landmarks_truncated, 4u);
}

TEST(MapPubsub, PosesAndDetections)
{
	const PubsubConfig config = testConfig("pose");
	Expected<std::unique_ptr<MapPublisher>> publisher = MapPublisher::create(config);
	Expected<std::unique_ptr<MapSubscriber>> subscriber = MapSubscriber::create(config);
	ASSERT_TRUE(publisher && subscriber);
	PoseMessage pose;
	pose.translation = {1, 2, 3};
	pose.rotation = {0, 0, 0.6, 0.8};
	DetectionMessage detection;
	std::copy_n("FOUR", 5, detection.text.begin());
	detection.score = 0.9f;
	detection.has_point = true;
	detection.point_camera = {0.1, 0.2, 2.0};
	detection.verified_by_map = true;
	bool seenPose = false, seenDetection = false;
	const Timestamp deadline = MonotonicClock::now() + 10 * kNanosecondsPerSecond;
	/* Best effort: keep writing until both came (discovery first). */
	while (!(seenPose && seenDetection) && MonotonicClock::now() < deadline) {
		pose.timestamp += 1000;
		ASSERT_TRUE((*publisher)->publishPose(pose));
		ASSERT_TRUE((*publisher)->publishDetection(detection));
		ASSERT_TRUE((*subscriber)->poll(20'000'000));
		if ((*subscriber)->lastPose())
			seenPose = (*subscriber)->lastPose()->translation[2] == 3.0 && (*subscriber)->lastPose()->rotation[3] == 0.8;
		for (const DetectionMessage &d : (*subscriber)->detections())
			seenDetection = seenDetection || (std::string_view(d.text.data()) == "FOUR" && d.point_camera[2] == 2.0 && d.verified_by_map);
	}
	EXPECT_TRUE(seenPose);
	EXPECT_TRUE(seenDetection);
}

TEST(MapPubsub, BadDomainAndConfigurationAreErrors)
{
	PubsubConfig config = testConfig("bad");
	config.domain = -1;
	setenv("ROS_DOMAIN_ID", "seven", 1);
	Expected<std::unique_ptr<MapPublisher>> publisher = MapPublisher::create(config);
	ASSERT_FALSE(publisher);
	EXPECT_NE(publisher.status().message().find("ROS_DOMAIN_ID"), std::string::npos);
	unsetenv("ROS_DOMAIN_ID");
	/* A configuration Cyclone cannot use: the error says DDS and where to look. */
	setenv("CYCLONEDDS_URI", "<CycloneDDS><Domain><General><Interfaces><NetworkInterface name=\"no-such-if0\"/></Interfaces></General></Domain></CycloneDDS>", 1);
	config.domain = 150 + static_cast<int>(getpid() % 50);
	Expected<std::unique_ptr<MapSubscriber>> subscriber = MapSubscriber::create(config);
	ASSERT_FALSE(subscriber);
	EXPECT_NE(subscriber.status().message().find("CYCLONEDDS_URI"), std::string::npos);
}
