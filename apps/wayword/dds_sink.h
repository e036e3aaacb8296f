#pragma once

// The pipeline's publisher stage on DDS: poses, detections and the whole map as
// ROS 2-readable topics (wayword::pubsub).

#include <memory>
#include <vector>

#include "wayword/pipeline/pipeline.h"
#include "wayword/pubsub/map_publisher.h"

namespace wayword::app {

/*
 * DdsSink: a PipelineSink writing through a MapPublisher. Landmark updates are
 * gathered by id and the map goes out whole at each onMapComplete.
 *
 * Thread contract: called from the publisher thread only (PipelineSink).
 * Ownership: owns the publisher; the landmark table is sized at construction.
 */
class DdsSink final : public pipeline::PipelineSink
{
public:
	DdsSink(std::unique_ptr<pubsub::MapPublisher> publisher, int max_landmarks);
	void onPose(Timestamp timestamp, const Eigen::Isometry3d &T_world_camera) override;
	void onDetection(const mapping::WordObservation &detection) override;
	void onLandmark(const pipeline::LandmarkState &landmark) override;
	void onMapComplete(Timestamp timestamp) override;
	const pubsub::PublisherStats &stats() const { return publisher_->stats(); }
	int domain() const { return publisher_->domain(); }

private:
	std::unique_ptr<pubsub::MapPublisher> publisher_;
	std::vector<pubsub::LandmarkMessage> landmarks_;
	std::size_t count_ = 0;
};

} /* namespace wayword::app */
