#include "wayword/pubsub/map_publisher.h"

#include <algorithm>
#include <vector>

#include "dds_entities.h"
#include "ros_messages.h"

namespace wayword::pubsub {

namespace {

constexpr int kTextViewFacing = 9;
constexpr int kDeleteAll = 3;

/* A string field pointing into storage we own (Cyclone only reads it when writing). */
void setString(char *&field, std::vector<char> &storage, std::size_t offset, std::string_view text)
{
	char *slot = storage.data() + offset * (kMaxText + 1);
	const std::size_t n = std::min<std::size_t>(text.size(), kMaxText);
	std::copy_n(text.data(), n, slot);
	slot[n] = '\0';
	field = slot;
}

} /* namespace */

struct MapPublisher::Impl {
	PubsubConfig config;
	detail::Entity participant, poseTopic, mapTopic, markerTopic, detectionTopic;
	detail::Entity poseWriter, mapWriter, markerWriter, detectionWriter;
	std::vector<wayword_msgs_msg_dds__TextLandmark_> landmarks;
	std::vector<visualization_msgs_msg_dds__Marker_> markers;
	std::vector<char> texts, frame;
	char emptyString[1] = {'\0'};
	char ns[16] = "wayword";
};

MapPublisher::MapPublisher(std::unique_ptr<Impl> impl, int domain) : impl_(std::move(impl)), domain_(domain) {}
MapPublisher::~MapPublisher() = default;

Expected<std::unique_ptr<MapPublisher>> MapPublisher::create(const PubsubConfig &config)
{
	if (config.max_landmarks < 1)
		return makeError(StatusCode::kInvalidArgument, "pubsub: max_landmarks must be at least 1");
	Expected<dds_domainid_t> domain = detail::domainOf(config);
	if (!domain)
		return domain.status();
	auto impl = std::make_unique<Impl>();
	impl->config = config;
	Expected<detail::Entity> participant = detail::createParticipant(*domain);
	if (!participant)
		return participant.status();
	impl->participant = std::move(*participant);
	const std::string &p = config.topic_prefix;
	struct TopicSpec {
		detail::Entity &topic, &writer;
		const dds_topic_descriptor_t *descriptor;
		std::string name;
		detail::Reliability reliability;
		int depth;
	} specs[] = {
		{impl->poseTopic, impl->poseWriter, &geometry_msgs_msg_dds__PoseStamped__desc, p + "/pose", detail::Reliability::kBestEffort, 1},
		{impl->mapTopic, impl->mapWriter, &wayword_msgs_msg_dds__TextLandmarkArray__desc, p + "/landmarks",
		 detail::Reliability::kReliableLatched, 1},
		{impl->markerTopic, impl->markerWriter, &visualization_msgs_msg_dds__MarkerArray__desc, p + "/landmark_markers",
		 detail::Reliability::kReliableLatched, 1},
		{impl->detectionTopic, impl->detectionWriter, &wayword_msgs_msg_dds__TextDetection__desc, p + "/detections",
		 detail::Reliability::kBestEffort, 16},
	};
	for (TopicSpec &spec : specs) {
		Expected<detail::Entity> topic = detail::createTopic(impl->participant, spec.descriptor, spec.name);
		if (!topic)
			return topic.status();
		spec.topic = std::move(*topic);
		Expected<detail::Entity> writer = detail::createWriter(impl->participant, spec.topic, spec.reliability, spec.depth);
		if (!writer)
			return writer.status();
		spec.writer = std::move(*writer);
	}
	const std::size_t n = static_cast<std::size_t>(config.max_landmarks);
	impl->landmarks.resize(n);
	impl->markers.resize(n + 1); /* a DELETEALL first: words that vanished from the map vanish in RViz */
	impl->texts.resize(2 * (n + 1) * (kMaxText + 1));
	impl->frame.assign(config.frame_id.begin(), config.frame_id.end());
	impl->frame.push_back('\0');
	return std::unique_ptr<MapPublisher>(new MapPublisher(std::move(impl), static_cast<int>(*domain)));
}

Status MapPublisher::publishPose(const PoseMessage &pose)
{
	geometry_msgs_msg_dds__PoseStamped_ sample{};
	detail::setStamp(pose.timestamp, sample.header.stamp.sec, sample.header.stamp.nanosec);
	sample.header.frame_id = impl_->frame.data();
	sample.pose.position = {pose.translation[0], pose.translation[1], pose.translation[2]};
	sample.pose.orientation = {pose.rotation[0], pose.rotation[1], pose.rotation[2], pose.rotation[3]};
	const dds_return_t rc = dds_write(impl_->poseWriter.get(), &sample);
	if (rc < 0) {
		++stats_.write_errors;
		return detail::ddsError("writing the pose", rc);
	}
	++stats_.poses;
	return Status::ok();
}

Status MapPublisher::publishDetection(const DetectionMessage &d)
{
	wayword_msgs_msg_dds__TextDetection_ sample{};
	detail::setStamp(d.timestamp, sample.header.stamp.sec, sample.header.stamp.nanosec);
	sample.header.frame_id = impl_->frame.data();
	char text[kMaxText + 1];
	std::copy(d.text.begin(), d.text.end(), text);
	sample.text = text;
	sample.score = d.score;
	std::copy(d.quad.begin(), d.quad.end(), sample.quad);
	sample.has_point = d.has_point;
	sample.point_camera = {d.point_camera[0], d.point_camera[1], d.point_camera[2]};
	sample.verified_by_map = d.verified_by_map;
	const dds_return_t rc = dds_write(impl_->detectionWriter.get(), &sample);
	if (rc < 0) {
		++stats_.write_errors;
		return detail::ddsError("writing a detection", rc);
	}
	++stats_.detections;
	return Status::ok();
}

Status MapPublisher::publishMap(Timestamp stamp, std::span<const LandmarkMessage> landmarks)
{
	Impl &m = *impl_;
	std::size_t count = landmarks.size();
	if (count > m.landmarks.size()) {
		stats_.landmarks_truncated += count - m.landmarks.size();
		count = m.landmarks.size();
	}
	wayword_msgs_msg_dds__TextLandmarkArray_ map{};
	detail::setStamp(stamp, map.header.stamp.sec, map.header.stamp.nanosec);
	map.header.frame_id = m.frame.data();
	visualization_msgs_msg_dds__MarkerArray_ markers{};
	visualization_msgs_msg_dds__Marker_ &clear = m.markers[0];
	clear = visualization_msgs_msg_dds__Marker_{};
	clear.header = map.header;
	clear.ns = m.ns;
	clear.action = kDeleteAll;
	clear.pose.orientation.w = 1.0;
	clear.text = m.emptyString;
	clear.mesh_resource = m.emptyString;
	for (std::size_t i = 0; i < count; ++i) {
		const LandmarkMessage &in = landmarks[i];
		wayword_msgs_msg_dds__TextLandmark_ &out = m.landmarks[i];
		out = wayword_msgs_msg_dds__TextLandmark_{};
		out.id = in.id;
		setString(out.text, m.texts, i, in.textView());
		out.position = {in.position[0], in.position[1], in.position[2]};
		std::copy(in.covariance.begin(), in.covariance.end(), out.covariance);
		out.observation_count = in.observations;
		detail::setStamp(in.last_seen, out.last_seen.sec, out.last_seen.nanosec);

		visualization_msgs_msg_dds__Marker_ &marker = m.markers[i + 1];
		marker = visualization_msgs_msg_dds__Marker_{};
		marker.header = map.header;
		marker.ns = m.ns;
		marker.id = static_cast<std::int32_t>(in.id);
		marker.type = kTextViewFacing;
		marker.action = 0;
		marker.pose.position = out.position;
		marker.pose.orientation.w = 1.0;
		marker.scale.z = 0.15; /* text height in metres */
		marker.color = {1.0f, 0.45f, 0.1f, 1.0f};
		marker.frame_locked = false;
		setString(marker.text, m.texts, m.landmarks.size() + 1 + i, in.textView());
		marker.mesh_resource = m.emptyString;
	}
	map.landmarks._buffer = m.landmarks.data();
	map.landmarks._length = map.landmarks._maximum = static_cast<std::uint32_t>(count);
	map.landmarks._release = false;
	markers.markers._buffer = m.markers.data();
	markers.markers._length = markers.markers._maximum = static_cast<std::uint32_t>(count + 1);
	markers.markers._release = false;
	dds_return_t rc = dds_write(m.mapWriter.get(), &map);
	if (rc >= 0)
		rc = dds_write(m.markerWriter.get(), &markers);
	if (rc < 0) {
		++stats_.write_errors;
		return detail::ddsError("writing the map", rc);
	}
	++stats_.maps;
	return Status::ok();
}

int MapPublisher::mapSubscribers() const
{
	dds_publication_matched_status_t status{};
	if (dds_get_publication_matched_status(impl_->mapWriter.get(), &status) < 0)
		return 0;
	return static_cast<int>(status.current_count);
}

} /* namespace wayword::pubsub */
