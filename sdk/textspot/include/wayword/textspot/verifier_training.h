#pragma once

#include <cstddef>
#include <cstdint>
#include <random>
#include <span>
#include <vector>

#include "wayword/textspot/placement_verifier.h"

namespace wayword::textspot {

/* How VerifierTrainer keeps examples and fits each word's logistic regression. */
struct VerifierFit {
	/* Examples kept a word and class at most, a uniform sample of those given (reservoir sampling): a walk repeats its views. */
	int max_examples = 3000;
	/* A word is fitted only with at least this many examples of both classes. */
	int min_examples = 20;
	int epochs = 10;
	float l2 = 1e-3f;           /* weight decay a step */
	float learning_rate = 0.01f; /* Adam's step */
	int batch = 32;
	std::uint32_t seed = 1; /* sampling and the order of the examples: a trainer's output repeats */
};

/*
 * VerifierTrainer: gathers labelled placements (PlacementVerifier::features()) of each
 * word and fits the word's logistic regression on them: mini-batch Adam on the
 * log-loss, the classes weighted to count equally (a walk holds far more false
 * placements of a word than true ones), with weight decay. The features are held as 8
 * bits each (they lie in [0, 1]): at most 2 x max_examples x 1620 bytes a word, 9.7 MB
 * at the default cap, however many walks are read.
 *
 * Memory: grows with add() up to the caps; a training tool, not a hot path.
 * Thread contract: thread-bound. Ownership: owns its examples; fit() writes the
 * models into the verifier it is given.
 */
class VerifierTrainer
{
public:
	explicit VerifierTrainer(std::size_t words, const VerifierFit &fit = {});

	/* One placement of `word`, its features PlacementVerifier::kFeatures long; `positive`: the word is there. */
	void add(int word, std::span<const float> features, bool positive);
	/* Examples kept of a word's class, and those given. */
	std::size_t kept(int word, bool positive) const;
	std::size_t seen(int word, bool positive) const;
	/* Fits every word with enough examples into `verifier` (others keep what it holds); returns how many were fitted. */
	std::size_t fit(PlacementVerifier &verifier) const;

private:
	struct Examples {
		std::vector<std::uint8_t> features; /* kept x kFeatures */
		std::size_t kept = 0, seen = 0;
	};
	Examples &examples(int word, bool positive) { return examples_[static_cast<std::size_t>(word) * 2 + (positive ? 1 : 0)]; }
	const Examples &examples(int word, bool positive) const { return examples_[static_cast<std::size_t>(word) * 2 + (positive ? 1 : 0)]; }
	void fitWord(int word, std::vector<float> &weights, float &bias) const;

	VerifierFit fit_;
	std::vector<Examples> examples_; /* per word: false, then true */
	std::mt19937 sampler_;
};

} /* namespace wayword::textspot */
