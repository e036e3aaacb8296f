#include "wayword/textspot/image_pyramid.h"

#include <algorithm>

namespace wayword::textspot {

ImagePyramid::ImagePyramid(int max_width, int max_height, int levels)
	: maxWidth_(max_width), maxHeight_(max_height), levels_(std::max(1, levels))
{
	storage_.resize(static_cast<std::size_t>(levels_));
	views_.resize(static_cast<std::size_t>(levels_));
	int w = max_width, h = max_height;
	for (int l = 1; l < levels_; ++l) {
		w = (w + 1) / 2;
		h = (h + 1) / 2;
		storage_[static_cast<std::size_t>(l)].assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), 0);
	}
	rows_.assign(static_cast<std::size_t>(5) * static_cast<std::size_t>((max_width + 1) / 2), 0);
}

namespace {

/* Horizontal [1 4 6 4 1] at every other column, borders replicated. */
void filterRow(const std::uint8_t *src, int width, int *out, int outWidth)
{
	auto at = [src, width](int x) { return static_cast<int>(src[std::clamp(x, 0, width - 1)]); };
	auto clamped = [&](int x) {
		const int c = 2 * x;
		out[x] = at(c - 2) + 4 * at(c - 1) + 6 * at(c) + 4 * at(c + 1) + at(c + 2);
	};
	/* Columns whose five taps lie inside the row need no clamping: all but a border or two. */
	const int first = std::min(outWidth, 1), last = std::max(first, std::min(outWidth, (width - 3) / 2 + 1));
	for (int x = 0; x < first; ++x)
		clamped(x);
	for (int x = first; x < last; ++x) {
		const std::uint8_t *p = src + 2 * x;
		out[x] = p[-2] + 4 * p[-1] + 6 * p[0] + 4 * p[1] + p[2];
	}
	for (int x = last; x < outWidth; ++x)
		clamped(x);
}

} /* namespace */

bool ImagePyramid::build(const GrayView &image)
{
	if (image.width > maxWidth_ || image.height > maxHeight_ || image.width < 1 || image.height < 1)
		return false;
	views_[0] = image;
	for (int l = 1; l < levels_; ++l) {
		const GrayView &src = views_[static_cast<std::size_t>(l - 1)];
		const int w = (src.width + 1) / 2, h = (src.height + 1) / 2;
		std::uint8_t *dst = storage_[static_cast<std::size_t>(l)].data();
		/* A ring of five filtered source rows, indexed by source row modulo 5. */
		int cached[5] = {-1, -1, -1, -1, -1};
		auto row = [&](int y) -> const int * {
			y = std::clamp(y, 0, src.height - 1);
			int *slot = &rows_[static_cast<std::size_t>(y % 5) * static_cast<std::size_t>(w)];
			if (cached[y % 5] != y) {
				filterRow(src.data + y * src.stride, src.width, slot, w);
				cached[y % 5] = y;
			}
			return slot;
		};
		for (int y = 0; y < h; ++y) {
			const int c = 2 * y;
			const int *r0 = row(c - 2), *r1 = row(c - 1), *r2 = row(c), *r3 = row(c + 1), *r4 = row(c + 2);
			for (int x = 0; x < w; ++x)
				dst[y * w + x] = static_cast<std::uint8_t>((r0[x] + 4 * r1[x] + 6 * r2[x] + 4 * r3[x] + r4[x] + 128) >> 8);
		}
		views_[static_cast<std::size_t>(l)] = GrayView{dst, w, h, w};
	}
	return true;
}

} /* namespace wayword::textspot */
