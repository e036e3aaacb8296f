#include "wayword/textspot/junction.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdlib>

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
	std::uint32_t bits = 0;
	for (int d = 0; d < n; ++d)
		if (std::abs(p[offset_[static_cast<std::size_t>(d * 4 + m - 1)]] - nucleus) < t)
			bits |= 1u << d;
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

} /* namespace wayword::textspot */
