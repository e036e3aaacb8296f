#include "wayword/textspot/text_vanishing.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace wayword::textspot {

namespace {

/* Fewer transitions than this are no word's rows (a stroke, a border, noise). */
constexpr std::size_t kMinTransitions = 24;
/* A strip with fewer transitions places no edges. */
constexpr float kMinStripTransitions = 6.0f;

} /* namespace */

TextVanishingFinder::TextVanishingFinder(int max_width, int max_height)
	: maxWidth_(std::max(1, max_width)), maxHeight_(std::max(1, max_height))
{
	binary_.create(maxHeight_, maxWidth_, CV_8UC1);
	const std::size_t pixels = static_cast<std::size_t>(maxWidth_) * static_cast<std::size_t>(maxHeight_);
	xs_.resize(pixels);
	ys_.resize(pixels);
	/* Rows carried to the middle column may land up to a region's height above or below it; a profile per strip. */
	profile_.resize(kMaxStrips * 3 * static_cast<std::size_t>(maxHeight_));
	spread_.resize(kMaxCandidates);
	offset_.resize(static_cast<std::size_t>(maxWidth_));
	scale_.resize(static_cast<std::size_t>(maxWidth_));
}

int TextVanishingFinder::find(const cv::Mat &gray, const cv::Rect &region, std::span<const VanishingPoint> candidates, float &position)
{
	lastCount_ = std::min(candidates.size(), kMaxCandidates);
	std::fill_n(spread_.begin(), lastCount_, -1.0f);
	if (gray.empty() || gray.type() != CV_8UC1 || region.width < 4 || region.height < 4 || region.width > maxWidth_ || region.height > maxHeight_ ||
	    (region & cv::Rect(0, 0, gray.cols, gray.rows)) != region)
		return -1;
	const int w = region.width, h = region.height;
	cv::Mat binary = binary_(cv::Rect(0, 0, w, h));
	cv::threshold(gray(region), binary, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
	std::size_t n = 0;
	for (int y = 0; y < h; ++y) {
		const std::uint8_t *row = binary.ptr<std::uint8_t>(y);
		for (int x = 1; x < w; ++x)
			if (row[x] != row[x - 1]) {
				xs_[n] = static_cast<std::int16_t>(x);
				ys_[n] = static_cast<std::int16_t>(y);
				++n;
			}
	}
	if (n < kMinTransitions)
		return -1;
	const double xc = 0.5 * (w - 1);
	const int bins = 3 * h;
	/* Strips of about half the region's height: a letter or two each, enough to place the band's edges. */
	const int strips = std::clamp(static_cast<int>(std::lround(2.0 * w / h)), 3, static_cast<int>(kMaxStrips));
	int best = -1;
	for (std::size_t i = 0; i < lastCount_; ++i) {
		/* The candidate in the region's coordinates. */
		const VanishingPoint &c = candidates[i];
		const double vx = c.x - region.x * c.z, vy = c.y - region.y * c.z, vz = c.z;
		if (std::abs(vz) > 1e-12) {
			const double column = vx / vz;
			if (column > -0.5 * h && column < (w - 1) + 0.5 * h)
				continue;
		} else if (std::abs(vx) < 1e-12) {
			continue; /* a vertical direction: no line of text runs there */
		}
		/*
		 * The line through the candidate and (x, y) meets the middle column at
		 * (vy (x - xc) + y (vz xc - vx)) / (vz x - vx): an offset and a scale per column,
		 * then one multiply-add per transition.
		 */
		for (int x = 0; x < w; ++x) {
			const double den = vz * x - vx;
			offset_[static_cast<std::size_t>(x)] = static_cast<float>(vy * (x - xc) / den + h);
			scale_[static_cast<std::size_t>(x)] = static_cast<float>((vz * xc - vx) / den);
		}
		std::fill_n(profile_.begin(), static_cast<std::size_t>(strips * bins), 0.0f);
		std::array<float, kMaxStrips> mass{};
		for (std::size_t t = 0; t < n; ++t) {
			const std::size_t x = static_cast<std::size_t>(xs_[t]);
			const float at = offset_[x] + scale_[x] * static_cast<float>(ys_[t]);
			if (at < 0.0f || at >= static_cast<float>(bins - 1)) /* beyond: dropped, not piled at the ends */
				continue;
			const std::size_t strip = x * static_cast<std::size_t>(strips) / static_cast<std::size_t>(w);
			profile_[strip * static_cast<std::size_t>(bins) + static_cast<std::size_t>(at + 0.5f)] += 1.0f;
			mass[strip] += 1.0f;
		}
		/* Each strip's band: where its transitions' 10th and 90th percentiles land on the middle column. */
		std::array<float, kMaxStrips> top{}, bottom{};
		float total = 0.0f, meanTop = 0.0f, meanBottom = 0.0f;
		int used = 0;
		for (int st = 0; st < strips; ++st) {
			const std::size_t k = static_cast<std::size_t>(st);
			if (mass[k] < kMinStripTransitions)
				continue;
			const float *p = profile_.data() + k * static_cast<std::size_t>(bins);
			/* Each percentile placed within its bin by the share of the bin it needs: the edges to a fraction of a pixel. */
			float run = 0.0f;
			int b = 0;
			const auto reach = [&](float share) {
				const float wanted = share * mass[k];
				for (; b < bins && run + p[b] < wanted; ++b)
					run += p[b];
				return static_cast<float>(b) + (b < bins && p[b] > 0.0f ? (wanted - run) / p[b] : 0.0f) - 0.5f;
			};
			top[k] = reach(0.1f);
			bottom[k] = reach(0.9f);
			total += mass[k], meanTop += mass[k] * top[k], meanBottom += mass[k] * bottom[k];
			++used;
		}
		if (used < 3)
			continue;
		meanTop /= total, meanBottom /= total;
		const float height = std::max(1.0f, meanBottom - meanTop);
		/* How far the strips' edges stray from level, against the band's height: 0 when they line up (a scale-free measure). */
		float stray = 0.0f;
		for (int st = 0; st < strips; ++st) {
			const std::size_t k = static_cast<std::size_t>(st);
			if (mass[k] >= kMinStripTransitions)
				stray += mass[k] * ((top[k] - meanTop) * (top[k] - meanTop) + (bottom[k] - meanBottom) * (bottom[k] - meanBottom));
		}
		spread_[i] = stray / (total * height * height);
		if (best < 0 || spread_[i] < spread_[static_cast<std::size_t>(best)])
			best = static_cast<int>(i);
	}
	if (best < 0)
		return -1;
	position = static_cast<float>(best);
	const std::size_t b = static_cast<std::size_t>(best);
	if (b > 0 && b + 1 < lastCount_ && spread_[b - 1] >= 0.0f && spread_[b + 1] >= 0.0f) {
		const float l = spread_[b - 1], m = spread_[b], r = spread_[b + 1];
		const float curve = l - 2.0f * m + r;
		if (curve > 0.0f)
			position += std::clamp(0.5f * (l - r) / curve, -0.5f, 0.5f);
	}
	return best;
}

} /* namespace wayword::textspot */
