#include "wayword/textspot/text_line.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "wayword/textspot/rounding.h"

namespace wayword::textspot {

namespace {

constexpr double kPi = 3.14159265358979323846;

} /* namespace */

TextLineFinder::TextLineFinder(int max_width, int max_height, const TextLineConfig &config)
	: config_(config), maxWidth_(std::max(1, max_width)), maxHeight_(std::max(1, max_height))
{
	binary_.create(maxHeight_, maxWidth_, CV_8UC1);
	const std::size_t pixels = static_cast<std::size_t>(maxWidth_) * static_cast<std::size_t>(maxHeight_);
	xs_.resize(pixels);
	ys_.resize(pixels);
	/* A sloped line's rows reach beyond the crop by half its width times the slope, each side. */
	const double reach = 0.5 * maxWidth_ * std::tan(static_cast<double>(config_.max_slope_deg) * kPi / 180.0);
	const std::size_t bins = static_cast<std::size_t>(maxHeight_) + 2 * static_cast<std::size_t>(std::ceil(reach) + 2);
	profile_.resize(bins);
	smooth_.resize(bins);
}

bool TextLineFinder::find(const cv::Mat &crop, TextLine &line)
{
	if (crop.empty() || crop.type() != CV_8UC1 || crop.cols > maxWidth_ || crop.rows > maxHeight_ || crop.rows < config_.min_height)
		return false;
	cv::Mat binary = binary_(cv::Rect(0, 0, crop.cols, crop.rows));
	cv::threshold(crop, binary, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
	std::size_t n = 0;
	for (int y = 0; y < binary.rows; ++y) {
		const std::uint8_t *row = binary.ptr<std::uint8_t>(y);
		for (int x = 1; x < binary.cols; ++x)
			if (row[x] != row[x - 1]) {
				xs_[n] = static_cast<std::int16_t>(x);
				ys_[n] = static_cast<std::int16_t>(y);
				++n;
			}
	}
	if (n < static_cast<std::size_t>(2 * config_.min_height))
		return false;
	const float xc = 0.5f * static_cast<float>(crop.cols - 1);
	const int pad = static_cast<int>(profile_.size() - static_cast<std::size_t>(maxHeight_)) / 2;
	const int bins = crop.rows + 2 * pad;
	/* The profile bin transition i falls in along lines of `slope` (unclamped). */
	const auto binOf = [&](std::size_t i, float slope) {
		return roundHalfAway(static_cast<float>(ys_[i]) - (static_cast<float>(xs_[i]) - xc) * slope) + pad;
	};
	auto accumulate = [&](float slope) {
		std::fill_n(profile_.begin(), bins, 0.0f);
		for (std::size_t i = 0; i < n; ++i)
			profile_[static_cast<std::size_t>(std::clamp(binOf(i, slope), 0, bins - 1))] += 1.0f;
	};
	/* The slope whose rows gather the transitions most tightly: the sum of squares is highest. */
	float bestSlope = 0.0f, bestSharpness = -1.0f;
	const int steps = static_cast<int>(std::floor(config_.max_slope_deg / std::max(0.1f, config_.slope_step_deg)));
	for (int s = -steps; s <= steps; ++s) {
		const float slope = static_cast<float>(std::tan(s * static_cast<double>(config_.slope_step_deg) * kPi / 180.0));
		accumulate(slope);
		float sharpness = 0.0f;
		for (int b = 0; b < bins; ++b)
			sharpness += profile_[static_cast<std::size_t>(b)] * profile_[static_cast<std::size_t>(b)];
		/* Ties go to the level line. */
		if (sharpness > bestSharpness * 1.0001f || (s == 0 && sharpness >= bestSharpness))
			bestSharpness = sharpness, bestSlope = slope;
	}
	accumulate(bestSlope);
	for (int b = 0; b < bins; ++b) {
		const float before = b > 0 ? profile_[static_cast<std::size_t>(b - 1)] : 0.0f;
		const float after = b + 1 < bins ? profile_[static_cast<std::size_t>(b + 1)] : 0.0f;
		smooth_[static_cast<std::size_t>(b)] = 0.25f * before + 0.5f * profile_[static_cast<std::size_t>(b)] + 0.25f * after;
	}
	/* Peak and floor over the crop's own rows. */
	int peak = pad;
	float floor = smooth_[static_cast<std::size_t>(pad)];
	for (int b = pad; b < pad + crop.rows; ++b) {
		const float v = smooth_[static_cast<std::size_t>(b)];
		if (v > smooth_[static_cast<std::size_t>(peak)])
			peak = b;
		floor = std::min(floor, v);
	}
	const float top = smooth_[static_cast<std::size_t>(peak)];
	/* A line of text crosses ink at least a few times a row, and stands out from the rows around it. */
	if (top < 4.0f || floor > config_.max_floor * top)
		return false;
	const float level = floor + config_.band_level * (top - floor);
	int first = peak, last = peak;
	while (first > 0 && smooth_[static_cast<std::size_t>(first - 1)] >= level)
		--first;
	while (last + 1 < bins && smooth_[static_cast<std::size_t>(last + 1)] >= level)
		++last;
	const int height = last - first + 1;
	if (height < config_.min_height)
		return false;
	line.centre = 0.5f * static_cast<float>(first + last) - static_cast<float>(pad);
	line.height = static_cast<float>(height);
	line.slope = bestSlope;
	/* The line's ink runs between its first and last transition inside the band. */
	int left = crop.cols, right = -1;
	for (std::size_t i = 0; i < n; ++i)
		if (const int bin = binOf(i, bestSlope); bin >= first && bin <= last)
			left = std::min<int>(left, xs_[i]), right = std::max<int>(right, xs_[i]);
	line.left = static_cast<float>(std::min(left, right));
	line.right = static_cast<float>(std::max(left, right));
	return true;
}

} /* namespace wayword::textspot */
