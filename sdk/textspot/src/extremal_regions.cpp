#include "wayword/textspot/extremal_regions.h"

#include <algorithm>
#include <array>

namespace wayword::textspot {

namespace {

/*
 * 4 x the Euler-number contribution of one 2 x 2 quad, 8-connected foreground (Gray's
 * quad counts: E = (Q1 - Q3 - 2 QD) / 4). Bits: top-left 1, top-right 2, bottom-left
 * 4, bottom-right 8.
 */
constexpr std::array<int, 16> kQuad = [] {
	std::array<int, 16> q{};
	for (int b = 0; b < 16; ++b) {
		const int n = (b & 1) + ((b >> 1) & 1) + ((b >> 2) & 1) + ((b >> 3) & 1);
		q[static_cast<std::size_t>(b)] = n == 1 ? 1 : n == 3 ? -1 : (b == 9 || b == 6) ? -2 : 0;
	}
	return q;
}();

int quadDelta(int pattern, int self) { return kQuad[static_cast<std::size_t>(pattern | self)] - kQuad[static_cast<std::size_t>(pattern)]; }

} /* namespace */

ExtremalRegionExtractor::ExtremalRegionExtractor(int max_width, int max_height, const ExtremalRegionConfig &config)
	: config_(config), maxWidth_(std::max(1, max_width)), maxHeight_(std::max(1, max_height))
{
	const std::size_t padded = static_cast<std::size_t>(maxWidth_ + 2) * static_cast<std::size_t>(maxHeight_ + 2);
	parent_.assign(padded, -1);
	nodes_.resize(padded);
	order_.resize(static_cast<std::size_t>(maxWidth_) * static_cast<std::size_t>(maxHeight_));
	touched_.resize(order_.size());
	regions_.resize(static_cast<std::size_t>(std::max(1, config_.max_regions)));
}

void ExtremalRegionExtractor::clear()
{
	count_ = 0;
	stats_ = {};
}

std::int32_t ExtremalRegionExtractor::find(std::int32_t i)
{
	while (parent_[static_cast<std::size_t>(i)] != i) {
		const std::int32_t up = parent_[static_cast<std::size_t>(i)];
		parent_[static_cast<std::size_t>(i)] = parent_[static_cast<std::size_t>(up)]; /* path halving */
		i = parent_[static_cast<std::size_t>(i)];
	}
	return i;
}

void ExtremalRegionExtractor::report(const Node &n)
{
	if (n.bgrowth < 0.0f)
		return;
	if (count_ == regions_.size()) {
		++stats_.dropped;
		return;
	}
	ExtremalRegion &r = regions_[count_++];
	/* Padded coordinates back to the image's. */
	r.x0 = n.bx0 - 1, r.y0 = n.by0 - 1, r.x1 = n.bx1 - 1, r.y1 = n.by1 - 1;
	r.area = n.barea;
	r.holes = n.bholes;
	r.level = static_cast<std::uint8_t>(bright_ ? 255 - n.blevel : n.blevel);
	r.bright = bright_;
	r.growth = n.bgrowth;
	++stats_.regions;
}

void ExtremalRegionExtractor::join(std::int32_t a, std::int32_t b)
{
	Node &na = nodes_[static_cast<std::size_t>(a)], &nb = nodes_[static_cast<std::size_t>(b)];
	const bool keepA = na.area >= nb.area;
	Node &big = keepA ? na : nb, &small = keepA ? nb : na;
	/*
	 * Two regions of letter size meeting end as regions (two letters touching at the
	 * background's level, a letter reaching a plate's edge): each is reported at its best.
	 * A speck joining a letter changes nothing.
	 */
	if (big.area >= config_.min_area && small.area >= config_.min_area) {
		report(big);
		report(small);
		big.bgrowth = -1.0f;
	}
	big.area += small.area;
	big.x0 = std::min(big.x0, small.x0), big.y0 = std::min(big.y0, small.y0);
	big.x1 = std::max(big.x1, small.x1), big.y1 = std::max(big.y1, small.y1);
	big.euler4 += small.euler4;
	big.darkest = std::min(big.darkest, small.darkest);
	parent_[static_cast<std::size_t>(keepA ? b : a)] = keepA ? a : b;
}

void ExtremalRegionExtractor::evaluate(std::int32_t root, int level)
{
	Node &n = nodes_[static_cast<std::size_t>(root)];
	const float growth = n.lastLevel >= 0 ? static_cast<float>(n.area - n.lastArea) /
							 (static_cast<float>(n.lastArea) * static_cast<float>(level - n.lastLevel))
					      : -1.0f;
	n.lastArea = n.area;
	n.lastLevel = static_cast<std::int16_t>(level);
	remember(n, growth, level);
}

void ExtremalRegionExtractor::consider(Node &n, int level)
{
	/*
	 * Unchanged since it was last evaluated and for at least one level since: the same
	 * set at every threshold up to level - 1 (a sharp letter grows at one level only).
	 */
	if (n.lastLevel < 0 || n.lastLevel >= level - 1 || n.area != n.lastArea)
		return;
	remember(n, 0.0f, level - 1);
}

void ExtremalRegionExtractor::remember(Node &n, float growth, int level)
{
	if (growth < 0.0f || growth > config_.max_growth || (n.bgrowth >= 0.0f && growth >= n.bgrowth))
		return;
	const int w = n.x1 - n.x0 + 1, h = n.y1 - n.y0 + 1;
	if (n.area < config_.min_area || h < config_.min_height || h > config_.max_height || level - n.darkest < config_.min_contrast)
		return;
	const float aspect = static_cast<float>(w) / static_cast<float>(h);
	const float fill = static_cast<float>(n.area) / static_cast<float>(w * h);
	const int holes = 1 - n.euler4 / 4;
	if (aspect < config_.min_aspect || aspect > config_.max_aspect || fill < config_.min_fill || fill > config_.max_fill ||
	    holes > config_.max_holes || holes < 0)
		return;
	n.bx0 = n.x0, n.by0 = n.y0, n.bx1 = n.x1, n.by1 = n.y1;
	n.barea = n.area;
	n.bholes = static_cast<std::int16_t>(holes);
	n.blevel = static_cast<std::int16_t>(level);
	n.bgrowth = growth;
}

bool ExtremalRegionExtractor::extract(const GrayView &image, const std::uint8_t *mask, int mask_stride, bool bright)
{
	if (!image.data || image.width <= 0 || image.height <= 0 || image.width > maxWidth_ || image.height > maxHeight_)
		return false;
	bright_ = bright;
	const int W = image.width + 2;
	std::fill(parent_.begin(), parent_.begin() + static_cast<std::ptrdiff_t>(W) * (image.height + 2), -1);

	/* Counting sort of the pixels that take part, by level (inverted for bright regions). */
	std::array<int, 257> start{};
	for (int y = 0; y < image.height; ++y) {
		const std::uint8_t *row = image.data + static_cast<std::ptrdiff_t>(y) * image.stride;
		const std::uint8_t *m = mask ? mask + static_cast<std::ptrdiff_t>(y) * mask_stride : nullptr;
		for (int x = 0; x < image.width; ++x)
			if (!m || m[x])
				++start[static_cast<std::size_t>((bright ? 255 - row[x] : row[x]) + 1)];
	}
	for (int g = 1; g <= 256; ++g)
		start[static_cast<std::size_t>(g)] += start[static_cast<std::size_t>(g - 1)];
	const int total = start[256];
	std::array<int, 256> next{};
	std::copy(start.begin(), start.begin() + 256, next.begin());
	for (int y = 0; y < image.height; ++y) {
		const std::uint8_t *row = image.data + static_cast<std::ptrdiff_t>(y) * image.stride;
		const std::uint8_t *m = mask ? mask + static_cast<std::ptrdiff_t>(y) * mask_stride : nullptr;
		for (int x = 0; x < image.width; ++x)
			if (!m || m[x])
				order_[static_cast<std::size_t>(next[static_cast<std::size_t>(bright ? 255 - row[x] : row[x])]++)] =
					(y + 1) * W + x + 1;
	}
	stats_.pixels += total;

	const std::int32_t offsets[8] = {-W - 1, -W, -W + 1, -1, 1, W - 1, W, W + 1}; /* nw n ne w e sw s se */
	for (int g = 0; g < 256; ++g) {
		int touched = 0;
		for (int k = start[static_cast<std::size_t>(g)]; k < start[static_cast<std::size_t>(g + 1)]; ++k) {
			const std::int32_t p = order_[static_cast<std::size_t>(k)];
			int in[8];
			for (int d = 0; d < 8; ++d)
				in[d] = parent_[static_cast<std::size_t>(p + offsets[d])] >= 0;
			/* The four quads p completes, p's bit in each: tl 1, tr 2, bl 4, br 8. */
			const int euler = quadDelta(in[0] | in[1] << 1 | in[3] << 2, 8) + quadDelta(in[1] | in[2] << 1 | in[4] << 3, 4) +
					  quadDelta(in[3] | in[5] << 2 | in[6] << 3, 2) + quadDelta(in[4] << 1 | in[6] << 2 | in[7] << 3, 1);
			parent_[static_cast<std::size_t>(p)] = p;
			Node &n = nodes_[static_cast<std::size_t>(p)];
			const std::int16_t x = static_cast<std::int16_t>(p % W), y = static_cast<std::int16_t>(p / W);
			n.area = 1;
			n.x0 = n.x1 = x, n.y0 = n.y1 = y;
			n.euler4 = euler;
			n.lastArea = 0;
			n.lastLevel = -1;
			n.darkest = static_cast<std::int16_t>(g);
			n.evaluated = -1;
			n.touched = static_cast<std::int16_t>(g);
			n.bgrowth = -1.0f;
			for (int d = 0; d < 8; ++d) {
				if (!in[d])
					continue;
				const std::int32_t a = find(p), b = find(p + offsets[d]);
				if (a == b)
					continue;
				/* A region from an earlier level, first touched at this one: as it stood until now. */
				Node &other = nodes_[static_cast<std::size_t>(b)];
				if (other.touched != g) {
					other.touched = static_cast<std::int16_t>(g);
					consider(other, g);
				}
				join(a, b);
			}
			touched_[static_cast<std::size_t>(touched++)] = p;
		}
		for (int t = 0; t < touched; ++t) {
			const std::int32_t root = find(touched_[static_cast<std::size_t>(t)]);
			Node &n = nodes_[static_cast<std::size_t>(root)];
			if (n.evaluated == g)
				continue;
			n.evaluated = static_cast<std::int16_t>(g);
			evaluate(root, g);
		}
	}
	/* The regions still standing at the last level. */
	for (int k = 0; k < total; ++k) {
		const std::int32_t p = order_[static_cast<std::size_t>(k)];
		if (parent_[static_cast<std::size_t>(p)] == p) {
			consider(nodes_[static_cast<std::size_t>(p)], 256);
			report(nodes_[static_cast<std::size_t>(p)]);
		}
	}
	return true;
}

} /* namespace wayword::textspot */
