#include "dds_entities.h"

#include <cerrno>
#include <cstdlib>

namespace wayword::pubsub::detail {

Entity &Entity::operator=(Entity &&other) noexcept
{
	if (this != &other) {
		if (handle_ > 0)
			dds_delete(handle_);
		handle_ = other.handle_;
		other.handle_ = 0;
	}
	return *this;
}

Entity::~Entity()
{
	if (handle_ > 0)
		dds_delete(handle_);
}

Status ddsError(const std::string &what, dds_return_t code)
{
	return makeError(StatusCode::kUnavailable, "DDS: ", what, ": ", dds_strretcode(code),
			 " (check CYCLONEDDS_URI and ROS_DOMAIN_ID)");
}

Expected<dds_domainid_t> domainOf(const PubsubConfig &config)
{
	if (config.domain >= 0)
		return static_cast<dds_domainid_t>(config.domain);
	const char *text = std::getenv("ROS_DOMAIN_ID");
	if (!text || !*text)
		return dds_domainid_t{0};
	char *end = nullptr;
	errno = 0;
	const long value = std::strtol(text, &end, 10);
	if (errno != 0 || *end != '\0' || value < 0 || value > 232)
		return makeError(StatusCode::kInvalidArgument, "ROS_DOMAIN_ID='", text, "': expected a whole number in 0..232");
	return static_cast<dds_domainid_t>(value);
}

Expected<Entity> createParticipant(dds_domainid_t domain)
{
	const dds_entity_t participant = dds_create_participant(domain, nullptr, nullptr);
	if (participant < 0)
		return ddsError("cannot create a participant on domain " + std::to_string(domain), participant);
	return Entity(participant);
}

Expected<Entity> createTopic(const Entity &participant, const dds_topic_descriptor_t *descriptor, const std::string &name)
{
	const dds_entity_t topic = dds_create_topic(participant.get(), descriptor, name.c_str(), nullptr, nullptr);
	if (topic < 0)
		return ddsError("cannot create topic " + name, topic);
	return Entity(topic);
}

namespace {

dds_qos_t *qosFor(Reliability reliability, int depth)
{
	dds_qos_t *qos = dds_create_qos();
	if (reliability == Reliability::kReliableLatched) {
		dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
		dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
		dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
	} else {
		dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
		dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
		dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, depth);
	}
	const dds_data_representation_id_t xcdr1[] = {DDS_DATA_REPRESENTATION_XCDR1};
	dds_qset_data_representation(qos, 1, xcdr1);
	return qos;
}

} /* namespace */

Expected<Entity> createWriter(const Entity &participant, const Entity &topic, Reliability reliability, int depth)
{
	dds_qos_t *qos = qosFor(reliability, depth);
	const dds_entity_t writer = dds_create_writer(participant.get(), topic.get(), qos, nullptr);
	dds_delete_qos(qos);
	if (writer < 0)
		return ddsError("cannot create a writer", writer);
	return Entity(writer);
}

Expected<Entity> createReader(const Entity &participant, const Entity &topic, Reliability reliability, int depth)
{
	dds_qos_t *qos = qosFor(reliability, depth);
	const dds_entity_t reader = dds_create_reader(participant.get(), topic.get(), qos, nullptr);
	dds_delete_qos(qos);
	if (reader < 0)
		return ddsError("cannot create a reader", reader);
	return Entity(reader);
}

void setStamp(Timestamp t, std::int32_t &sec, std::uint32_t &nanosec)
{
	sec = static_cast<std::int32_t>(t / kNanosecondsPerSecond);
	nanosec = static_cast<std::uint32_t>(t % kNanosecondsPerSecond);
}

Timestamp stampOf(std::int32_t sec, std::uint32_t nanosec)
{
	return static_cast<Timestamp>(sec) * kNanosecondsPerSecond + static_cast<Timestamp>(nanosec);
}

} /* namespace wayword::pubsub::detail */
