#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "wayword/textspot/image_pyramid.h"
#include "wayword/textspot/junction.h"

namespace wayword::textspot {

/* A junction found in a frame, in level-0 pixel coordinates. */
struct Junction {
	float x = 0.0f, y = 0.0f;
	std::uint8_t level = 0; /* pyramid level it was found at (its scale: 2^level) */
	JunctionCode code;
};

struct JunctionDetectorConfig {
	int max_width = 1280, max_height = 720;
	int levels = 4;           /* Gaussian pyramid levels (the paper: four) */
	int fast_threshold = 20;  /* FAST-9 segment test threshold */
	int patch = 10;           /* pixels around each keypoint that are encoded (the paper: 10 x 10) */
	int max_keypoints = 40000;
	int max_junctions = 20000;
	/* Speed only: FAST's compass test, and the patches' outer JBP rings, on 16 pixels at once (the same junctions, tested). */
	bool vector_fast = true;
	JunctionParams jbp;
};

struct JunctionStats {
	std::uint64_t keypoints = 0;         /* FAST corners, all levels */
	std::uint64_t encoded = 0;           /* nuclei tested */
	std::uint64_t junctions = 0;         /* junctions kept */
	std::uint64_t dropped_keypoints = 0; /* over max_keypoints: counted, not kept */
	std::uint64_t dropped_junctions = 0; /* over max_junctions */
};

/*
 * JunctionDetector: FAST-9 keypoints on every pyramid level, the JBP of every pixel
 * in the patch around each keypoint, and one junction per patch (its most frequent
 * class, at the mean position of the pixels of that class), as in Algorithm 1.
 *
 * Memory: every buffer (pyramid, keypoint list, visited maps, junction list) is
 * allocated in the constructor from the configuration; detect() allocates nothing.
 * Thread contract: thread-bound (one spotter thread). Ownership: owns its buffers;
 * junctions() is valid until the next detect().
 */
class JunctionDetector
{
public:
	explicit JunctionDetector(const JunctionDetectorConfig &config = {});

	/* False when the image exceeds the configured size. */
	bool detect(const GrayView &gray);

	std::span<const Junction> junctions() const { return {junctions_.data(), count_}; }
	const JunctionStats &lastStats() const { return stats_; }
	const ImagePyramid &pyramid() const { return pyramid_; }
	const JunctionDetectorConfig &config() const { return config_; }

private:
	struct Keypoint {
		std::uint16_t x, y;
	};
	int fastCorners(const GrayView &image, int margin);
	void encodePatches(const GrayView &image, int level, int keypoints);

	JunctionDetectorConfig config_;
	ImagePyramid pyramid_;
	JunctionEncoder encoder_;
	std::vector<Keypoint> keypoints_;
	std::vector<std::uint8_t> visited_;
	std::vector<Junction> junctions_;
	std::size_t count_ = 0;
	JunctionStats stats_;
	std::array<int, 16> circle_{};
};

} /* namespace wayword::textspot */
