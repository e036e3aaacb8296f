#pragma once

// What the spotter hands the mapper for each accepted word: trivially copyable, so
// that it crosses the SPSC queue between the two threads without allocating.

#include <array>
#include <cstring>
#include <string_view>

#include <Eigen/Core>

#include "wayword/core/clock.h"

namespace wayword::mapping {

constexpr int kMaxTextLength = 47;

/* A fixed-size, NUL-terminated word (longer ones are cut). */
struct WordText {
	std::array<char, kMaxTextLength + 1> chars{};

	void assign(std::string_view text)
	{
		const std::size_t n = std::min<std::size_t>(text.size(), kMaxTextLength);
		std::memcpy(chars.data(), text.data(), n);
		chars[n] = '\0';
	}
	std::string_view view() const { return {chars.data()}; }
};

/* One accepted word of one RGB frame, or a near miss for the map to verify. */
struct WordObservation {
	Timestamp timestamp = 0;        /* capture time of the RGB frame */
	int word = -1;                  /* lexicon index, -1 for free OCR text */
	WordText text;
	float score = 0.0f;
	std::array<float, 8> quad{};    /* u0 v0 .. u3 v3 in the RGB image */
	bool has_point = false;         /* false when depth gave no 3D point (counted, not mapped) */
	Eigen::Vector3d point_camera = Eigen::Vector3d::Zero(); /* m, RGB camera frame */
	Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity(); /* m^2 */
	/*
	 * The ray through the quad's centre (unit, RGB camera frame) and the angle from it to
	 * the quad's farthest corner (rad; 0: not set): where the word lies when depth gave
	 * no point, so that the map can still verify a near miss along it.
	 */
	Eigen::Vector3d ray_camera = Eigen::Vector3d::UnitZ();
	double ray_radius = 0.0;
	/*
	 * Refused by the spotter for its score alone (textspot::SpotterConfig::max_near_misses):
	 * the mapper keeps it only as a reading of a landmark of its word whose gate it
	 * passes (without a point: that its ray passes through), and a publisher shows it
	 * only then (ObservationFate::kVerified).
	 */
	bool near_miss = false;
	/*
	 * Read by the pipeline's sign tracker where its VIO and wall put a sign read in
	 * another frame (score: the sign reader's logit as a probability): published as
	 * a detection, not handed to the mapper (it measures nothing the sign's own
	 * readings do not).
	 */
	bool tracked = false;
};

} /* namespace wayword::mapping */
