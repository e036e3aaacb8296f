#pragma once

#include <cstdint>
#include <vector>

namespace wayword::textspot {

/*
 * LetterCounter: counts the letters of a placed word as the connected pieces of ink
 * (8-connected) that span the middle of the text line and are centred inside the
 * placement. A capital letter is one piece of ink; a word of n letters shows at most
 * n such pieces, fewer where blur or serifs join neighbours. A placement with more is
 * another, longer word squeezed into the word's width: YEARS read over the six
 * letters of STAIRS, ARE over CARE. A piece the placement cuts, centred outside it, is
 * a letter of the same word (the L of LAGO, a thin stem beside AGO that the ink-column
 * test of the search misses). Joined
 * letters only lower the count, so the test refuses on too many pieces, never on too
 * few.
 *
 * Thread contract: thread-bound (its label buffers are reused). Ownership: owns buffers
 * sized at construction for the largest image it will see; count() allocates nothing.
 */
class LetterCounter
{
public:
	LetterCounter(int max_width, int max_height);

	struct Letters {
		int inside = 0; /* pieces centred in [from, to) */
		int straddling = 0; /* pieces centred outside it that reach into it */
	};
	/*
	 * Pieces of ink in `ink` (non-zero is ink; width x height, rows `stride` bytes apart)
	 * that reach from row `top` or above to row `bottom` or below, by where they lie
	 * against the columns [from, to). Images larger than the constructor's size count 0.
	 */
	Letters count(const std::uint8_t *ink, int width, int height, int stride, int from, int to, int top, int bottom);

private:
	/* The root of a label's set, halving the path as it goes. */
	std::int32_t find(std::int32_t label);
	void join(std::int32_t a, std::int32_t b);

	int maxWidth_, maxHeight_;
	std::vector<std::int32_t> labels_; /* per pixel: its provisional label, -1 for background */
	std::vector<std::int32_t> parent_; /* per provisional label */
	std::vector<std::int32_t> minX_, maxX_, minY_, maxY_; /* per label, merged into the roots */
};

} /* namespace wayword::textspot */
