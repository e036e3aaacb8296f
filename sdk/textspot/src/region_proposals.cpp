#include "wayword/textspot/region_proposals.h"

#include <algorithm>
#include <cmath>

namespace wayword::textspot {

RegionProposer::RegionProposer(const RegionProposalConfig &config, int max_width, int max_height)
	: config_(config), scale_(1 << std::clamp(config.level, 0, 4)),
	  extractor_(std::max(1, max_width / scale_ + 1), std::max(1, max_height / scale_ + 1), config.regions)
{
	config_.level = std::clamp(config_.level, 0, 4);
	maskStride_ = max_width / scale_ + 1;
	mask_.resize(static_cast<std::size_t>(maskStride_) * static_cast<std::size_t>(max_height / scale_ + 1));
	config_.block = std::max(1, config_.block);
	busy_.resize(static_cast<std::size_t>((maskStride_ / config_.block + 1) * ((max_height / scale_ + 1) / config_.block + 1)));
	const std::size_t capacity = static_cast<std::size_t>(std::max(1, config.regions.max_regions)) * 2;
	letters_.resize(capacity);
	boxes_.resize(capacity);
	byLeft_.resize(capacity);
	parent_.resize(capacity);
	groups_.resize(capacity);
	proposals_.resize(static_cast<std::size_t>(std::max(1, config.max_proposals)));
}

int RegionProposer::find(int i)
{
	while (parent_[static_cast<std::size_t>(i)] != i)
		i = parent_[static_cast<std::size_t>(i)] = parent_[static_cast<std::size_t>(parent_[static_cast<std::size_t>(i)])];
	return i;
}

void RegionProposer::buildMask(const GrayView &image, const geometry::SurfacePriors *priors)
{
	/* Blocks with contrast. */
	const int b = config_.block;
	const int bw = (image.width + b - 1) / b, bh = (image.height + b - 1) / b;
	for (int by = 0; by < bh; ++by)
		for (int bx = 0; bx < bw; ++bx) {
			int lo = 255, hi = 0;
			for (int y = by * b; y < std::min(image.height, (by + 1) * b); ++y) {
				const std::uint8_t *row = image.data + static_cast<std::ptrdiff_t>(y) * image.stride;
				for (int x = bx * b; x < std::min(image.width, (bx + 1) * b); ++x)
					lo = std::min(lo, static_cast<int>(row[x])), hi = std::max(hi, static_cast<int>(row[x]));
			}
			busy_[static_cast<std::size_t>(by * bw + bx)] = hi - lo >= config_.min_block_contrast;
		}
	auto nearBusy = [&](int bx, int by) {
		for (int y = std::max(0, by - 1); y <= std::min(bh - 1, by + 1); ++y)
			for (int x = std::max(0, bx - 1); x <= std::min(bw - 1, bx + 1); ++x)
				if (busy_[static_cast<std::size_t>(y * bw + x)])
					return true;
		return false;
	};
	/* A block takes part when it or a neighbour has contrast and (with priors) its cell is a vertical surface. */
	for (int by = 0; by < bh; ++by)
		for (int bx = 0; bx < bw; ++bx) {
			bool on = nearBusy(bx, by);
			if (on && priors) {
				const geometry::SurfaceCell &c = priors->at((static_cast<float>(bx * b) + 0.5f * static_cast<float>(b)) * static_cast<float>(scale_),
									    (static_cast<float>(by * b) + 0.5f * static_cast<float>(b)) * static_cast<float>(scale_));
				on = c.state == geometry::SurfaceCell::State::kUnknown
					     ? config_.keep_without_depth
					     : (!config_.require_vertical || c.state == geometry::SurfaceCell::State::kVertical);
			}
			const std::uint8_t value = on ? 1 : 0;
			for (int y = by * b; y < std::min(image.height, (by + 1) * b); ++y)
				std::fill_n(mask_.data() + static_cast<std::ptrdiff_t>(y) * maskStride_ + bx * b, std::min(b, image.width - bx * b), value);
		}
}

void RegionProposer::keepLetters(const geometry::SurfacePriors *priors, float roll, float cx, float cy)
{
	const float c = std::cos(roll), s = std::sin(roll);
	const float k = static_cast<float>(scale_);
	for (const ExtremalRegion &r : extractor_.regions()) {
		/* In frame pixels. */
		const float x0 = static_cast<float>(r.x0) * k, y0 = static_cast<float>(r.y0) * k;
		const float x1 = static_cast<float>(r.x1 + 1) * k, y1 = static_cast<float>(r.y1 + 1) * k;
		if (priors) {
			const geometry::SurfaceCell &cell = priors->at(0.5f * (x0 + x1), 0.5f * (y0 + y1));
			if (cell.depth > 0.0f) {
				/* Physical height: pixels at the depth under it, through the focal length. */
				const double metres = static_cast<double>(y1 - y0) * static_cast<double>(cell.depth) / priors->rgb().fy;
				if (metres < config_.min_letter_height || metres > config_.max_letter_height)
					continue;
			} else if (!config_.keep_without_depth) {
				continue;
			}
		}
		if (letterCount_ == letters_.size()) {
			++stats_.dropped;
			continue;
		}
		ExtremalRegion &kept = letters_[letterCount_];
		kept = r;
		kept.x0 = static_cast<int>(x0), kept.y0 = static_cast<int>(y0), kept.x1 = static_cast<int>(x1) - 1,
		kept.y1 = static_cast<int>(y1) - 1;
		/* The box's corners in the roll-free frame (rotated by -roll about the image centre); its bounds there. */
		Letter &b = boxes_[letterCount_++];
		b.x0 = b.y0 = 1e9f, b.x1 = b.y1 = -1e9f;
		for (const float px : {x0, x1})
			for (const float py : {y0, y1}) {
				const float dx = px - cx, dy = py - cy;
				const float rx = c * dx + s * dy, ry = -s * dx + c * dy;
				b.x0 = std::min(b.x0, rx), b.x1 = std::max(b.x1, rx), b.y0 = std::min(b.y0, ry), b.y1 = std::max(b.y1, ry);
			}
		b.height = b.y1 - b.y0;
		b.cy = 0.5f * (b.y0 + b.y1);
		b.bright = r.bright;
	}
	stats_.on_surface = static_cast<int>(letterCount_);
}

void RegionProposer::fuse(float roll, float cx, float cy, int width, int height)
{
	const int n = static_cast<int>(letterCount_);
	for (int i = 0; i < n; ++i)
		byLeft_[static_cast<std::size_t>(i)] = i, parent_[static_cast<std::size_t>(i)] = i;
	std::sort(byLeft_.begin(), byLeft_.begin() + n,
		  [&](int a, int b) { return boxes_[static_cast<std::size_t>(a)].x0 < boxes_[static_cast<std::size_t>(b)].x0; });
	float tallest = 0.0f;
	for (int i = 0; i < n; ++i)
		tallest = std::max(tallest, boxes_[static_cast<std::size_t>(i)].height);
	/* Sweep by left edge: a partner starts before this box's right edge plus both expansions. */
	for (int ii = 0; ii < n; ++ii) {
		const Letter &a = boxes_[static_cast<std::size_t>(byLeft_[static_cast<std::size_t>(ii)])];
		const float reach = a.x1 + config_.expand * (a.height + tallest);
		for (int jj = ii + 1; jj < n; ++jj) {
			const Letter &b = boxes_[static_cast<std::size_t>(byLeft_[static_cast<std::size_t>(jj)])];
			if (b.x0 > reach)
				break;
			if (a.bright != b.bright)
				continue;
			const float tall = std::max(a.height, b.height), low = std::min(a.height, b.height);
			if (tall > config_.max_height_ratio * low || std::abs(a.cy - b.cy) > config_.max_centre_offset * tall)
				continue;
			const float gap = std::max(b.x0 - a.x1, a.x0 - b.x1);
			if (gap > config_.expand * (a.height + b.height))
				continue;
			const int ra = find(byLeft_[static_cast<std::size_t>(ii)]), rb = find(byLeft_[static_cast<std::size_t>(jj)]);
			if (ra != rb)
				parent_[static_cast<std::size_t>(std::max(ra, rb))] = std::min(ra, rb);
		}
	}
	/* Each group's box in the roll-free frame (x, y, width, height as x0, y0, x1, y1) and its size. */
	for (int i = 0; i < n; ++i)
		groups_[static_cast<std::size_t>(i)] = Proposal{1e9f, 1e9f, -1e9f, -1e9f, -1, 0.0f};
	for (int i = 0; i < n; ++i) {
		const Letter &b = boxes_[static_cast<std::size_t>(i)];
		Proposal &g = groups_[static_cast<std::size_t>(find(i))];
		g.x = std::min(g.x, b.x0), g.y = std::min(g.y, b.y0), g.width = std::max(g.width, b.x1), g.height = std::max(g.height, b.y1);
		g.score += 1.0f;
	}
	if (config_.median_line) {
		/*
		 * Vertically, a group is its letters' median line and height: one taller region
		 * fused in (a plate's edge, a grid line's segment) would otherwise stretch it.
		 */
		for (int i = 0; i < n; ++i) {
			byLeft_[static_cast<std::size_t>(i)] = i;
			parent_[static_cast<std::size_t>(i)] = find(i); /* flat: the sort below only reads roots */
		}
		auto rootOf = [&](int i) { return parent_[static_cast<std::size_t>(i)]; };
		std::sort(byLeft_.begin(), byLeft_.begin() + n, [&](int a, int b) {
			return rootOf(a) != rootOf(b) ? rootOf(a) < rootOf(b)
						      : boxes_[static_cast<std::size_t>(a)].height < boxes_[static_cast<std::size_t>(b)].height;
		});
		for (int start = 0; start < n;) {
			const int root = rootOf(byLeft_[static_cast<std::size_t>(start)]);
			int end = start;
			while (end < n && rootOf(byLeft_[static_cast<std::size_t>(end)]) == root)
				++end;
			const Letter &middle = boxes_[static_cast<std::size_t>(byLeft_[static_cast<std::size_t>((start + end) / 2)])];
			Proposal &g = groups_[static_cast<std::size_t>(root)];
			g.y = std::max(g.y, middle.cy - 0.5f * middle.height);
			g.height = std::min(g.height, middle.cy + 0.5f * middle.height);
			start = end;
		}
	}
	/* Groups of enough letters and a word's shape, back in the image (their axis-aligned bounds), most letters first. */
	const float c = std::cos(roll), s = std::sin(roll);
	int kept = 0;
	for (int i = 0; i < n; ++i) {
		if (find(i) != i)
			continue;
		const Proposal &g = groups_[static_cast<std::size_t>(i)];
		if (g.score < static_cast<float>(config_.min_regions))
			continue;
		const float w = g.width - g.x, h = g.height - g.y;
		if (h <= 0.0f || w < config_.min_aspect * h || w > config_.max_aspect * h)
			continue;
		float x0 = 1e9f, y0 = 1e9f, x1 = -1e9f, y1 = -1e9f;
		for (const float rx : {g.x, g.width})
			for (const float ry : {g.y, g.height}) {
				const float px = c * rx - s * ry + cx, py = s * rx + c * ry + cy;
				x0 = std::min(x0, px), x1 = std::max(x1, px), y0 = std::min(y0, py), y1 = std::max(y1, py);
			}
		x0 = std::max(0.0f, x0), y0 = std::max(0.0f, y0);
		x1 = std::min(static_cast<float>(width), x1), y1 = std::min(static_cast<float>(height), y1);
		if (x1 - x0 < 4.0f || y1 - y0 < 4.0f)
			continue;
		groups_[static_cast<std::size_t>(kept++)] = Proposal{x0, y0, x1 - x0, y1 - y0, -1, g.score};
	}
	stats_.groups = kept;
	std::size_t overflow = 0;
	proposalCount_ = suppressNonMaxima({groups_.data(), static_cast<std::size_t>(kept)}, config_.nms_overlap, proposals_, overflow);
	stats_.dropped += static_cast<int>(overflow);
	stats_.proposals = static_cast<int>(proposalCount_);
}

void RegionProposer::propose(const GrayView &image, const geometry::SurfacePriors *priors, float roll)
{
	stats_ = {};
	letterCount_ = proposalCount_ = 0;
	extractor_.clear();
	/* Larger than the frame it was sized for: nothing proposed (the extractor would refuse it too). */
	if (!image.data || image.width <= 0 || image.height <= 0 || image.width > maskStride_ ||
	    static_cast<std::size_t>(image.height) * static_cast<std::size_t>(maskStride_) > mask_.size())
		return;
	buildMask(image, priors);
	maskWidth_ = image.width, maskHeight_ = image.height;
	const std::uint8_t *mask = mask_.data();
	bool ok = true;
	if (config_.dark)
		ok = extractor_.extract(image, mask, maskStride_, false);
	if (ok && config_.bright)
		ok = extractor_.extract(image, mask, maskStride_, true);
	stats_.pixels = extractor_.stats().pixels;
	stats_.regions = extractor_.stats().regions;
	stats_.dropped = extractor_.stats().dropped;
	if (!ok)
		return;
	const float cx = 0.5f * static_cast<float>(image.width * scale_), cy = 0.5f * static_cast<float>(image.height * scale_);
	keepLetters(priors, roll, cx, cy);
	fuse(roll, cx, cy, image.width * scale_, image.height * scale_);
}

} /* namespace wayword::textspot */
