#include "wayword/textspot/letter_count.h"

#include <algorithm>
#include <cstddef>

namespace wayword::textspot {

void LetterCounter::Pieces::reserve(std::size_t pixels)
{
	/* At most one provisional label per pixel. */
	labels.resize(pixels);
	parent.resize(pixels);
	first.resize(pixels);
	minX.resize(pixels);
	maxX.resize(pixels);
	minY.resize(pixels);
	maxY.resize(pixels);
}

std::int32_t LetterCounter::Pieces::find(std::int32_t label)
{
	while (parent[static_cast<std::size_t>(label)] != label) {
		const std::int32_t up = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(label)])];
		parent[static_cast<std::size_t>(label)] = up;
		label = up;
	}
	return label;
}

void LetterCounter::Pieces::join(std::int32_t a, std::int32_t b)
{
	a = find(a), b = find(b);
	if (a != b)
		parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
}

void LetterCounter::Pieces::label(const Ink &ink)
{
	const std::size_t w = static_cast<std::size_t>(ink.width);
	count = 0;
	/* One pass: each ink pixel takes a neighbour's label above or to the left (8-connected) and joins the others'. */
	for (int y = 0; y < ink.height; ++y) {
		const std::uint8_t *row = ink.pixels + static_cast<std::ptrdiff_t>(y) * ink.stride;
		std::int32_t *here = &labels[static_cast<std::size_t>(y) * w];
		const std::int32_t *above = y > 0 ? here - w : nullptr;
		for (int x = 0; x < ink.width; ++x) {
			here[x] = -1;
			if (row[x] == 0)
				continue;
			std::int32_t mine = x > 0 ? here[x - 1] : -1;
			if (above)
				for (int ax = std::max(0, x - 1); ax <= std::min(ink.width - 1, x + 1); ++ax) {
					if (above[ax] < 0)
						continue;
					if (mine < 0)
						mine = above[ax];
					else
						join(mine, above[ax]);
				}
			const std::size_t at = static_cast<std::size_t>(mine < 0 ? count : mine);
			if (mine < 0) {
				mine = count++;
				parent[at] = mine;
				first[at] = static_cast<std::int32_t>(static_cast<std::size_t>(y) * w + static_cast<std::size_t>(x));
				minX[at] = maxX[at] = x;
				minY[at] = maxY[at] = y;
			}
			here[x] = mine;
			minX[at] = std::min(minX[at], x), maxX[at] = std::max(maxX[at], x);
			minY[at] = std::min(minY[at], y), maxY[at] = std::max(maxY[at], y);
		}
	}
	/* Extents into the roots (a root is its set's smallest label). */
	for (std::int32_t label = 0; label < count; ++label) {
		const std::size_t root = static_cast<std::size_t>(find(label)), at = static_cast<std::size_t>(label);
		if (root == at)
			continue;
		minX[root] = std::min(minX[root], minX[at]), maxX[root] = std::max(maxX[root], maxX[at]);
		minY[root] = std::min(minY[root], minY[at]), maxY[root] = std::max(maxY[root], maxY[at]);
	}
}

LetterCounter::LetterCounter(int max_width, int max_height) : maxWidth_(std::max(1, max_width)), maxHeight_(std::max(1, max_height))
{
	const std::size_t pixels = static_cast<std::size_t>(maxWidth_) * static_cast<std::size_t>(maxHeight_);
	ink_.reserve(pixels);
	core_.reserve(pixels);
	coreLetters_.resize(pixels);
}

void LetterCounter::place(int x0, int x1, int from, int to, Letters &letters)
{
	const int centre2 = x0 + x1; /* twice the centre column */
	if (centre2 >= 2 * from && centre2 < 2 * to)
		++letters.inside;
	else if (x1 >= from && x0 < to)
		++letters.straddling;
}

LetterCounter::Letters LetterCounter::count(const Ink &ink, const Ink *core, int from, int to, int top, int bottom)
{
	Letters letters;
	const auto fits = [&](const Ink &image) {
		return image.pixels != nullptr && image.width > 0 && image.height > 0 && image.width <= maxWidth_ && image.height <= maxHeight_;
	};
	if (!fits(ink) || (core && (!fits(*core) || core->width != ink.width || core->height != ink.height)))
		return letters;
	ink_.label(ink);
	std::fill_n(coreLetters_.begin(), ink_.count, 0);
	if (core) {
		core_.label(*core);
		/* Each spanning piece of the core as a letter of the ink's piece that holds it (the core's ink is the ink's). */
		for (std::int32_t label = 0; label < core_.count; ++label) {
			const std::size_t at = static_cast<std::size_t>(label);
			const std::int32_t holder = ink_.labels[static_cast<std::size_t>(core_.first[at])];
			if (core_.parent[at] != label || !core_.spans(label, top, bottom) || holder < 0)
				continue;
			++coreLetters_[static_cast<std::size_t>(ink_.find(holder))];
			place(core_.minX[at], core_.maxX[at], from, to, letters);
		}
	}
	/* The ink's spanning pieces with no spanning core: one letter each. */
	for (std::int32_t label = 0; label < ink_.count; ++label) {
		const std::size_t at = static_cast<std::size_t>(label);
		if (ink_.parent[at] == label && ink_.spans(label, top, bottom) && coreLetters_[at] == 0)
			place(ink_.minX[at], ink_.maxX[at], from, to, letters);
	}
	return letters;
}

} /* namespace wayword::textspot */
