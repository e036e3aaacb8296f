// bench_verifier: the cost of the junction decoder's second opinion on a near miss
// (PlacementVerifier: the placed columns of a 30 px crop resampled to 24 x 96, their
// gradient-orientation histograms, a word's logit), against its peer, OpenCV's
// HOGDescriptor::compute with the same cells, blocks and bins on the same crop resized
// by cv::resize (which allocates on every call; the verifier does not).
// Usage: bench_verifier [Google Benchmark flags]

#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

#include "wayword/textspot/placement_verifier.h"

namespace {

using wayword::textspot::PlacementVerifier;

/* A rectified crop as the decoder reads it: 30 px tall, a word's width, noisy strokes. */
cv::Mat crop()
{
	cv::Mat gray(30, 200, CV_8UC1, cv::Scalar(200));
	for (int x = 10; x < 190; x += 17)
		cv::rectangle(gray, cv::Rect(x, 6, 4, 18), cv::Scalar(40), cv::FILLED);
	cv::Mat noise(gray.size(), CV_8UC1);
	cv::randn(noise, 0, 8);
	cv::add(gray, noise, gray);
	return gray;
}

void verifierDescribe(benchmark::State &state)
{
	const cv::Mat gray = crop();
	PlacementVerifier verifier(1, 1080, 4096);
	for (auto _ : state) {
		benchmark::DoNotOptimize(verifier.describe(gray, 0.05f, 0.95f));
		benchmark::DoNotOptimize(verifier.features().data());
	}
}

void verifierLogit(benchmark::State &state)
{
	const cv::Mat gray = crop();
	PlacementVerifier verifier(1, 1080, 4096);
	std::vector<float> weights(PlacementVerifier::kFeatures);
	std::mt19937 random(1);
	std::normal_distribution<float> normal;
	for (float &w : weights)
		w = normal(random);
	(void)verifier.setModel(0, 0.5f, weights);
	(void)verifier.describe(gray, 0.05f, 0.95f);
	for (auto _ : state)
		benchmark::DoNotOptimize(verifier.logit(0));
}

/* The peer: cv::resize to 24 x 96 and cv::HOGDescriptor (6 px cells, 2 x 2-cell blocks a cell apart, 9 unsigned bins). */
void opencvHog(benchmark::State &state)
{
	const cv::Mat gray = crop();
	const cv::HOGDescriptor hog(cv::Size(96, 24), cv::Size(12, 12), cv::Size(6, 6), cv::Size(6, 6), 9);
	std::vector<float> features;
	cv::Mat placed;
	for (auto _ : state) {
		cv::resize(gray(cv::Rect(10, 0, 180, 30)), placed, cv::Size(96, 24), 0, 0, cv::INTER_AREA);
		hog.compute(placed, features);
		benchmark::DoNotOptimize(features.data());
	}
}

} /* namespace */

BENCHMARK(verifierDescribe)->Unit(benchmark::kMicrosecond);
BENCHMARK(verifierLogit)->Unit(benchmark::kMicrosecond);
BENCHMARK(opencvHog)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
