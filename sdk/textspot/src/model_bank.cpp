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

void ModelBank::model(std::size_t m, std::span<float> out) const
{
	assert(m < size() && out.size() >= dims_);
	if (m >= packed_) {
		std::copy_n(waiting_.begin() + static_cast<std::ptrdiff_t>((m - packed_) * dims_), dims_, out.begin());
		return;
	}
	for (std::size_t i = 0; i < dims_; ++i)
		out[i] = blocks_[at(m, i)];
}

void ModelBank::addTo(std::span<float> sum) const
{
	assert(sum.size() >= dims_);
	for (std::size_t m = 0; m < packed_; ++m)
		for (std::size_t i = 0; i < dims_; ++i)
			sum[i] += blocks_[at(m, i)];
	for (std::size_t k = 0; k < waiting_.size(); ++k)
		sum[k % dims_] += waiting_[k];
}

void ModelBank::add(std::span<const float> model)
{
	assert(model.size() == dims_);
	waiting_.insert(waiting_.end(), model.begin(), model.end());
	/* Packed as they come, a few at a time: a models file is never held twice over (learned and blocked). */
	if (waiting_.size() >= kPackEvery * dims_)
		pack();
}

void ModelBank::clear()
{
	blocks_.clear();
	waiting_.clear();
	nonZero_.clear();
	packed_ = 0;
}

void ModelBank::pack()
{
	const std::size_t n = size(), blocks = (n + kBlock - 1) / kBlock;
	/* New blocks start as zeros; the models already packed keep their places. Grown to the size needed, no more. */
	const std::size_t needed = blocks * dims_ * kBlock;
	if (blocks_.capacity() < needed) {
		std::vector<float> grown;
		grown.reserve(needed);
		grown.assign(blocks_.begin(), blocks_.end());
		blocks_.swap(grown);
	}
	blocks_.resize(needed, 0.0f);
	for (std::size_t m = packed_; m < n; ++m)
		for (std::size_t i = 0; i < dims_; ++i)
			blocks_[at(m, i)] = waiting_[(m - packed_) * dims_ + i];
	packed_ = n;
	std::vector<float>().swap(waiting_); /* each model is kept once */
	nonZero_.resize(dims_);
}

std::size_t ModelBank::condense(std::size_t keep, std::size_t pinned)
{
	if (stale())
		pack();
	const std::size_t n = packed_;
	if (n <= keep)
		return 0;
	pinned = std::min(pinned, n);
	keep = std::max(keep, pinned);
	/* The models row by row, then each pair's dot product (negative ones count as none: no model stands in for its opposite). */
	std::vector<float> rows(n * dims_);
	for (std::size_t m = 0; m < n; ++m)
		model(m, std::span<float>(rows.data() + m * dims_, dims_));
	std::vector<float> similar(n * n);
	for (std::size_t a = 0; a < n; ++a)
		for (std::size_t b = a; b < n; ++b) {
			const float *x = rows.data() + a * dims_, *y = rows.data() + b * dims_;
			float dot = 0.0f;
			for (std::size_t i = 0; i < dims_; ++i)
				dot += x[i] * y[i];
			similar[a * n + b] = similar[b * n + a] = std::max(0.0f, dot);
		}
	/* cover[i]: model i's dot product with the nearest model kept so far. */
	std::vector<float> cover(n, 0.0f);
	std::vector<char> kept(n, 0);
	const auto take = [&](std::size_t m) {
		kept[m] = 1;
		for (std::size_t i = 0; i < n; ++i)
			cover[i] = std::max(cover[i], similar[i * n + m]);
	};
	for (std::size_t m = 0; m < pinned; ++m)
		take(m);
	for (std::size_t k = pinned; k < keep; ++k) {
		std::size_t chosen = n;
		double most = -1.0;
		for (std::size_t m = 0; m < n; ++m) {
			if (kept[m])
				continue;
			double gain = 0.0;
			for (std::size_t i = 0; i < n; ++i)
				gain += static_cast<double>(std::max(0.0f, similar[i * n + m] - cover[i]));
			if (gain > most) /* ties go to the earlier model */
				most = gain, chosen = m;
		}
		take(chosen);
	}
	/* Rebuilt from the rows kept, in blocks of the size they need now. */
	std::vector<float>().swap(blocks_);
	packed_ = 0;
	for (std::size_t m = 0; m < n; ++m)
		if (kept[m])
			waiting_.insert(waiting_.end(), rows.begin() + static_cast<std::ptrdiff_t>(m * dims_), rows.begin() + static_cast<std::ptrdiff_t>((m + 1) * dims_));
	pack();
	return n - keep;
}

float ModelBank::best(const float *query)
{
	assert(!stale());
	if (packed_ == 0) /* nothing to score (nor a query list: a bank never packed has none) */
		return 0.0f;
	/* The query's non-zero features, once: the blocks then run without a branch on each. */
	std::size_t count = 0;
	for (std::size_t i = 0; i < dims_; ++i)
		if (query[i] != 0.0f)
			nonZero_[count++] = {static_cast<std::uint32_t>(i), query[i]};
	float best = 0.0f;
	const std::size_t blocks = (packed_ + kBlock - 1) / kBlock;
	for (std::size_t b = 0; b < blocks; ++b) {
		/* A block's 16 running sums in four vector registers (GCC and Clang vectors: SSE on x86-64, NEON on aarch64), reduced once at its end. */
		Lanes s0{}, s1{}, s2{}, s3{};
		const float *block = blocks_.data() + b * dims_ * kBlock;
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
