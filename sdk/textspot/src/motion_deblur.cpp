#include "wayword/textspot/motion_deblur.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>

namespace wayword::textspot {

namespace {

typedef float Floats4 __attribute__((vector_size(16)));
typedef std::int32_t Ints4 __attribute__((vector_size(16)));
typedef std::uint8_t Bytes4 __attribute__((vector_size(4)));

Floats4 load4(const float *p)
{
	Floats4 v;
	std::memcpy(&v, p, sizeof v);
	return v;
}

} /* namespace */

MotionDeblur::MotionDeblur(int maxWidth, const MotionDeblurConfig &config)
	: config_(config), maxWidth_(std::max(1, maxWidth))
{
	config_.max_radius = std::clamp(config_.max_radius, 1, kTransformSize / 4);
	cosines_.resize(kTransformSize);
	for (int j = 0; j < kTransformSize; ++j)
		cosines_[static_cast<std::size_t>(j)] = std::cos(2.0 * std::numbers::pi * j / kTransformSize);
	response_.resize(kTransformSize / 2 + 1);
	taps_.resize(static_cast<std::size_t>(config_.max_radius) + 1);
	/* Sixteen spare floats past the padded row and the sums: the filter's last block of sixteen may run over the row's end. */
	row_.resize(static_cast<std::size_t>(maxWidth_ + 2 * config_.max_radius + 16));
	sum_.resize(static_cast<std::size_t>(maxWidth_ + 16));
}

void MotionDeblur::setStreak(float dx, float dy)
{
	(void)dy; /* the rows carry the horizontal part; walkers' streaks lie within a few degrees of it */
	const float length = std::abs(dx);
	radius_ = 0;
	if (!std::isfinite(length) || !std::isfinite(dy) || length < config_.min_streak_px)
		return;
	const int wanted = static_cast<int>(std::ceil(2.0f * length)) + 8;
	if (wanted > config_.max_radius)
		++streaksClipped_;
	radius_ = std::min(wanted, config_.max_radius);
	/*
	 * A box of `length` px has the response sin(pi f L) / (pi f L) at f cycles a pixel;
	 * Wiener's inverse is H / (H^2 + k) (H is real: the box is centred). The taps are
	 * that response's inverse transform, cosines only (it is even), cut at the radius.
	 */
	const double k = static_cast<double>(std::max(config_.wiener, 1e-6f));
	const int half = kTransformSize / 2;
	for (int f = 0; f <= half; ++f) {
		const double x = std::numbers::pi * static_cast<double>(length) * f / kTransformSize;
		const double h = f == 0 ? 1.0 : std::sin(x) / x;
		response_[static_cast<std::size_t>(f)] = h / (h * h + k);
	}
	double total = 0.0;
	for (int t = 0; t <= radius_; ++t) {
		double w = response_[0] + response_[static_cast<std::size_t>(half)] * (t % 2 ? -1.0 : 1.0);
		for (int f = 1; f < half; ++f)
			w += 2.0 * response_[static_cast<std::size_t>(f)] * cosines_[static_cast<std::size_t>((f * t) % kTransformSize)];
		taps_[static_cast<std::size_t>(t)] = static_cast<float>(w / kTransformSize);
		total += (t == 0 ? 1.0 : 2.0) * w / kTransformSize;
	}
	/* A flat wall keeps its level: the cut taps sum to one. */
	for (int t = 0; t <= radius_; ++t)
		taps_[static_cast<std::size_t>(t)] = static_cast<float>(static_cast<double>(taps_[static_cast<std::size_t>(t)]) / total);
}

void MotionDeblur::deblurRow(const std::uint8_t *src, int width, int from, int to, std::uint8_t *dst)
{
	const int r = radius_, span = to - from;
	float *row = row_.data();
	float *sum = sum_.data();
	/* Columns [from - r, to + r) of the row, mirrored about its first and last pixel where they run past it. */
	const auto mirrored = [width](int x) { return x < 0 ? std::min(-x, width - 1) : x >= width ? std::max(2 * width - 2 - x, 0) : x; };
	int x = -r;
	for (; x < 0; ++x)
		row[r + x] = src[mirrored(from + x)];
	for (; x + 4 <= span + r && from + x + 4 <= width; x += 4) {
		Bytes4 bytes;
		std::memcpy(&bytes, src + from + x, sizeof bytes);
		const Floats4 values = __builtin_convertvector(bytes, Floats4);
		std::memcpy(row + r + x, &values, sizeof values);
	}
	for (; x < span + r; ++x)
		row[r + x] = src[mirrored(from + x)];
	/*
	 * Sixteen outputs at a time, in four independent sums (one would wait on its own
	 * last addition each tap): the centre tap, then each pair either side.
	 */
	const float w0 = taps_[0];
	for (x = 0; x < span; x += 16) {
		const float *centre = row + r + x;
		Floats4 a0 = load4(centre) * w0, a1 = load4(centre + 4) * w0, a2 = load4(centre + 8) * w0, a3 = load4(centre + 12) * w0;
		for (int t = 1; t <= r; ++t) {
			const float w = taps_[static_cast<std::size_t>(t)];
			const float *left = centre - t, *right = centre + t;
			a0 += (load4(left) + load4(right)) * w;
			a1 += (load4(left + 4) + load4(right + 4)) * w;
			a2 += (load4(left + 8) + load4(right + 8)) * w;
			a3 += (load4(left + 12) + load4(right + 12)) * w;
		}
		std::memcpy(sum + x, &a0, sizeof a0);
		std::memcpy(sum + x + 4, &a1, sizeof a1);
		std::memcpy(sum + x + 8, &a2, sizeof a2);
		std::memcpy(sum + x + 12, &a3, sizeof a3);
	}
	for (x = 0; x + 4 <= span; x += 4) {
		Floats4 v = load4(sum + x) + 0.5f;
		v = v < 0.0f ? 0.0f : v;
		v = v > 255.0f ? 255.0f : v;
		const Bytes4 bytes = __builtin_convertvector(__builtin_convertvector(v, Ints4), Bytes4);
		std::memcpy(dst + from + x, &bytes, sizeof bytes);
	}
	for (; x < span; ++x)
		dst[from + x] = static_cast<std::uint8_t>(std::clamp(sum[x] + 0.5f, 0.0f, 255.0f));
}

bool MotionDeblur::accepts(const cv::Mat &in, const cv::Mat &out) const
{
	return active() && !in.empty() && in.type() == CV_8UC1 && in.cols <= maxWidth_ && out.data != in.data;
}

bool MotionDeblur::apply(const cv::Mat &in, cv::Mat &out)
{
	if (!accepts(in, out))
		return false;
	if (out.rows != in.rows || out.cols != in.cols || out.type() != CV_8UC1)
		out.create(in.rows, in.cols, CV_8UC1); /* the caller's buffer, sized once for its largest frame */
	deblurRegion(in, out, cv::Rect(0, 0, in.cols, in.rows));
	++framesDeblurred_;
	return true;
}

bool MotionDeblur::apply(const cv::Mat &in, cv::Mat &out, std::span<const cv::Rect> regions)
{
	if (!accepts(in, out) || out.size() != in.size() || out.type() != CV_8UC1)
		return false;
	for (const cv::Rect &region : regions)
		deblurRegion(in, out, region);
	++framesDeblurred_;
	return true;
}

void MotionDeblur::deblurRegion(const cv::Mat &in, cv::Mat &out, const cv::Rect &region)
{
	const cv::Rect clipped = region & cv::Rect(0, 0, in.cols, in.rows);
	for (int y = clipped.y; y < clipped.y + clipped.height; ++y)
		deblurRow(in.ptr<std::uint8_t>(y), in.cols, clipped.x, clipped.x + clipped.width, out.ptr<std::uint8_t>(y));
}

} /* namespace wayword::textspot */
