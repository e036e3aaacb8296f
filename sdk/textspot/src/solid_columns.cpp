#include "wayword/textspot/solid_columns.h"

#include <algorithm>
#include <cmath>

namespace wayword::textspot {

void countSetPerColumn(const BinaryView &image, std::span<std::int32_t> counts)
{
	std::fill_n(counts.begin(), image.width, 0);
	for (int y = 0; y < image.height; ++y) {
		const std::uint8_t *row = image.pixels + static_cast<std::ptrdiff_t>(y) * image.stride;
		for (int x = 0; x < image.width; ++x)
			counts[static_cast<std::size_t>(x)] += row[x] != 0;
	}
}

bool setIsInk(const BinaryView &image, std::span<const std::int32_t> counts, const SolidColumnRules &rules)
{
	const float full = rules.fill * static_cast<float>(image.height);
	const auto solid = [&](int x) {
		const auto set = static_cast<float>(counts[static_cast<std::size_t>(x)]);
		return set >= full || static_cast<float>(image.height) - set >= full;
	};
	const int minRun = std::max(1, static_cast<int>(std::ceil(rules.min_run * static_cast<float>(image.height))));
	/* The two border rows' bands above and below the text (2 rows at the decoder's 30 px). */
	const int border = std::max(1, image.height / 15);
	long wholeSet = 0, set = 0, total = 0, borderSet = 0, borderTotal = 0;
	const auto outside = [&](int begin, int end) {
		if (end <= begin)
			return;
		for (int x = begin; x < end; ++x)
			set += counts[static_cast<std::size_t>(x)];
		total += static_cast<long>(end - begin) * image.height;
		for (int y = 0; y < image.height; y = y + 1 == border ? std::max(border, image.height - border) : y + 1) {
			const std::uint8_t *row = image.pixels + static_cast<std::ptrdiff_t>(y) * image.stride;
			for (int x = begin; x < end; ++x)
				borderSet += row[x] != 0;
			borderTotal += end - begin;
		}
	};
	int next = 0; /* the first column not yet summed outside a run */
	for (int x = 0; x < image.width;) {
		wholeSet += counts[static_cast<std::size_t>(x)];
		if (!solid(x)) {
			++x;
			continue;
		}
		const int begin = x++;
		for (; x < image.width && solid(x); ++x)
			wholeSet += counts[static_cast<std::size_t>(x)];
		if (x - begin >= minRun) {
			outside(next, begin);
			next = x;
		}
	}
	outside(next, image.width);
	const bool wholeMinority = 2 * wholeSet < static_cast<long>(image.width) * image.height;
	if (total == 0 || (2 * set < total) == wholeMinority)
		return wholeMinority;
	return 2 * borderSet < borderTotal;
}

} /* namespace wayword::textspot */
