// Replay reader benchmarks on a Tango-sized session (1280x720 colour PNG, 360x180
// 16-bit depth), written once into a temporary directory by the Recorder:
//   - ReplaySource delivering every sample (decode into pool buffers),
//   - the peer: a plain loop of cv::imread over the same files,
//   - parsing the text files alone (ReplayDataset::open), IMU at 200 Hz.
//
//   build/bin/bench_replay --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <random>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "wayword/hal/recorder.h"
#include "wayword/hal/replay_source.h"

namespace {

namespace fs = std::filesystem;
using namespace wayword;
using namespace wayword::hal;

constexpr int kFrames = 20;      /* 4 s at 5 Hz */
constexpr int kImuPerFrame = 40; /* 200 Hz */
constexpr int kVioPerFrame = 6;  /* 30 Hz */

/* Writes the benchmark session once per process; removed at exit. */
const std::string &sessionDir()
{
	static const std::string dir = [] {
		std::string path = (fs::temp_directory_path() / ("wayword-bench-replay-" + std::to_string(getpid()))).string();
		Calibration calibration;
		calibration.rgb = {1280, 720, 1040.0, 1040.0, 639.5, 359.5, {}};
		calibration.depth = {360, 180, 290.0, 290.0, 179.5, 89.5, {}};
		calibration.depth_scale = 1000.0;
		auto recorder = std::move(*Recorder::create(path, calibration));
		auto rgbPool = std::move(*FramePool::create(1, 1280 * 720 * 3));
		auto depthPool = std::move(*FramePool::create(1, 360 * 180 * 2));
		std::mt19937 engine(7);
		auto random = [&engine]() { return static_cast<int>(engine() % 1024u); };
		for (int k = 0; k < kFrames; ++k) {
			const Timestamp t = Timestamp{1'000'000'000} + Timestamp{k} * 200'000'000;
			RgbFrame rgb;
			rgb.timestamp = t;
			rgb.width = 1280;
			rgb.height = 720;
			rgb.buffer = rgbPool->acquire();
			/* Smooth shading plus noise: compresses like a real indoor frame. */
			cv::Mat pixels(720, 1280, CV_8UC3, rgb.buffer.data());
			for (int v = 0; v < 720; ++v)
				for (int u = 0; u < 1280; ++u)
					pixels.at<cv::Vec3b>(v, u) = cv::Vec3b(
						static_cast<uchar>((u / 5 + k) % 200 + random() % 24),
						static_cast<uchar>((v / 3) % 200 + random() % 24),
						static_cast<uchar>(128 + random() % 24));
			DepthFrame depth;
			depth.timestamp = t + 5'000'000;
			depth.width = 360;
			depth.height = 180;
			depth.buffer = depthPool->acquire();
			auto *d = reinterpret_cast<std::uint16_t *>(depth.buffer.data());
			for (int i = 0; i < 360 * 180; ++i)
				d[i] = static_cast<std::uint16_t>(1500 + (i % 360) * 3 + random() % 8);
			for (int j = 0; j < kImuPerFrame; ++j)
				(void)recorder->write(ImuSample{t + j * 5'000'000, {0.1, -9.8, 0.05}, {0.01, 0.2, -0.01}});
			for (int j = 0; j < kVioPerFrame; ++j) {
				VioPose pose;
				pose.timestamp = t + j * 33'333'333;
				pose.T_world_camera.translation = {0.1 * k, 0.01 * j, 1.4};
				(void)recorder->write(pose);
			}
			(void)recorder->write(depth);
			(void)recorder->write(rgb);
		}
		(void)recorder->close();
		std::atexit([] { fs::remove_all(sessionDir()); });
		return path;
	}();
	return dir;
}

void BM_ReplaySourceAllSamples(benchmark::State &state)
{
	const std::string &dir = sessionDir();
	std::int64_t frames = 0;
	for (auto _ : state) {
		auto source = std::move(*ReplaySource::open(dir));
		Sample sample;
		while (source->next(sample).isOk()) {
			if (std::holds_alternative<RgbFrame>(sample))
				++frames;
			sample = Sample();
		}
	}
	state.counters["rgb_fps"] = benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
	state.SetItemsProcessed(frames);
}
BENCHMARK(BM_ReplaySourceAllSamples)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_PeerImreadLoop(benchmark::State &state)
{
	const std::string &dir = sessionDir();
	auto dataset = std::move(*ReplayDataset::open(dir));
	std::int64_t frames = 0;
	for (auto _ : state) {
		for (std::size_t i = 0; i < dataset.rgb().size(); ++i) {
			cv::Mat rgb = cv::imread(dataset.imagePath(dataset.rgb()[i]), cv::IMREAD_COLOR);
			cv::Mat depth = cv::imread(dataset.imagePath(dataset.depth()[i]), cv::IMREAD_UNCHANGED);
			benchmark::DoNotOptimize(rgb.data);
			benchmark::DoNotOptimize(depth.data);
			++frames;
		}
	}
	state.counters["rgb_fps"] = benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
	state.SetItemsProcessed(frames);
}
BENCHMARK(BM_PeerImreadLoop)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ReplayDatasetOpen(benchmark::State &state)
{
	const std::string &dir = sessionDir();
	for (auto _ : state) {
		auto dataset = ReplayDataset::open(dir);
		benchmark::DoNotOptimize(dataset.hasValue());
	}
	state.counters["lines"] = kFrames * (2 + kImuPerFrame + kVioPerFrame);
}
BENCHMARK(BM_ReplayDatasetOpen)->Unit(benchmark::kMillisecond);

} /* namespace */

BENCHMARK_MAIN();
