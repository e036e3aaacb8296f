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
 * Models are kept twice: model by model (as learned, saved and averaged) and, once
 * pack() has run, in blocks of 16 models laid out feature by feature (one feature of
 * a block's models is one cache line). best() lists the query's non-zero features once,
 * then runs each block over them with its 16 running sums in registers. A junction
 * descriptor is about two-thirds zeros (most of a letter cell's 48 junction classes
 * are empty), so a third of the multiplies of one dot product a model are left, and
 * the inner loop runs along models: it vectorises without reassociating a sum.
 *
 * Memory: add() appends (allocates: a learning path); pack() lays the models out and
 * sizes the query's list (allocates, once after models change); best() allocates nothing.
 * Thread contract: thread-bound (best() writes the query's list). Ownership: owns its
 * floats; best() borrows the query.
 */
class ModelBank
{
public:
	explicit ModelBank(std::size_t dims = 0) : dims_(dims) {}

	std::size_t dims() const { return dims_; }
	std::size_t size() const { return dims_ ? rows_.size() / dims_ : 0; }
	bool empty() const { return rows_.empty(); }
	/* Model m, dims() values. */
	std::span<const float> model(std::size_t m) const { return {rows_.data() + m * dims_, dims_}; }

	/* Appends a model of dims() values (unit length, as the decoder normalises them); best() needs pack() after it. */
	void add(std::span<const float> model);
	void clear();
	/* Whether models were added since the last pack(). */
	bool stale() const { return packedModels_ != size(); }
	/* Lays the models out for best(). */
	void pack();
	/*
	 * The largest dot product of `query` (dims() values) with a model, or 0 where none
	 * is positive (an empty bank; junction counts are never negative). The bank must be
	 * packed (not stale()).
	 */
	float best(const float *query);

private:
	std::size_t dims_ = 0;
	std::vector<float> rows_;    /* size() x dims_, model by model */
	/* Models in blocks of kBlock, feature by feature within a block: one feature of a block's models is one cache line. */
	static constexpr std::size_t kBlock = 16;
	std::vector<float> columns_;
	struct Feature {
		std::uint32_t feature;
		float value;
	};
	std::vector<Feature> nonZero_; /* dims_: best()'s query, its non-zero features */
	std::size_t packedModels_ = 0;
};

} /* namespace wayword::textspot */
