#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "wayword/core/stage_timer.h"
#include "wayword/core/status.h"
#include "wayword/pubsub/messages.h"

namespace wayword::pubsub {

struct SubscriberStats {
	std::uint64_t maps = 0;
	std::uint64_t poses = 0;
	std::uint64_t detections = 0;
	std::uint64_t read_errors = 0;
};

/*
 * MapSubscriber: the C++ API companion apps link against. It subscribes to the
 * topics MapPublisher writes (same PubsubConfig), with matching QoS: the map
 * reliable and transient local, so the current map arrives as soon as it matches
 * a running publisher.
 *
 * poll() waits for data (a DDS waitset; no listener threads) and takes what came:
 * the newest map replaces map(), poses and detections are kept from the last poll.
 * Publish-to-receive latency (the writer's source timestamp to now, both wall
 * clock on one machine) is kept per map in latency().
 *
 * Thread contract: thread-bound. Ownership: owns its DDS participant.
 */
class MapSubscriber
{
public:
	static Expected<std::unique_ptr<MapSubscriber>> create(const PubsubConfig &config = {});
	~MapSubscriber();
	MapSubscriber(const MapSubscriber &) = delete;
	MapSubscriber &operator=(const MapSubscriber &) = delete;

	/* Waits up to `timeout` (ns); true when a new map arrived. */
	Expected<bool> poll(Duration timeout);

	const std::vector<LandmarkMessage> &map() const { return map_; }
	Timestamp mapStamp() const { return mapStamp_; }
	const std::optional<PoseMessage> &lastPose() const { return lastPose_; }
	const std::vector<DetectionMessage> &detections() const { return detections_; }
	const SubscriberStats &stats() const { return stats_; }
	const StageTimer &latency() const { return latency_; }
	/* Writers currently matched to the map topic. */
	int mapPublishers() const;
	int domain() const { return domain_; }

private:
	struct Impl;
	MapSubscriber(std::unique_ptr<Impl> impl, int domain);
	std::unique_ptr<Impl> impl_;
	std::vector<LandmarkMessage> map_;
	Timestamp mapStamp_ = 0;
	std::optional<PoseMessage> lastPose_;
	std::vector<DetectionMessage> detections_;
	SubscriberStats stats_;
	StageTimer latency_{"publish_to_receive", 4096};
	int domain_ = 0;
};

} /* namespace wayword::pubsub */
