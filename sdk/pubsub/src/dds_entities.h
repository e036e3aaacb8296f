#pragma once

// RAII for Cyclone DDS entities and the QoS Wayword uses. Private to pubsub.

#include <string>

#include <dds/dds.h>

#include "wayword/core/status.h"
#include "wayword/pubsub/messages.h"

namespace wayword::pubsub::detail {

/* Owns one dds_entity_t (participant, topic, writer, reader, waitset) and deletes it. */
class Entity
{
public:
	Entity() = default;
	explicit Entity(dds_entity_t handle) : handle_(handle) {}
	Entity(Entity &&other) noexcept : handle_(other.handle_) { other.handle_ = 0; }
	Entity &operator=(Entity &&other) noexcept;
	Entity(const Entity &) = delete;
	Entity &operator=(const Entity &) = delete;
	~Entity();
	dds_entity_t get() const { return handle_; }

private:
	dds_entity_t handle_ = 0;
};

/* The domain: config.domain, else ROS_DOMAIN_ID (0..232), else 0; a bad variable is an error. */
Expected<dds_domainid_t> domainOf(const PubsubConfig &config);

Expected<Entity> createParticipant(dds_domainid_t domain);
Expected<Entity> createTopic(const Entity &participant, const dds_topic_descriptor_t *descriptor, const std::string &name);

enum class Reliability { kBestEffort, kReliableLatched };
/* XCDR1 as ROS 2 uses; kReliableLatched: reliable, transient local, keep last 1. */
Expected<Entity> createWriter(const Entity &participant, const Entity &topic, Reliability reliability, int depth);
Expected<Entity> createReader(const Entity &participant, const Entity &topic, Reliability reliability, int depth);

/* "DDS: what: message of the return code" */
Status ddsError(const std::string &what, dds_return_t code);

void setStamp(Timestamp t, std::int32_t &sec, std::uint32_t &nanosec);
Timestamp stampOf(std::int32_t sec, std::uint32_t nanosec);

} /* namespace wayword::pubsub::detail */
