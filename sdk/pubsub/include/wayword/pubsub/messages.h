#pragma once

// What Wayword publishes, as plain values independent of DDS: the pubsub
// component converts them into the ROS-layout DDS types (idl/ros_messages.idl).

#include <array>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include "wayword/core/clock.h"

namespace wayword::pubsub {

constexpr int kMaxText = 47;

/* One landmark of the map. */
struct LandmarkMessage {
	std::uint32_t id = 0;
	std::array<char, kMaxText + 1> text{};
	std::array<double, 3> position{};   /* world, m */
	std::array<double, 9> covariance{}; /* m^2, row-major */
	std::uint32_t observations = 0;
	Timestamp last_seen = 0;

	void setText(std::string_view t)
	{
		const std::size_t n = std::min<std::size_t>(t.size(), kMaxText);
		std::memcpy(text.data(), t.data(), n);
		text[n] = '\0';
	}
	std::string_view textView() const { return {text.data()}; }
};

/* The camera pose of one RGB frame: T_world_camera. */
struct PoseMessage {
	Timestamp timestamp = 0;
	std::array<double, 3> translation{};
	std::array<double, 4> rotation{0, 0, 0, 1}; /* qx qy qz qw */
};

/* One accepted word of one frame, or a near miss the map verified (verified_by_map). */
struct DetectionMessage {
	Timestamp timestamp = 0;
	std::array<char, kMaxText + 1> text{};
	float score = 0.0f;
	std::array<float, 8> quad{};
	bool has_point = false;
	std::array<double, 3> point_camera{};
	bool verified_by_map = false; /* refused by the spotter for its score alone, kept because a landmark of its word is there */
};

/*
 * Where and how: the DDS domain (ROS_DOMAIN_ID, default 0) and the topic prefix.
 * Topics: PREFIX/pose (geometry_msgs/PoseStamped, best effort), PREFIX/landmarks
 * (wayword_msgs/TextLandmarkArray, reliable, transient local, depth 1),
 * PREFIX/landmark_markers (visualization_msgs/MarkerArray, the same QoS) and
 * PREFIX/detections (wayword_msgs/TextDetection, best effort).
 */
struct PubsubConfig {
	int domain = -1;                     /* -1: ROS_DOMAIN_ID from the environment, else 0 */
	std::string topic_prefix = "rt/wayword";
	std::string frame_id = "map";
	int max_landmarks = 512;             /* the map message's capacity, allocated once */
};

} /* namespace wayword::pubsub */
