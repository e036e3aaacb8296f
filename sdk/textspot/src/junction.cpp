#include "wayword/textspot/junction.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include "bytes16.h"

namespace wayword::textspot {

JunctionEncoder::JunctionEncoder(const JunctionParams &params) : params_(params)
{
	params_.directions = std::clamp(params_.directions, 4, 32);
	params_.radii = std::clamp(params_.radii, 1, 4);
	params_.outer_radius = std::max(params_.outer_radius, params_.radii);
	const int n = params_.directions, m = params_.radii;
	for (int d = 0; d < n; ++d) {
		/* d0 points up, then clockwise (image y grows downwards). */
		const double angle = 2.0 * M_PI * d / n;
		for (int r = 0; r < m; ++r) {
			const double radius = static_cast<double>(params_.outer_radius) * (r + 1) / m;
			dx_[static_cast<std::size_t>(d * 4 + r)] = static_cast<int>(std::lround(radius * std::sin(angle)));
			dy_[static_cast<std::size_t>(d * 4 + r)] = static_cast<int>(std::lround(-radius * std::cos(angle)));
		}
	}
	setStride(0);
	if (n <= 16 && params_.lookup_tables) {
		const std::size_t patterns = std::size_t{1} << n;
		outerRejected_.resize(patterns);
		classOf_.resize(patterns);
		for (std::size_t bits = 0; bits < patterns; ++bits) {
			const auto b = static_cast<std::uint32_t>(bits);
			outerRejected_[bits] = outerRejects(b) ? 1 : 0;
			JunctionCode code;
			if (!classify(b, code)) {
				classOf_[bits] = 0;
				continue;
			}
			classOf_[bits] = static_cast<std::uint8_t>(0x80u | code.segments | static_cast<unsigned>(code.vertical) << 2u | static_cast<unsigned>(code.horizontal) << 4u);
		}
	}
}

void JunctionEncoder::setStride(int stride)
{
	for (std::size_t i = 0; i < offset_.size(); ++i)
		offset_[i] = dy_[i] * stride + dx_[i];
}

namespace {

std::uint32_t rotateRight(std::uint32_t bits, int by, int n)
{
	const std::uint32_t mask = n == 32 ? 0xffffffffu : ((1u << n) - 1u);
	by %= n;
	return ((bits >> by) | (bits << (n - by))) & mask;
}

} /* namespace */

bool JunctionEncoder::outerRejects(std::uint32_t bits) const
{
	const int n = params_.directions;
	const std::uint32_t all = n == 32 ? 0xffffffffu : ((1u << n) - 1u);
	if (bits == 0 || bits == all)
		return true; /* nothing on the stroke, or fully uniform */
	/* A run of more than max_segment_directions consecutive 1s: an area. */
	std::uint32_t run = bits;
	for (int k = 1; k <= params_.max_segment_directions; ++k)
		run &= rotateRight(bits, k, n);
	return run != 0;
}

bool JunctionEncoder::classify(std::uint32_t bits, JunctionCode &out) const
{
	const int n = params_.directions;
	const std::uint32_t all = n == 32 ? 0xffffffffu : ((1u << n) - 1u);
	if (bits == 0 || bits == all)
		return false;
	/* Segments: circular runs of 1s; each has a centre direction. */
	int start = 0;
	while (bits & (1u << start)) /* begin the scan just after a 0 (bits is not all ones) */
		start = (start + 1) % n;
	double centres[32];
	int segments = 0;
	for (int i = 0; i < n;) {
		const int d = (start + i) % n;
		if (!(bits & (1u << d))) {
			++i;
			continue;
		}
		int length = 0;
		while (i + length < n && (bits & (1u << ((start + i + length) % n))))
			++length;
		centres[segments++] = start + i + (length - 1) / 2.0;
		i += length;
	}
	if (params_.reject_straight && segments == 2) {
		double gap = std::abs(centres[1] - centres[0]);
		gap = std::min(gap, n - gap);
		if (gap >= n * 150.0 / 360.0)
			return false;
	}
	std::uint8_t vertical = 0, horizontal = 0;
	const double window = n / 6.0; /* within 60 degrees of an axis */
	auto near = [n](double a, double axis) {
		double diff = std::fmod(std::abs(a - axis), static_cast<double>(n));
		return std::min(diff, n - diff);
	};
	for (int s = 0; s < segments; ++s) {
		const double a = std::fmod(centres[s], static_cast<double>(n));
		if (near(a, 0.0) <= window)
			vertical |= kPointsUp;
		if (near(a, n / 2.0) <= window)
			vertical |= kPointsDown;
		if (near(a, 3.0 * n / 4.0) <= window)
			horizontal |= kPointsLeft;
		if (near(a, n / 4.0) <= window)
			horizontal |= kPointsRight;
	}
	out.pattern = bits;
	out.segments = static_cast<std::uint8_t>(std::min(segments, 3));
	out.vertical = vertical;
	out.horizontal = horizontal;
	return true;
}

bool JunctionEncoder::encode(const std::uint8_t *p, JunctionCode &out) const
{
	const int n = params_.directions, m = params_.radii, t = params_.threshold;
	const int nucleus = *p;
	/* Outer ring first: the cheap rejection. */
	std::uint32_t ring = 0;
	for (int d = 0; d < n; ++d)
		if (std::abs(p[offset_[static_cast<std::size_t>(d * 4 + m - 1)]] - nucleus) < t)
			ring |= 1u << d;
	return encodeWithRing(p, ring, out);
}

bool JunctionEncoder::encodeWithRing(const std::uint8_t *p, std::uint32_t ring, JunctionCode &out) const
{
	const int n = params_.directions, m = params_.radii, t = params_.threshold;
	const int nucleus = *p;
	std::uint32_t bits = ring;
	if (outerRejected_.empty() ? outerRejects(bits) : outerRejected_[bits] != 0)
		return false;
	/* Inner radii: every sample of a direction must be on the stroke. */
	for (int d = 0; d < n; ++d) {
		if (!(bits & (1u << d)))
			continue;
		for (int r = 0; r < m - 1; ++r)
			if (std::abs(p[offset_[static_cast<std::size_t>(d * 4 + r)]] - nucleus) >= t) {
				bits &= ~(1u << d);
				break;
			}
	}
	return classifyFinal(bits, out);
}

bool JunctionEncoder::classifyFinal(std::uint32_t bits, JunctionCode &out) const
{
	if (classOf_.empty())
		return classify(bits, out);
	const std::uint8_t c = classOf_[bits];
	if (c == 0)
		return false;
	out.pattern = bits;
	out.segments = static_cast<std::uint8_t>(c & 3u);
	out.vertical = static_cast<std::uint8_t>((c >> 2) & 3u);
	out.horizontal = static_cast<std::uint8_t>((c >> 4) & 3u);
	return true;
}

#if defined(__GNUC__)
using simd::Bytes16;
using simd::load16;
using simd::splat;
#endif

bool JunctionEncoder::ringsInVectors() const
{
#if defined(__GNUC__)
	return params_.directions <= 16 && params_.threshold >= 1 && params_.threshold <= 255;
#else
	return false;
#endif
}

void JunctionEncoder::outerRings16(const std::uint8_t *p, std::uint16_t rings[16]) const
{
#if defined(__GNUC__)
	const int n = params_.directions, m = params_.radii;
	const Bytes16 nucleus = load16(p), limit = splat(static_cast<std::uint8_t>(params_.threshold));
	/* Directions 0-7 as bits of one vector's lanes, 8-15 of the other's. */
	Bytes16 low = Bytes16{}, high = Bytes16{};
	for (int d = 0; d < n; ++d) {
		const Bytes16 sample = load16(p + offset_[static_cast<std::size_t>(d * 4 + m - 1)]);
		const Bytes16 above = static_cast<Bytes16>(sample > nucleus);
		const Bytes16 diff = ((sample - nucleus) & above) | ((nucleus - sample) & ~above);
		const Bytes16 on = static_cast<Bytes16>(diff < limit) & splat(static_cast<std::uint8_t>(1u << (d & 7)));
		if (d < 8)
			low |= on;
		else
			high |= on;
	}
#if defined(__has_builtin) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
#if __has_builtin(__builtin_shufflevector)
	/* Interleaved, the two vectors' bytes are the rings' low and high bytes (unpack instructions, not 16 lane reads). */
	const Bytes16 first = __builtin_shufflevector(low, high, 0, 16, 1, 17, 2, 18, 3, 19, 4, 20, 5, 21, 6, 22, 7, 23);
	const Bytes16 second = __builtin_shufflevector(low, high, 8, 24, 9, 25, 10, 26, 11, 27, 12, 28, 13, 29, 14, 30, 15, 31);
	std::memcpy(rings, &first, sizeof first);
	std::memcpy(rings + 8, &second, sizeof second);
	return;
#endif
#endif
	for (int i = 0; i < 16; ++i)
		rings[i] = static_cast<std::uint16_t>(low[i] | high[i] << 8);
#else
	for (int i = 0; i < 16; ++i) {
		std::uint32_t ring = 0;
		for (int d = 0; d < params_.directions; ++d)
			if (std::abs(p[i + offset_[static_cast<std::size_t>(d * 4 + params_.radii - 1)]] - p[i]) < params_.threshold)
				ring |= 1u << d;
		rings[i] = static_cast<std::uint16_t>(ring);
	}
#endif
}

namespace {

/* 64 pixels of a packed row from bit `at` on (the row has a word beyond the last one read). */
std::uint64_t bitsFrom(const std::uint64_t *row, int at)
{
	const int word = at >> 6, shift = at & 63;
	return shift == 0 ? row[word] : (row[word] >> shift) | (row[word + 1] << (64 - shift));
}

} /* namespace */

bool JunctionEncoder::encodeInk(const InkBits &ink, JunctionCode *out, std::size_t out_stride) const
{
	if (ink.margin < margin() || ink.words_per_row < InkBits::wordsPerRow(ink.width, ink.margin) || ink.width < 0 || ink.height < 0)
		return false;
	const int n = params_.directions, m = params_.radii;
	/* On a 0/255 image a threshold outside 1..255 puts every sample on the stroke or none: encode() finds no junction. */
	const bool binary = params_.threshold >= 1 && params_.threshold <= 255;
	/* Per direction, 64 nuclei at a time: the outer ring's sample, and all radii's. */
	std::array<std::uint64_t, 32> outer{}, full{};
	for (int y = 0; y < ink.height; ++y) {
		JunctionCode *codes = out + static_cast<std::size_t>(y) * out_stride;
		std::fill_n(codes, ink.width, JunctionCode{});
		if (!binary)
			continue;
		const std::uint64_t *centre = ink.words + static_cast<std::ptrdiff_t>(y + ink.margin) * ink.words_per_row;
		for (int x0 = 0; x0 < ink.width; x0 += 64) {
			std::uint64_t nuclei = bitsFrom(centre, x0 + ink.margin);
			if (ink.width - x0 < 64)
				nuclei &= (std::uint64_t{1} << (ink.width - x0)) - 1u;
			if (nuclei == 0)
				continue;
			std::uint64_t any = 0, every = ~std::uint64_t{0}, fullAny = 0, fullEvery = ~std::uint64_t{0};
			for (int d = 0; d < n; ++d) {
				auto sample = [&](int r) {
					const std::size_t i = static_cast<std::size_t>(d * 4 + r);
					return bitsFrom(ink.words + static_cast<std::ptrdiff_t>(y + ink.margin + dy_[i]) * ink.words_per_row, x0 + ink.margin + dx_[i]);
				};
				const std::uint64_t ring = sample(m - 1);
				std::uint64_t all = ring;
				for (int r = 0; r < m - 1; ++r)
					all &= sample(r);
				outer[static_cast<std::size_t>(d)] = ring;
				full[static_cast<std::size_t>(d)] = all;
				any |= ring;
				every &= ring;
				fullAny |= all;
				fullEvery &= all;
			}
			/*
			 * outerRejects() for 64 rings at once: empty, full, or a run of more than
			 * max_segment_directions 1s. The runs of `length` directions from each d,
			 * around the ring (a longer window wraps onto itself: the AND of all), by
			 * doubling over the ring written twice, then two windows of the largest
			 * power of two that overlap to cover `length`.
			 */
			const int length = std::min(std::max(params_.max_segment_directions, 0) + 1, n);
			std::array<std::uint64_t, 64> window{};
			std::copy_n(outer.begin(), n, window.begin());
			std::copy_n(outer.begin(), n, window.begin() + n);
			int covered = 1; /* window[d]: the AND of directions d .. d + covered - 1 */
			for (; 2 * covered <= length; covered *= 2)
				for (int d = 0; d + 2 * covered <= 2 * n; ++d)
					window[static_cast<std::size_t>(d)] &= window[static_cast<std::size_t>(d + covered)];
			std::uint64_t area = 0;
			for (int d = 0; d < n; ++d)
				area |= window[static_cast<std::size_t>(d)] & window[static_cast<std::size_t>(d + length - covered)];
			/* And no final pattern that classify() refuses outright (none, or all directions). */
			for (std::uint64_t survivors = nuclei & any & ~every & ~area & fullAny & ~fullEvery; survivors != 0; survivors &= survivors - 1) {
				const int i = std::countr_zero(survivors);
				std::uint32_t bits = 0;
				for (int d = 0; d < n; ++d)
					bits |= static_cast<std::uint32_t>((full[static_cast<std::size_t>(d)] >> i) & 1u) << d;
				/* The code was cleared with its row: a pattern that is no junction leaves it so. */
				(void)classifyFinal(bits, codes[x0 + i]);
			}
		}
	}
	return true;
}

} /* namespace wayword::textspot */
