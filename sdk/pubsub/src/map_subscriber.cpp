#include "wayword/pubsub/map_subscriber.h"

#include <algorithm>

#include "dds_entities.h"
#include "ros_messages.h"

namespace wayword::pubsub {

namespace {

constexpr int kBatch = 16;

} /* namespace */

struct MapSubscriber::Impl {
	detail::Entity participant, poseTopic, mapTopic, detectionTopic;
	detail::Entity poseReader, mapReader, detectionReader, waitset;
};

MapSubscriber::MapSubscriber(std::unique_ptr<Impl> impl, int domain) : impl_(std::move(impl)), domain_(domain) {}
MapSubscriber::~MapSubscriber() = default;

Expected<std::unique_ptr<MapSubscriber>> MapSubscriber::create(const PubsubConfig &config)
{
	Expected<dds_domainid_t> domain = detail::domainOf(config);
	if (!domain)
		return domain.status();
	auto impl = std::make_unique<Impl>();
	Expected<detail::Entity> participant = detail::createParticipant(*domain);
	if (!participant)
		return participant.status();
	impl->participant = std::move(*participant);
	const std::string &p = config.topic_prefix;
	struct Spec {
		detail::Entity &topic, &reader;
		const dds_topic_descriptor_t *descriptor;
		std::string name;
		detail::Reliability reliability;
		int depth;
	} specs[] = {
		{impl->poseTopic, impl->poseReader, &geometry_msgs_msg_dds__PoseStamped__desc, p + "/pose", detail::Reliability::kBestEffort, 4},
		{impl->mapTopic, impl->mapReader, &wayword_msgs_msg_dds__TextLandmarkArray__desc, p + "/landmarks",
		 detail::Reliability::kReliableLatched, 1},
		{impl->detectionTopic, impl->detectionReader, &wayword_msgs_msg_dds__TextDetection__desc, p + "/detections",
		 detail::Reliability::kBestEffort, 64},
	};
	const dds_entity_t waitset = dds_create_waitset(impl->participant.get());
	if (waitset < 0)
		return detail::ddsError("cannot create a waitset", waitset);
	impl->waitset = detail::Entity(waitset);
	for (Spec &spec : specs) {
		Expected<detail::Entity> topic = detail::createTopic(impl->participant, spec.descriptor, spec.name);
		if (!topic)
			return topic.status();
		spec.topic = std::move(*topic);
		Expected<detail::Entity> reader = detail::createReader(impl->participant, spec.topic, spec.reliability, spec.depth);
		if (!reader)
			return reader.status();
		spec.reader = std::move(*reader);
		dds_return_t rc = dds_set_status_mask(spec.reader.get(), DDS_DATA_AVAILABLE_STATUS);
		if (rc >= 0)
			rc = dds_waitset_attach(waitset, spec.reader.get(), spec.reader.get());
		if (rc < 0)
			return detail::ddsError("cannot wait on " + spec.name, rc);
	}
	return std::unique_ptr<MapSubscriber>(new MapSubscriber(std::move(impl), static_cast<int>(*domain)));
}

Expected<bool> MapSubscriber::poll(Duration timeout)
{
	Impl &m = *impl_;
	detections_.clear();
	dds_attach_t triggered[3];
	const dds_return_t woken = dds_waitset_wait(m.waitset.get(), triggered, 3, timeout);
	if (woken < 0) {
		++stats_.read_errors;
		return detail::ddsError("waiting for data", woken);
	}
	bool newMap = false;
	void *samples[kBatch] = {};
	dds_sample_info_t infos[kBatch];

	dds_return_t n = dds_take(m.mapReader.get(), samples, infos, kBatch, kBatch);
	for (dds_return_t i = 0; i < n; ++i) {
		if (!infos[i].valid_data)
			continue;
		const auto *in = static_cast<const wayword_msgs_msg_dds__TextLandmarkArray_ *>(samples[i]);
		map_.resize(in->landmarks._length);
		for (std::uint32_t k = 0; k < in->landmarks._length; ++k) {
			const wayword_msgs_msg_dds__TextLandmark_ &l = in->landmarks._buffer[k];
			LandmarkMessage &out = map_[k];
			out.id = l.id;
			out.setText(l.text ? l.text : "");
			out.position = {l.position.x, l.position.y, l.position.z};
			std::copy(l.covariance, l.covariance + 9, out.covariance.begin());
			out.observations = l.observation_count;
			out.last_seen = detail::stampOf(l.last_seen.sec, l.last_seen.nanosec);
		}
		mapStamp_ = detail::stampOf(in->header.stamp.sec, in->header.stamp.nanosec);
		latency_.record(std::max<Duration>(0, dds_time() - infos[i].source_timestamp));
		++stats_.maps;
		newMap = true;
	}
	if (n > 0)
		dds_return_loan(m.mapReader.get(), samples, n);
	else if (n < 0)
		++stats_.read_errors;

	std::fill(std::begin(samples), std::end(samples), nullptr);
	n = dds_take(m.poseReader.get(), samples, infos, kBatch, kBatch);
	for (dds_return_t i = 0; i < n; ++i) {
		if (!infos[i].valid_data)
			continue;
		const auto *in = static_cast<const geometry_msgs_msg_dds__PoseStamped_ *>(samples[i]);
		PoseMessage pose;
		pose.timestamp = detail::stampOf(in->header.stamp.sec, in->header.stamp.nanosec);
		pose.translation = {in->pose.position.x, in->pose.position.y, in->pose.position.z};
		pose.rotation = {in->pose.orientation.x, in->pose.orientation.y, in->pose.orientation.z, in->pose.orientation.w};
		lastPose_ = pose;
		++stats_.poses;
	}
	if (n > 0)
		dds_return_loan(m.poseReader.get(), samples, n);
	else if (n < 0)
		++stats_.read_errors;

	std::fill(std::begin(samples), std::end(samples), nullptr);
	n = dds_take(m.detectionReader.get(), samples, infos, kBatch, kBatch);
	for (dds_return_t i = 0; i < n; ++i) {
		if (!infos[i].valid_data)
			continue;
		const auto *in = static_cast<const wayword_msgs_msg_dds__TextDetection_ *>(samples[i]);
		DetectionMessage d;
		d.timestamp = detail::stampOf(in->header.stamp.sec, in->header.stamp.nanosec);
		const std::string_view text = in->text ? in->text : "";
		std::copy_n(text.data(), std::min<std::size_t>(text.size(), kMaxText), d.text.begin());
		d.score = in->score;
		std::copy(in->quad, in->quad + 8, d.quad.begin());
		d.has_point = in->has_point;
		d.point_camera = {in->point_camera.x, in->point_camera.y, in->point_camera.z};
		d.verified_by_map = in->verified_by_map;
		detections_.push_back(d);
		++stats_.detections;
	}
	if (n > 0)
		dds_return_loan(m.detectionReader.get(), samples, n);
	else if (n < 0)
		++stats_.read_errors;
	return newMap;
}

int MapSubscriber::mapPublishers() const
{
	dds_subscription_matched_status_t status{};
	if (dds_get_subscription_matched_status(impl_->mapReader.get(), &status) < 0)
		return 0;
	return static_cast<int>(status.current_count);
}

} /* namespace wayword::pubsub */
