#pragma once

#include <cstdint>
#include <span>

namespace wayword::textspot {

/*
 * Solid columns: in a binarised word crop, the columns that are one level over (nearly)
 * their whole height, in runs wider than any letter is solid: a wall or door beside a
 * sign's plate, a plate's margin, the gap before the next word. Text is the minority
 * level of a crop, but a wall at the letters' level can outweigh the plate (the light
 * wall left of a dark FATHERS plate made light the majority: the plate became the
 * "ink" and nothing read). The level outside such runs says which is the text.
 *
 * Thread contract: stateless functions; each call touches only what it is given.
 * Ownership: the caller owns the image and the per-column counts (one int a column),
 * so nothing is allocated here.
 */
struct SolidColumnRules {
	float fill = 0.9f;    /* a column at one level over at least this share of its rows */
	float min_run = 0.8f; /* runs at least this many crop heights wide (a bold I's stem is about 0.15; no letter is solid this wide) */
};

/* An 8-bit binary image (0 or non-zero), width x height, rows `stride` bytes apart. */
struct BinaryView {
	const std::uint8_t *pixels = nullptr;
	int width = 0, height = 0, stride = 0;
};

/* Per column: the pixels that are non-zero, into `counts` (at least width entries). */
void countSetPerColumn(const BinaryView &image, std::span<std::int32_t> counts);

/*
 * Whether non-zero is the text's level, given countSetPerColumn's counts: the minority
 * level, over the whole image and over the columns outside solid runs of either level
 * alike. Where the two disagree, either a wall at the letters' level outweighs the
 * plate (the columns outside are right) or tight, blurred text fills its columns (the
 * whole is right: the runs left out were its margins); the background is then the
 * level that pads the text above and below, in the border rows of the columns outside.
 */
bool setIsInk(const BinaryView &image, std::span<const std::int32_t> counts, const SolidColumnRules &rules);

} /* namespace wayword::textspot */
