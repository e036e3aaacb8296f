#include "wayword/textspot/letter_count.h"

#include <algorithm>
#include <cstddef>

namespace wayword::textspot {

LetterCounter::LetterCounter(int max_width, int max_height) : maxWidth_(std::max(1, max_width)), maxHeight_(std::max(1, max_height))
{
	const std::size_t pixels = static_cast<std::size_t>(maxWidth_) * static_cast<std::size_t>(maxHeight_);
	labels_.resize(pixels);
	/* At most one new label per pixel. */
	parent_.resize(pixels);
	minX_.resize(pixels);
	maxX_.resize(pixels);
	minY_.resize(pixels);
	maxY_.resize(pixels);
}

std::int32_t LetterCounter::find(std::int32_t label)
{
	while (parent_[static_cast<std::size_t>(label)] != label) {
		const std::int32_t up = parent_[static_cast<std::size_t>(parent_[static_cast<std::size_t>(label)])];
		parent_[static_cast<std::size_t>(label)] = up;
		label = up;
	}
	return label;
}

void LetterCounter::join(std::int32_t a, std::int32_t b)
{
	a = find(a), b = find(b);
	if (a != b)
		parent_[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
}

LetterCounter::Letters LetterCounter::count(const std::uint8_t *ink, int width, int height, int stride, int from, int to, int top, int bottom)
{
	Letters letters;
	if (ink == nullptr || width <= 0 || height <= 0 || width > maxWidth_ || height > maxHeight_)
		return letters;
	const std::size_t w = static_cast<std::size_t>(width);
	std::int32_t next = 0;
	/* One pass: each ink pixel takes a neighbour's label above or to the left (8-connected) and joins the others'. */
	for (int y = 0; y < height; ++y) {
		const std::uint8_t *row = ink + static_cast<std::ptrdiff_t>(y) * stride;
		std::int32_t *labels = &labels_[static_cast<std::size_t>(y) * w];
		const std::int32_t *above = y > 0 ? labels - w : nullptr;
		for (int x = 0; x < width; ++x) {
			labels[x] = -1;
			if (row[x] == 0)
				continue;
			std::int32_t label = x > 0 ? labels[x - 1] : -1;
			if (above)
				for (int dx = -1; dx <= 1; ++dx) {
					const int ax = x + dx;
					if (ax < 0 || ax >= width || above[ax] < 0)
						continue;
					if (label < 0)
						label = above[ax];
					else
						join(label, above[ax]);
				}
			if (label < 0) {
				label = next++;
				parent_[static_cast<std::size_t>(label)] = label;
				minX_[static_cast<std::size_t>(label)] = maxX_[static_cast<std::size_t>(label)] = x;
				minY_[static_cast<std::size_t>(label)] = maxY_[static_cast<std::size_t>(label)] = y;
			}
			labels[x] = label;
			const std::size_t at = static_cast<std::size_t>(label);
			minX_[at] = std::min(minX_[at], x), maxX_[at] = std::max(maxX_[at], x);
			minY_[at] = std::min(minY_[at], y), maxY_[at] = std::max(maxY_[at], y);
		}
	}
	/* Extents into the roots (a root is its set's smallest label, so it comes first). */
	for (std::int32_t label = 0; label < next; ++label) {
		const std::size_t root = static_cast<std::size_t>(find(label)), at = static_cast<std::size_t>(label);
		if (root == at)
			continue;
		minX_[root] = std::min(minX_[root], minX_[at]), maxX_[root] = std::max(maxX_[root], maxX_[at]);
		minY_[root] = std::min(minY_[root], minY_[at]), maxY_[root] = std::max(maxY_[root], maxY_[at]);
	}
	for (std::int32_t label = 0; label < next; ++label) {
		const std::size_t at = static_cast<std::size_t>(label);
		if (parent_[at] != label || minY_[at] > top || maxY_[at] < bottom)
			continue;
		const int centre2 = minX_[at] + maxX_[at]; /* twice the centre column */
		if (centre2 >= 2 * from && centre2 < 2 * to)
			++letters.inside;
		else if (maxX_[at] >= from && minX_[at] < to)
			++letters.straddling;
	}
	return letters;
}

} /* namespace wayword::textspot */
