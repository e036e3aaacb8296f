#include "wayword/textspot/verifier_training.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace wayword::textspot {

namespace {

constexpr std::size_t kDims = PlacementVerifier::kFeatures;

} /* namespace */

VerifierTrainer::VerifierTrainer(std::size_t words, const VerifierFit &fit) : fit_(fit), examples_(2 * words), sampler_(fit.seed) {}

void VerifierTrainer::add(int word, std::span<const float> features, bool positive)
{
	if (word < 0 || static_cast<std::size_t>(word) * 2 >= examples_.size() || features.size() != kDims || fit_.max_examples < 1)
		return;
	Examples &e = examples(word, positive);
	++e.seen;
	std::size_t slot = e.kept;
	if (e.kept >= static_cast<std::size_t>(fit_.max_examples)) {
		/* Reservoir sampling: each of the seen examples is kept with the same chance. */
		slot = std::uniform_int_distribution<std::size_t>(0, e.seen - 1)(sampler_);
		if (slot >= e.kept)
			return;
	} else {
		e.features.resize((e.kept + 1) * kDims);
		++e.kept;
	}
	std::uint8_t *out = &e.features[slot * kDims];
	for (std::size_t i = 0; i < kDims; ++i)
		out[i] = static_cast<std::uint8_t>(std::lround(std::clamp(features[i], 0.0f, 1.0f) * 255.0f));
}

std::size_t VerifierTrainer::kept(int word, bool positive) const
{
	return examples(word, positive).kept;
}

std::size_t VerifierTrainer::seen(int word, bool positive) const
{
	return examples(word, positive).seen;
}

std::size_t VerifierTrainer::fit(PlacementVerifier &verifier) const
{
	std::size_t fitted = 0;
	const std::size_t words = std::min(examples_.size() / 2, verifier.words());
	for (std::size_t w = 0; w < words; ++w) {
		const int word = static_cast<int>(w);
		const std::size_t least = static_cast<std::size_t>(std::max(1, fit_.min_examples));
		if (kept(word, true) < least || kept(word, false) < least)
			continue;
		std::vector<float> weights;
		float bias = 0.0f;
		fitWord(word, weights, bias);
		fitted += verifier.setModel(word, bias, weights).isOk();
	}
	return fitted;
}

void VerifierTrainer::fitWord(int word, std::vector<float> &weights, float &bias) const
{
	const Examples &negatives = examples(word, false), &positives = examples(word, true);
	/* Each class weighs half the loss, however many examples it has. */
	const std::size_t total = negatives.kept + positives.kept;
	const float classWeight[2] = {0.5f * static_cast<float>(total) / static_cast<float>(negatives.kept),
				      0.5f * static_cast<float>(total) / static_cast<float>(positives.kept)};
	std::vector<std::size_t> order(total);
	std::iota(order.begin(), order.end(), std::size_t{0});
	std::mt19937 shuffle(fit_.seed + static_cast<std::uint32_t>(word));
	weights.assign(kDims, 0.0f);
	bias = 0.0f;
	std::vector<float> gradient(kDims), m(kDims, 0.0f), v(kDims, 0.0f), x(kDims);
	float mb = 0.0f, vb = 0.0f;
	constexpr float kBeta1 = 0.9f, kBeta2 = 0.999f, kEpsilon = 1e-8f;
	float beta1t = 1.0f, beta2t = 1.0f;
	const std::size_t batch = static_cast<std::size_t>(std::max(1, fit_.batch));
	for (int epoch = 0; epoch < fit_.epochs; ++epoch) {
		std::shuffle(order.begin(), order.end(), shuffle);
		for (std::size_t start = 0; start < total; start += batch) {
			const std::size_t end = std::min(total, start + batch);
			std::fill(gradient.begin(), gradient.end(), 0.0f);
			float gradientBias = 0.0f;
			for (std::size_t k = start; k < end; ++k) {
				const bool positive = order[k] >= negatives.kept;
				const std::size_t index = positive ? order[k] - negatives.kept : order[k];
				const std::uint8_t *q = &(positive ? positives : negatives).features[index * kDims];
				float z = bias;
				for (std::size_t i = 0; i < kDims; ++i) {
					x[i] = static_cast<float>(q[i]) * (1.0f / 255.0f);
					z += weights[i] * x[i];
				}
				/* d(log-loss)/dz = p - y, weighted by the class. */
				const float p = 1.0f / (1.0f + std::exp(-z));
				const float error = (p - (positive ? 1.0f : 0.0f)) * classWeight[positive ? 1 : 0];
				for (std::size_t i = 0; i < kDims; ++i)
					gradient[i] += error * x[i];
				gradientBias += error;
			}
			const float n = static_cast<float>(end - start);
			beta1t *= kBeta1, beta2t *= kBeta2;
			const float step = fit_.learning_rate * std::sqrt(1.0f - beta2t) / (1.0f - beta1t);
			for (std::size_t i = 0; i < kDims; ++i) {
				const float g = gradient[i] / n + fit_.l2 * weights[i];
				m[i] = kBeta1 * m[i] + (1.0f - kBeta1) * g;
				v[i] = kBeta2 * v[i] + (1.0f - kBeta2) * g * g;
				weights[i] -= step * m[i] / (std::sqrt(v[i]) + kEpsilon);
			}
			const float gb = gradientBias / n;
			mb = kBeta1 * mb + (1.0f - kBeta1) * gb;
			vb = kBeta2 * vb + (1.0f - kBeta2) * gb * gb;
			bias -= step * mb / (std::sqrt(vb) + kEpsilon);
		}
	}
}

} /* namespace wayword::textspot */
