// bench_model_bank: the junction decoder's nearest-model search, the best dot product of
// a crop's descriptor with each of a word's models, as ModelBank does it (feature by
// feature over the query's non-zero values) against its peer, one dot product a model
// over models kept one vector each (the decoder's layout until 2026-12-18).
// Descriptors are five letters (270 values), non-negative, 34 % of them non-zero and of
// unit length, as the learned models in build/models are.
// Usage: bench_model_bank [Google Benchmark flags]

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "sparse_descriptor.h"
#include "wayword/textspot/model_bank.h"

namespace {

constexpr std::size_t kDims = 5 * 54;
constexpr float kNonZero = 0.34f;

/* The peer: the decoder's dot product before the bank (four partial sums, so that the loop vectorises without -ffast-math). */
float dot(const float *a, const float *b, std::size_t n)
{
	float s0 = 0.0f, s1 = 0.0f, s2 = 0.0f, s3 = 0.0f;
	std::size_t i = 0;
	for (; i + 4 <= n; i += 4) {
		s0 += a[i] * b[i];
		s1 += a[i + 1] * b[i + 1];
		s2 += a[i + 2] * b[i + 2];
		s3 += a[i + 3] * b[i + 3];
	}
	for (; i < n; ++i)
		s0 += a[i] * b[i];
	return (s0 + s1) + (s2 + s3);
}

void modelBank(benchmark::State &state)
{
	std::mt19937 random(1);
	wayword::textspot::ModelBank bank(kDims);
	for (int m = 0; m < state.range(0); ++m)
		bank.add(wayword::test::sparseUnitDescriptor(random, kDims, kNonZero));
	bank.pack();
	std::vector<std::vector<float>> queries;
	for (int q = 0; q < 64; ++q)
		queries.push_back(wayword::test::sparseUnitDescriptor(random, kDims, kNonZero));
	std::size_t q = 0;
	for (auto _ : state) {
		benchmark::DoNotOptimize(bank.best(queries[q].data()));
		q = (q + 1) % queries.size();
	}
	state.SetItemsProcessed(state.iterations() * state.range(0));
}

void dotPerModel(benchmark::State &state)
{
	std::mt19937 random(1);
	std::vector<std::vector<float>> models;
	for (int m = 0; m < state.range(0); ++m)
		models.push_back(wayword::test::sparseUnitDescriptor(random, kDims, kNonZero));
	std::vector<std::vector<float>> queries;
	for (int q = 0; q < 64; ++q)
		queries.push_back(wayword::test::sparseUnitDescriptor(random, kDims, kNonZero));
	std::size_t q = 0;
	for (auto _ : state) {
		float best = 0.0f;
		for (const auto &model : models)
			best = std::max(best, dot(queries[q].data(), model.data(), kDims));
		benchmark::DoNotOptimize(best);
		q = (q + 1) % queries.size();
	}
	state.SetItemsProcessed(state.iterations() * state.range(0));
}

} /* namespace */

/* 25 to 28 models a word come from one training walk, 200 to 256 from eight. */
BENCHMARK(modelBank)->Arg(28)->Arg(256)->Arg(1024);
BENCHMARK(dotPerModel)->Arg(28)->Arg(256)->Arg(1024);
BENCHMARK_MAIN();
