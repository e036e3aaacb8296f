#include "wayword/textspot/model_bank.h"

#include <algorithm>
#include <cassert>
#include <cstdint>
#include <cstring>

namespace wayword::textspot {
namespace {

/* Four floats in one vector register. */
typedef float Lanes __attribute__((vector_size(16)));

Lanes load(const float *p)
{
	Lanes v;
	std::memcpy(&v, p, sizeof v);
	return v;
}

Lanes max(Lanes a, Lanes b)
{
	return a > b ? a : b;
}

} /* namespace */

void ModelBank::add(std::span<const float> model)
{
	assert(model.size() == dims_);
	rows_.insert(rows_.end(), model.begin(), model.end());
}

void ModelBank::clear()
{
	rows_.clear();
	columns_.clear();
	nonZero_.clear();
	packedModels_ = 0;
}

void ModelBank::pack()
{
	const std::size_t n = size(), blocks = (n + kBlock - 1) / kBlock;
	/* Block b, feature i, model k of the block at ((b * dims + i) * kBlock + k); models past the last are zeros. */
	columns_.assign(blocks * dims_ * kBlock, 0.0f);
	for (std::size_t m = 0; m < n; ++m)
		for (std::size_t i = 0; i < dims_; ++i)
			columns_[((m / kBlock) * dims_ + i) * kBlock + m % kBlock] = rows_[m * dims_ + i];
	nonZero_.resize(dims_);
	packedModels_ = n;
}

float ModelBank::best(const float *query)
{
	assert(!stale());
	if (packedModels_ == 0) /* nothing to score (nor a query list: a bank never packed has none) */
		return 0.0f;
	/* The query's non-zero features, once: the blocks then run without a branch on each. */
	std::size_t count = 0;
	for (std::size_t i = 0; i < dims_; ++i)
		if (query[i] != 0.0f)
			nonZero_[count++] = {static_cast<std::uint32_t>(i), query[i]};
	float best = 0.0f;
	const std::size_t blocks = (packedModels_ + kBlock - 1) / kBlock;
	for (std::size_t b = 0; b < blocks; ++b) {
		/* A block's 16 running sums in four vector registers (GCC and Clang vectors: SSE on x86-64, NEON on aarch64), reduced once at its end. */
		Lanes s0{}, s1{}, s2{}, s3{};
		const float *block = columns_.data() + b * dims_ * kBlock;
		for (std::size_t k = 0; k < count; ++k) {
			const float q = nonZero_[k].value;
			const float *models = block + static_cast<std::size_t>(nonZero_[k].feature) * kBlock;
			s0 += q * load(models);
			s1 += q * load(models + 4);
			s2 += q * load(models + 8);
			s3 += q * load(models + 12);
		}
		const Lanes top = max(max(s0, s1), max(s2, s3));
		for (int lane = 0; lane < 4; ++lane)
			best = std::max(best, top[lane]);
	}
	return best;
}

} /* namespace wayword::textspot */
