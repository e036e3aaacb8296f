#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace wayword::textspot {

/*
 * LetterCounter: counts the letters of a placed word as the connected pieces of ink
 * (8-connected) that span the middle of the text line, by where they lie against the
 * placement. A capital letter is one piece of ink; a word of n letters shows at most n
 * such pieces, fewer where blur or serifs join neighbours. A placement with more is
 * another, longer word squeezed into the word's width: YEARS read over the six letters
 * of STAIRS, ARE over CARE. A piece the placement cuts, centred outside it, is a
 * letter of the same word (the L of LAGO, a thin stem beside AGO that the ink-column
 * test of the search misses). Joined letters only lower the count, so a caller refuses
 * on too many pieces, never on too few.
 *
 * Blurred bold serifs join neighbours at Otsu's level; at a stricter level (the
 * strokes' cores) they part, but thin strokes fall apart too (a serif A's hairline
 * leg). Given both, each piece of the ink counts as the pieces of its core that span
 * the line, and as one where none does.
 *
 * Thread contract: thread-bound (its label buffers are reused). Ownership: owns buffers
 * sized at construction for the largest image it will see; count() allocates nothing.
 */
class LetterCounter
{
public:
	LetterCounter(int max_width, int max_height);

	struct Letters {
		int inside = 0;     /* letters centred in [from, to) */
		int straddling = 0; /* letters centred outside it that reach into it */
	};
	/* An 8-bit image, non-zero for ink: width x height, rows `stride` bytes apart. */
	struct Ink {
		const std::uint8_t *pixels = nullptr;
		int width = 0, height = 0, stride = 0;
	};
	/*
	 * Letters of `ink` that reach from row `top` or above to row `bottom` or below, by
	 * where they lie against the columns [from, to). `core`, when given, is the same
	 * image at a stricter level (its ink a subset of `ink`'s, the same size). Images
	 * larger than the constructor's size count 0.
	 */
	Letters count(const Ink &ink, const Ink *core, int from, int to, int top, int bottom);

private:
	/* Connected pieces of one image: provisional labels per pixel, a union-find over them, each root's extent. */
	struct Pieces {
		std::vector<std::int32_t> labels, parent, minX, maxX, minY, maxY;
		std::vector<std::int32_t> first; /* per provisional label: the pixel (y * width + x) it was made at */
		std::int32_t count = 0; /* provisional labels used */
		void reserve(std::size_t pixels);
		std::int32_t find(std::int32_t label);
		void join(std::int32_t a, std::int32_t b);
		/* Labels the image; afterwards each root holds its piece's extent. */
		void label(const Ink &ink);
		bool spans(std::int32_t root, int top, int bottom) const
		{
			return minY[static_cast<std::size_t>(root)] <= top && maxY[static_cast<std::size_t>(root)] >= bottom;
		}
	};
	/* Adds a letter over columns [x0, x1] to `letters`. */
	static void place(int x0, int x1, int from, int to, Letters &letters);

	int maxWidth_, maxHeight_;
	Pieces ink_, core_;
	std::vector<std::int32_t> coreLetters_; /* per root of ink_: its core's pieces that span the line */
};

} /* namespace wayword::textspot */
