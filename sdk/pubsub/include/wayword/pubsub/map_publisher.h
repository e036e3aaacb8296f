#pragma once

#include <cstdint>
#include <memory>
#include <span>

#include "wayword/core/status.h"
#include "wayword/pubsub/messages.h"

namespace wayword::pubsub {

struct PublisherStats {
	std::uint64_t poses = 0;
	std::uint64_t detections = 0;
	std::uint64_t maps = 0;
	std::uint64_t write_errors = 0;      /* dds_write failed: counted, the run goes on */
	std::uint64_t landmarks_truncated = 0; /* beyond max_landmarks, left out of a map */
};

/*
 * MapPublisher: Wayword's results on DDS topics ROS 2 tools read directly (see
 * PubsubConfig for names and QoS). The map goes out whole each time: the
 * TextLandmarkArray and a MarkerArray of TEXT_VIEW_FACING markers with the words in
 * place, both reliable and transient local with depth 1, so a late subscriber gets
 * the current map at once.
 *
 * The message buffers (max_landmarks landmarks and markers with their strings) are
 * allocated in create(); publishing copies into them (Cyclone's serialisation
 * itself allocates per write, inside DDS).
 *
 * Thread contract: thread-bound (the publisher thread). Ownership: owns its DDS
 * participant and every entity under it.
 */
class MapPublisher
{
public:
	static Expected<std::unique_ptr<MapPublisher>> create(const PubsubConfig &config = {});
	~MapPublisher();
	MapPublisher(const MapPublisher &) = delete;
	MapPublisher &operator=(const MapPublisher &) = delete;

	Status publishPose(const PoseMessage &pose);
	Status publishDetection(const DetectionMessage &detection);
	Status publishMap(Timestamp stamp, std::span<const LandmarkMessage> landmarks);

	/* Subscribers currently matched to the map topic (for tests and status lines). */
	int mapSubscribers() const;
	const PublisherStats &stats() const { return stats_; }
	int domain() const { return domain_; }

private:
	struct Impl;
	explicit MapPublisher(std::unique_ptr<Impl> impl, int domain);
	std::unique_ptr<Impl> impl_;
	PublisherStats stats_;
	int domain_ = 0;
};

} /* namespace wayword::pubsub */
