#include "dds_sink.h"

#include <algorithm>

namespace wayword::app {

DdsSink::DdsSink(std::unique_ptr<pubsub::MapPublisher> publisher, int max_landmarks)
	: publisher_(std::move(publisher)), landmarks_(static_cast<std::size_t>(std::max(1, max_landmarks)))
{
}

/* Write errors are counted in the publisher's stats and reported at the end: the run goes on. */
void DdsSink::onPose(Timestamp timestamp, const Eigen::Isometry3d &T)
{
	pubsub::PoseMessage pose;
	pose.timestamp = timestamp;
	const Eigen::Quaterniond q(T.rotation());
	pose.translation = {T.translation().x(), T.translation().y(), T.translation().z()};
	pose.rotation = {q.x(), q.y(), q.z(), q.w()};
	(void)publisher_->publishPose(pose);
}

void DdsSink::onDetection(const mapping::WordObservation &d)
{
	pubsub::DetectionMessage message;
	message.timestamp = d.timestamp;
	const std::string_view text = d.text.view();
	std::copy_n(text.data(), std::min<std::size_t>(text.size(), pubsub::kMaxText), message.text.begin());
	message.score = d.score;
	message.quad = d.quad;
	message.has_point = d.has_point;
	message.point_camera = {d.point_camera.x(), d.point_camera.y(), d.point_camera.z()};
	message.verified_by_map = d.near_miss;
	(void)publisher_->publishDetection(message);
}

void DdsSink::onLandmark(const pipeline::LandmarkState &l)
{
	if (l.id < 0 || static_cast<std::size_t>(l.id) >= landmarks_.size())
		return;
	pubsub::LandmarkMessage &m = landmarks_[static_cast<std::size_t>(l.id)];
	m.id = static_cast<std::uint32_t>(l.id);
	m.setText(l.text.view());
	m.position = {l.position.x(), l.position.y(), l.position.z()};
	for (int r = 0; r < 3; ++r)
		for (int c = 0; c < 3; ++c)
			m.covariance[static_cast<std::size_t>(3 * r + c)] = l.covariance(r, c);
	m.observations = static_cast<std::uint32_t>(l.observations);
	m.last_seen = l.last_seen;
	count_ = std::max(count_, static_cast<std::size_t>(l.id) + 1);
}

void DdsSink::onMapComplete(Timestamp timestamp) { (void)publisher_->publishMap(timestamp, {landmarks_.data(), count_}); }

} /* namespace wayword::app */
