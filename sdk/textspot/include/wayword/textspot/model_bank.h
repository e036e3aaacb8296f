#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace wayword::textspot {

/*
 * ModelBank: one word's unit-length descriptors, and the best dot product of a crop's
 * descriptor with any of them: the decoder's nearest-model search.
 *
 * Models live in blocks of 16 laid out feature by feature (one feature of a block's
 * models is one cache line); those added since the last pack() wait model by model
 * until it. best() lists the query's non-zero features once, then runs each block over
 * them with its 16 running sums in registers. A junction descriptor is about two-thirds
 * zeros (most of a letter cell's 48 junction classes are empty), so a third of the
 * multiplies of one dot product a model are left, and the inner loop runs along models:
 * it vectorises without reassociating a sum.
 *
 * Memory: add() appends to the waiting models and packs them once 64 wait (allocates:
 * a learning path); pack() moves them into the blocks, grown to the size needed, and
 * frees them (allocates, once after models change); best() allocates nothing. Thread contract: thread-bound (best() writes the query's list).
 * Ownership: owns its floats; best() borrows the query.
 */
class ModelBank
{
public:
	explicit ModelBank(std::size_t dims = 0) : dims_(dims) {}

	std::size_t dims() const { return dims_; }
	std::size_t size() const { return packed_ + (dims_ ? waiting_.size() / dims_ : 0); }
	bool empty() const { return size() == 0; }
	/* Model m (dims() values) into `out`. */
	void model(std::size_t m, std::span<float> out) const;
	/* Adds every model into `sum` (dims() values): the word's mean, unnormalised. */
	void addTo(std::span<float> sum) const;

	/* Appends a model of dims() values (unit length, as the decoder normalises them); best() needs pack() after it (stale()). */
	void add(std::span<const float> model);
	void clear();
	/* Whether models were added since the last pack(). */
	bool stale() const { return !waiting_.empty(); }
	/* Moves the models added since the last pack() into the blocks for best(). */
	void pack();
	/*
	 * Keeps `keep` models, the first `pinned` of them and those that best stand in for
	 * all the others, and packs them; returns how many went. "Best" is the greedy
	 * facility-location choice: each next model kept is the one that most raises the
	 * sum, over all the models the bank held, of each one's dot product with its
	 * nearest kept model. A word's views from several walks repeat one another (the
	 * same plate, a frame apart): eight walks' 5598 models condensed to 3092 read as
	 * many words, and best() costs about half.
	 * Kept models keep their order. Allocates (an n x n table of dot products) and
	 * takes n x n x dims() + keep x n x n operations: a learning and start-up path.
	 */
	std::size_t condense(std::size_t keep, std::size_t pinned = 0);
	/*
	 * The largest dot product of `query` (dims() values) with a model, or 0 where none
	 * is positive (an empty bank; junction counts are never negative). The bank must be
	 * packed (not stale()).
	 */
	float best(const float *query);

private:
	static constexpr std::size_t kBlock = 16;
	static constexpr std::size_t kPackEvery = 64; /* models waiting at most: add() packs them then */
	/* Where feature i of model m lies in blocks_: a model's place does not move as models are added. */
	std::size_t at(std::size_t m, std::size_t i) const { return ((m / kBlock) * dims_ + i) * kBlock + m % kBlock; }

	std::size_t dims_ = 0;
	std::vector<float> blocks_;  /* packed_ models, in blocks of kBlock; the last block's models past packed_ are zeros */
	std::size_t packed_ = 0;
	std::vector<float> waiting_; /* models added since the last pack(), model by model */
	struct Feature {
		std::uint32_t feature;
		float value;
	};
	std::vector<Feature> nonZero_; /* dims_: best()'s query, its non-zero features */
};

} /* namespace wayword::textspot */
