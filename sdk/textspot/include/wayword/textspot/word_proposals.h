#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "wayword/core/status.h"
#include "wayword/textspot/junction_detector.h"

namespace wayword::textspot {

/* An axis-aligned word window in level-0 pixels, proposed for one lexicon word. */
struct Proposal {
	float x = 0.0f, y = 0.0f, width = 0.0f, height = 0.0f;
	int word = -1;     /* index into the lexicon */
	float score = 0.0f;
};

/* Intersection over union of two windows. */
float windowOverlap(const Proposal &a, const Proposal &b);

/*
 * Greedy non-maximum suppression: the candidates are sorted best score first (in
 * place) and each is kept unless it overlaps one already kept by more than
 * max_overlap, until `kept` is full. Returns how many were kept; `overflow` counts the
 * survivors that found no room.
 */
std::size_t suppressNonMaxima(std::span<Proposal> candidates, float max_overlap, std::span<Proposal> kept, std::size_t &overflow);

struct ProposalConfig {
	int min_height = 24, max_height = 120, height_step = 12; /* the paper's window heights */
	float stride_fraction = 1.0f / 3.0f;                      /* the paper's stride: a third of the height */
	int text_height_per_level = 30;  /* junctions of pyramid level l suit windows of about 30 * 2^l px */
	int cell = 4;                    /* integral-image cell in pixels */
	float min_junctions_per_char = 1.5f;  /* C1 */
	float min_oriented_per_char = 0.5f;   /* C2: Top-Down in the top third and Bot-Up in the bottom third */
	float min_character_fraction = 0.7f;  /* C3: share of character cells with a Top-Down or Bot-Up junction */
	float max_outside_ratio = 0.6f;       /* junctions in a half-height ring around it, per junction inside */
	float nms_overlap = 0.5f;
	int max_candidates = 20000;
	int max_proposals = 60;
	bool skip_sparse = true; /* speed only: step over windows that cannot reach C1's count (the same windows pass, tested) */
};

struct ProposalStats {
	std::uint64_t windows = 0;       /* windows examined */
	std::uint64_t passed_count = 0;  /* after C1 */
	std::uint64_t passed_oriented = 0; /* after C2 */
	std::uint64_t candidates = 0;    /* after C3 and the ring test */
	std::uint64_t dropped_candidates = 0; /* over max_candidates: counted */
	std::uint64_t proposals = 0;
};

/*
 * WordProposer: Algorithm 1 of the first paper. For every lexicon word, windows of
 * that word's aspect ratio at heights 24, 36, ..., 120 px and a stride of a third of
 * the height are tested against the junctions of the pyramid level that suits their
 * height, through integral images of all, Top-Down and Bot-Up junctions, cheapest
 * test first: enough junctions (C1), enough Top-Down junctions in the top third and
 * Bot-Up in the bottom third (C2), enough character cells with either (C3), and few
 * junctions just outside the window (so that it frames a word, not part of one).
 * Words whose windows have the same shape at a height share one test (a proposal
 * names the first such word; the decoder reads it against the whole lexicon). The
 * width is also tried foreshortened, down to 0.3 of nominal, for signs seen at an
 * angle. Greedy non-maximum suppression then keeps a short list.
 *
 * Memory: integral images, candidate and proposal lists are sized in the constructor;
 * propose() allocates nothing. Thread contract: thread-bound. Ownership: owns its
 * buffers; proposals() is valid until the next propose().
 */
class WordProposer
{
public:
	WordProposer(const ProposalConfig &config, const std::vector<std::string> &lexicon, int max_width, int max_height,
		     int levels);

	void propose(std::span<const Junction> junctions, int width, int height);

	std::span<const Proposal> proposals() const { return {proposals_.data(), proposalCount_}; }
	const ProposalStats &lastStats() const { return stats_; }
	const std::vector<std::string> &lexicon() const { return lexicon_; }
	/* Nominal width / height of a word in capital letters (a per-letter table). */
	static float aspectOf(const std::string &word);

private:
	ProposalConfig config_;
	std::vector<std::string> lexicon_;
	std::vector<float> aspect_;
	std::vector<int> characters_;
	std::vector<int> cellEdges_; /* the current shape's character cell edges (longest word + 1) */
	int levels_ = 1;
	int gridWidth_ = 0, gridHeight_ = 0; /* cells + 1 (integral images have a zero row and column) */
	int usedGridWidth_ = 0, usedGridHeight_ = 0;
	std::vector<std::int32_t> integral_; /* levels x 3 channels x gridHeight x gridWidth */
	/* Per band of rows (one window height, one y0): each column's junction count above it, so a window's is two reads. */
	std::vector<std::int32_t> bands_; /* gridHeight x gridWidth */
	std::vector<std::int32_t> rises_; /* per band and column: the next column where its count grows, to skip empty stretches */
	struct Shape {
		int width, characters, word;
	};
	std::vector<Shape> shapes_;
	std::vector<Proposal> candidates_, proposals_;
	std::size_t candidateCount_ = 0, proposalCount_ = 0;
	ProposalStats stats_;
};

} /* namespace wayword::textspot */
