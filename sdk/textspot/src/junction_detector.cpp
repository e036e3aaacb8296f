#include "wayword/textspot/junction_detector.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cstring>

#include "bytes16.h"

namespace wayword::textspot {

namespace {

/* The 16-pixel Bresenham circle of radius 3 used by FAST, clockwise from the top. */
constexpr std::array<int, 16> kCircleX = {0, 1, 2, 3, 3, 3, 2, 1, 0, -1, -2, -3, -3, -3, -2, -1};
constexpr std::array<int, 16> kCircleY = {-3, -3, -2, -1, 0, 1, 2, 3, 3, 3, 2, 1, 0, -1, -2, -3};

/*
 * True when `mask` (16 bits) holds 9 consecutive ones, circularly: runs of 2, 4 and 8
 * by doubling, then the ninth (seven operations for the sixteen of eight shifts and ANDs).
 */
bool hasArc9(std::uint32_t mask)
{
	const std::uint32_t m = mask | (mask << 16);
	const std::uint32_t run2 = m & (m >> 1), run4 = run2 & (run2 >> 2), run8 = run4 & (run4 >> 4);
	return (run8 & (m >> 8)) != 0;
}

/* The scalar FAST-9 test of the pixel at p (circle: the 16 offsets around it). */
bool scalarCorner(const std::uint8_t *p, const std::array<int, 16> &circle, int t)
{
	const int hi = *p + t, lo = *p - t;
	/* An arc of 9 covers at least two of the four compass pixels. */
	const int n = p[circle[0]], e = p[circle[4]], s = p[circle[8]], w = p[circle[12]];
	const int brighter = (n > hi) + (e > hi) + (s > hi) + (w > hi);
	const int darker = (n < lo) + (e < lo) + (s < lo) + (w < lo);
	if (brighter < 2 && darker < 2)
		return false;
	std::uint32_t bright = 0, dark = 0;
	for (std::size_t i = 0; i < 16; ++i) {
		const int v = p[circle[i]];
		bright |= static_cast<std::uint32_t>(v > hi) << i;
		dark |= static_cast<std::uint32_t>(v < lo) << i;
	}
	return hasArc9(bright) || hasArc9(dark);
}

#if defined(__GNUC__)
using Pixels16 = simd::Bytes16;
using simd::load16;
using simd::splat;

/* Lanes of 0x00 or 0xff as sixteen bits, lane i as bit i. */
std::uint32_t laneBits(const Pixels16 &lanes)
{
	std::uint64_t half[2];
	std::memcpy(half, &lanes, sizeof half);
	if ((half[0] | half[1]) == 0)
		return 0;
#if __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
	/* Each lane's top bit gathered into one byte a half. */
	auto gather = [](std::uint64_t v) { return static_cast<std::uint32_t>(((v & 0x8080808080808080ull) * 0x0002040810204081ull) >> 56); };
	return gather(half[0]) | gather(half[1]) << 8;
#else
	std::uint32_t bits = 0;
	for (int i = 0; i < 16; ++i)
		bits |= static_cast<std::uint32_t>(lanes[i] != 0) << i;
	return bits;
#endif
}

/* For pixels p .. p + 15: a sample brighter than hi, or darker than lo, is so by more than t (the bounds saturated at 255 and 0, where none can be). */
void fastBounds(const std::uint8_t *p, int t, Pixels16 &hi, Pixels16 &lo)
{
	const Pixels16 centre = load16(p), threshold = splat(static_cast<std::uint8_t>(t));
	hi = centre + threshold;
	hi |= static_cast<Pixels16>(hi < centre); /* wrapped past 255: nothing is brighter */
	lo = centre - threshold;
	lo &= ~static_cast<Pixels16>(lo > centre); /* wrapped below 0: nothing is darker */
}

/*
 * The compass test of FAST for pixels x .. x + 15 of a row: bit i set when two or more
 * of the four compass pixels of pixel x + i are brighter than it by more than t, or two
 * or more darker. Exactly the scalar test, on saturated 8-bit bounds.
 */
std::uint32_t compassCandidates(const std::uint8_t *p, const std::array<int, 16> &circle, int t)
{
	Pixels16 hi, lo;
	fastBounds(p, t, hi, lo);
	/* Comparisons give 0 or 0xff per lane; their sum counts down from 0 by one per pixel (mod 256). */
	Pixels16 brighter = Pixels16{}, darker = Pixels16{};
	for (const int k : {0, 4, 8, 12}) {
		const Pixels16 v = load16(p + circle[static_cast<std::size_t>(k)]);
		brighter += static_cast<Pixels16>(v > hi);
		darker += static_cast<Pixels16>(v < lo);
	}
	/* Two or more of four: the lane is 0xfe, 0xfd or 0xfc, i.e. in 0xfc..0xfe. */
	const Pixels16 low = splat(0xfc), high = splat(0xfe);
	const Pixels16 any = static_cast<Pixels16>((brighter >= low) & (brighter <= high)) | static_cast<Pixels16>((darker >= low) & (darker <= high));
	return laneBits(any);
}

/*
 * FAST-9 itself for pixels x .. x + 15 of a row: bit i set when nine contiguous pixels
 * of pixel x + i's circle are all brighter than it by more than t, or all darker.
 * Each lane keeps the length of its current run along the circle walked once and
 * eight steps on (a run may wrap), and the longest: 48 comparisons for sixteen pixels,
 * where the scalar test reads the circle once for each pixel.
 */
std::uint32_t fastCorners16(const std::uint8_t *p, const std::array<int, 16> &circle, int t)
{
	Pixels16 hi, lo;
	fastBounds(p, t, hi, lo);
	Pixels16 brightRun{}, darkRun{}, brightLongest{}, darkLongest{};
	for (int k = 0; k < 16 + 8; ++k) {
		const Pixels16 v = load16(p + circle[static_cast<std::size_t>(k & 15)]);
		const Pixels16 bright = static_cast<Pixels16>(v > hi), dark = static_cast<Pixels16>(v < lo);
		/* A lane's run grows by one (minus 0xff) where its pixel is in, and restarts where not. */
		brightRun = (brightRun - bright) & bright;
		darkRun = (darkRun - dark) & dark;
		brightLongest = brightLongest > brightRun ? brightLongest : brightRun;
		darkLongest = darkLongest > darkRun ? darkLongest : darkRun;
	}
	const Pixels16 nine = splat(9);
	return laneBits(static_cast<Pixels16>(brightLongest >= nine) | static_cast<Pixels16>(darkLongest >= nine));
}
#endif

} /* namespace */

JunctionDetector::JunctionDetector(const JunctionDetectorConfig &config)
	: config_(config), pyramid_(config.max_width, config.max_height, config.levels), encoder_(config.jbp)
{
	keypoints_.resize(static_cast<std::size_t>(std::max(1, config.max_keypoints)));
	visited_.assign(static_cast<std::size_t>(config.max_width) * static_cast<std::size_t>(config.max_height), 0);
	junctions_.resize(static_cast<std::size_t>(std::max(1, config.max_junctions)));
}

int JunctionDetector::fastCorners(const GrayView &image, int margin)
{
	for (int i = 0; i < 16; ++i)
		circle_[static_cast<std::size_t>(i)] = kCircleY[static_cast<std::size_t>(i)] * image.stride + kCircleX[static_cast<std::size_t>(i)];
	const int t = config_.fast_threshold;
	const int capacity = static_cast<int>(keypoints_.size());
	int count = 0;
	margin = std::max(margin, 3);
	/* The vector tests need t within a byte; larger thresholds take the scalar path. */
	const bool vector = config_.vector_fast && t >= 0 && t <= 255;
	const int end = image.width - margin;
	for (int y = margin; y < image.height - margin; ++y) {
		const std::uint8_t *row = image.data + y * image.stride;
		/* Blocks of sixteen pixels: the compass test, then FAST-9, in vector lanes (a partial block at the row's end, pixel by pixel). */
		for (int block = margin; block < end; block += 16) {
			std::uint32_t candidates = block + 16 <= end ? 0xffffu : (1u << (end - block)) - 1u;
			bool tested = false; /* candidates are corners already (the vector path) */
#if defined(__GNUC__)
			if (vector && block + 16 <= end) {
				candidates = compassCandidates(row + block, circle_, t);
				if (candidates != 0)
					candidates &= fastCorners16(row + block, circle_, t);
				tested = true;
			}
#endif
			for (; candidates != 0; candidates &= candidates - 1) {
				const int x = block + std::countr_zero(candidates);
				if (!tested && !scalarCorner(row + x, circle_, t))
					continue;
				if (count == capacity) {
					++stats_.dropped_keypoints;
					continue;
				}
				keypoints_[static_cast<std::size_t>(count++)] = Keypoint{static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y)};
			}
		}
	}
	return count;
}

void JunctionDetector::encodePatches(const GrayView &image, int level, int keypoints)
{
	encoder_.setStride(image.stride);
	const int margin = encoder_.margin();
	const int half = config_.patch / 2;
	std::fill_n(visited_.begin(), static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height), 0);
	const float scale = static_cast<float>(1 << level);
	struct Tally {
		int count;
		float sx, sy;
		JunctionCode code;
	};
	std::array<Tally, 48> tally{};
	const bool vectorRings = config_.vector_fast && encoder_.ringsInVectors();
	std::array<std::uint16_t, 16> rings{};
	for (int k = 0; k < keypoints; ++k) {
		const Keypoint kp = keypoints_[static_cast<std::size_t>(k)];
		const int x0 = std::max(margin, kp.x - half), x1 = std::min(image.width - margin, kp.x - half + config_.patch);
		const int y0 = std::max(margin, kp.y - half), y1 = std::min(image.height - margin, kp.y - half + config_.patch);
		for (Tally &t : tally)
			t.count = 0;
		int best = -1;
		for (int y = y0; y < y1; ++y) {
			const std::uint8_t *row = image.data + y * image.stride;
			int ringsFrom = -1; /* rings[] holds the outer rings of x in [ringsFrom, ringsFrom + 16) of this row */
			for (int x = x0; x < x1; ++x) {
				std::uint8_t &seen = visited_[static_cast<std::size_t>(y * image.width + x)];
				if (seen)
					continue;
				seen = 1;
				++stats_.encoded;
				/* From the first pixel not yet encoded, the outer rings of 16 at once, where they can be. */
				if (vectorRings && (ringsFrom < 0 || x >= ringsFrom + 16) && x + 16 + margin <= image.width) {
					encoder_.outerRings16(row + x, rings.data());
					ringsFrom = x;
				}
				JunctionCode code;
				const bool found = ringsFrom >= 0 && x < ringsFrom + 16 ? encoder_.encodeWithRing(row + x, rings[static_cast<std::size_t>(x - ringsFrom)], code)
											: encoder_.encode(row + x, code);
				if (!found)
					continue;
				Tally &t = tally[static_cast<std::size_t>(code.descriptorClass())];
				if (t.count == 0) {
					t.sx = t.sy = 0.0f;
					t.code = code;
				}
				++t.count;
				t.sx += static_cast<float>(x);
				t.sy += static_cast<float>(y);
				if (best < 0 || t.count > tally[static_cast<std::size_t>(best)].count)
					best = code.descriptorClass();
			}
		}
		if (best < 0)
			continue;
		if (count_ == junctions_.size()) {
			++stats_.dropped_junctions;
			continue;
		}
		const Tally &t = tally[static_cast<std::size_t>(best)];
		Junction &j = junctions_[count_++];
		/* Pixel centres: level pixel i covers level-0 pixels [2^l i, 2^l (i + 1)). */
		j.x = (t.sx / static_cast<float>(t.count) + 0.5f) * scale - 0.5f;
		j.y = (t.sy / static_cast<float>(t.count) + 0.5f) * scale - 0.5f;
		j.level = static_cast<std::uint8_t>(level);
		j.code = t.code;
	}
}

bool JunctionDetector::detect(const GrayView &gray)
{
	stats_ = JunctionStats{};
	count_ = 0;
	if (!pyramid_.build(gray))
		return false;
	for (int level = 0; level < pyramid_.levels(); ++level) {
		const GrayView &image = pyramid_.level(level);
		if (image.width <= 2 * encoder_.margin() || image.height <= 2 * encoder_.margin())
			break;
		const int keypoints = fastCorners(image, encoder_.margin());
		stats_.keypoints += static_cast<std::uint64_t>(keypoints);
		encodePatches(image, level, keypoints);
	}
	stats_.junctions = count_;
	return true;
}

} /* namespace wayword::textspot */
