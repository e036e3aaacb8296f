#include "wayword/textspot/image_pyramid.h"

#include <algorithm>
#include <cstring>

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
	columns_.assign(static_cast<std::size_t>(std::max(1, max_width)) + 4, 0);
}

namespace {

#if defined(__GNUC__)
using Bytes16 = std::uint8_t __attribute__((vector_size(16)));
using Words16 = std::uint16_t __attribute__((vector_size(32)));
#endif

/*
 * The vertical [1 4 6 4 1] of five source rows at every column, into out[2 ..
 * width + 1]; out[0..1] and out[width + 2 .. width + 3] repeat the first and last
 * column (borders replicated). Sixteen bits suffice: at most 16 x 255.
 */
void filterColumns(const std::uint8_t *const rows[5], int width, std::uint16_t *out)
{
	int x = 0;
#if defined(__GNUC__)
	for (; x + 16 <= width; x += 16) {
		Bytes16 b[5];
		for (int k = 0; k < 5; ++k)
			std::memcpy(&b[k], rows[k] + x, sizeof(Bytes16));
		const Words16 sum = __builtin_convertvector(b[0], Words16) + __builtin_convertvector(b[4], Words16) +
				    4 * (__builtin_convertvector(b[1], Words16) + __builtin_convertvector(b[3], Words16)) + 6 * __builtin_convertvector(b[2], Words16);
		std::memcpy(out + 2 + x, &sum, sizeof sum);
	}
#endif
	for (; x < width; ++x)
		out[2 + x] = static_cast<std::uint16_t>(rows[0][x] + rows[4][x] + 4 * (rows[1][x] + rows[3][x]) + 6 * rows[2][x]);
	out[0] = out[1] = out[2];
	out[width + 2] = out[width + 3] = out[width + 1];
}

} /* namespace */

bool ImagePyramid::build(const GrayView &image)
{
	if (image.width > maxWidth_ || image.height > maxHeight_ || image.width < 1 || image.height < 1)
		return false;
	views_[0] = image;
	/*
	 * Each output row: the vertical pass over the five source rows around it, at every
	 * column, then the horizontal pass at every other column. The vertical pass runs
	 * along memory (sixteen columns at once); the strided horizontal one is done once
	 * an output row rather than once a source row, half as often. The filter is
	 * separable with replicated borders, so either order gives the same integers.
	 */
	for (int l = 1; l < levels_; ++l) {
		const GrayView &src = views_[static_cast<std::size_t>(l - 1)];
		const int w = (src.width + 1) / 2, h = (src.height + 1) / 2;
		std::uint8_t *dst = storage_[static_cast<std::size_t>(l)].data();
		std::uint16_t *v = columns_.data();
		for (int y = 0; y < h; ++y) {
			const std::uint8_t *rows[5];
			for (int k = 0; k < 5; ++k)
				rows[k] = src.data + std::clamp(2 * y + k - 2, 0, src.height - 1) * src.stride;
			filterColumns(rows, src.width, v);
			std::uint8_t *out = dst + y * w;
			for (int x = 0; x < w; ++x) {
				const std::uint16_t *c = v + 2 * x; /* source column 2x - 2 */
				out[x] = static_cast<std::uint8_t>((c[0] + c[4] + 4 * (c[1] + c[3]) + 6 * c[2] + 128) >> 8);
			}
		}
		views_[static_cast<std::size_t>(l)] = GrayView{dst, w, h, w};
	}
	return true;
}

} /* namespace wayword::textspot */
