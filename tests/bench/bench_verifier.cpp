// bench_verifier: the cost of the junction decoder's second opinion on a near miss
// (PlacementVerifier: the placed columns of a 30 px crop resampled to 24 x 96, their
// gradient-orientation histograms, a word's logit), against its peer, OpenCV's
// HOGDescriptor::compute with the same cells, blocks and bins on the same crop resized
// by cv::resize (which allocates on every call; the verifier does not); and the sign
// reader's (PlacementVerifier::describeQuad: a quad of a 720p frame sampled through its
// perspective map; SignReader::read: the search around a prediction) against
// cv::warpPerspective of the same quad to 24 x 96 with the same HOGDescriptor.
// Usage: bench_verifier [Google Benchmark flags]

#include <array>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

#include "wayword/textspot/placement_verifier.h"
#include "wayword/textspot/sign_reader.h"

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

/* A 720p frame with a plate of strokes; `quad` a view of it: grazing (30 px wide, 28 tall, tapering) or frontal (200 x 60). */
cv::Mat frame(bool grazing, std::array<float, 8> &quad)
{
	cv::Mat gray(720, 1280, CV_8UC1, cv::Scalar(150));
	cv::Mat noise(gray.size(), CV_8UC1);
	cv::randn(noise, 0, 8);
	cv::add(gray, noise, gray);
	if (grazing) {
		quad = {600, 300, 630, 304, 630, 326, 600, 328};
		for (int x = 602; x < 630; x += 5)
			cv::line(gray, cv::Point(x, 306), cv::Point(x, 322), cv::Scalar(40), 2);
	} else {
		quad = {500, 300, 700, 300, 700, 360, 500, 360};
		for (int x = 510; x < 690; x += 17)
			cv::rectangle(gray, cv::Rect(x, 310, 5, 40), cv::Scalar(40), cv::FILLED);
	}
	return gray;
}

void describeQuad(benchmark::State &state)
{
	std::array<float, 8> quad{};
	const cv::Mat gray = frame(state.range(0) != 0, quad);
	PlacementVerifier verifier(1, 1, 1);
	for (auto _ : state) {
		benchmark::DoNotOptimize(verifier.describeQuad(gray, quad));
		benchmark::DoNotOptimize(verifier.features().data());
	}
}

/* The peer of describeQuad: the quad warped to 24 x 96 by cv::warpPerspective (area interpolation), then cv::HOGDescriptor. */
void opencvWarpHog(benchmark::State &state)
{
	std::array<float, 8> quad{};
	const cv::Mat gray = frame(state.range(0) != 0, quad);
	const cv::HOGDescriptor hog(cv::Size(96, 24), cv::Size(12, 12), cv::Size(6, 6), cv::Size(6, 6), 9);
	const cv::Point2f from[4] = {{quad[0], quad[1]}, {quad[2], quad[3]}, {quad[4], quad[5]}, {quad[6], quad[7]}};
	const cv::Point2f to[4] = {{0, 0}, {96, 0}, {96, 24}, {0, 24}};
	const cv::Mat map = cv::getPerspectiveTransform(from, to);
	std::vector<float> features;
	cv::Mat placed;
	for (auto _ : state) {
		cv::warpPerspective(gray, placed, map, cv::Size(96, 24), cv::INTER_AREA);
		hog.compute(placed, features);
		benchmark::DoNotOptimize(features.data());
	}
}

/* One tracked reading: the search around a prediction 3 px off (23 placements), a word's logit each. */
void signReaderRead(benchmark::State &state)
{
	std::array<float, 8> quad{};
	const cv::Mat gray = frame(state.range(0) != 0, quad);
	PlacementVerifier models(1, 1, 1);
	std::vector<float> weights(PlacementVerifier::kFeatures, 0.01f);
	(void)models.setModel(0, 0.0f, weights);
	wayword::textspot::SignReader reader(1);
	(void)reader.setModels(models);
	for (std::size_t k = 0; k < 4; ++k)
		quad[2 * k] += 3.0f;
	int placements = 0;
	for (auto _ : state) {
		const wayword::textspot::SignReading r = reader.read(gray, quad, 0);
		placements = r.placements;
		benchmark::DoNotOptimize(r.logit);
	}
	state.counters["placements"] = placements;
}

} /* namespace */

BENCHMARK(describeQuad)->Arg(1)->Arg(0)->ArgName("grazing")->Unit(benchmark::kMicrosecond);
BENCHMARK(opencvWarpHog)->Arg(1)->Arg(0)->ArgName("grazing")->Unit(benchmark::kMicrosecond);
BENCHMARK(signReaderRead)->Arg(1)->Arg(0)->ArgName("grazing")->Unit(benchmark::kMicrosecond);
BENCHMARK(verifierDescribe)->Unit(benchmark::kMicrosecond);
BENCHMARK(verifierLogit)->Unit(benchmark::kMicrosecond);
BENCHMARK(opencvHog)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
