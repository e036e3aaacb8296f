// Simulator benchmarks, one core: how fast the simulated device renders.
//   - BM_SimRgbAndDepthFrames: SimSource delivering a session (RGB 1280x720 with
//     distortion, blur, vignetting and noise, plus 360x180 depth), per RGB frame
//   - BM_RasterizeCanvas / BM_RasterizeDepth: the rasterizer alone
//
//   build/bin/bench_sim --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include "wayword/hal/sim/sim_source.h"

namespace {

using namespace wayword;
using namespace wayword::hal;
using namespace wayword::hal::sim;

void BM_SimRgbAndDepthFrames(benchmark::State &state)
{
	SimOptions options;
	options.duration = 60.0;
	options.ideal = state.range(0) == 1;
	auto source = std::move(*SimSource::open(options));
	std::int64_t frames = 0;
	Sample sample;
	for (auto _ : state) {
		/* One RGB frame and everything before it (a depth frame, IMU, VIO). */
		for (;;) {
			Status status = source->next(sample);
			if (status.code() == StatusCode::kEndOfStream) {
				state.PauseTiming();
				source = std::move(*SimSource::open(options));
				state.ResumeTiming();
				continue;
			}
			if (std::holds_alternative<RgbFrame>(sample))
				break;
		}
		sample = Sample();
		++frames;
	}
	state.counters["rgb_depth_fps"] = benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SimRgbAndDepthFrames)->Arg(0)->Arg(1)->ArgName("ideal")->Unit(benchmark::kMillisecond)->UseRealTime();

void rasterize(benchmark::State &state, bool depthOnly)
{
	SimOptions options;
	options.duration = 60.0;
	auto source = std::move(*SimSource::open(options));
	Renderer renderer(source->world());
	const PinholeCamera camera = depthOnly ? PinholeCamera{360, 180, 290, 290, 179.5, 89.5} : source->camera().canvas();
	RenderTarget target = RenderTarget::allocate(camera, !depthOnly);
	double t = 1.0;
	for (auto _ : state) {
		renderer.render(source->trajectory().cameraPose(t), camera, target);
		t = t > 55.0 ? 1.0 : t + 0.2;
		benchmark::DoNotOptimize(target.inverse_depth.data);
	}
	state.counters["pixels"] = camera.width * camera.height;
}

void BM_RasterizeCanvas(benchmark::State &state) { rasterize(state, false); }
BENCHMARK(BM_RasterizeCanvas)->Unit(benchmark::kMillisecond);

void BM_RasterizeDepth(benchmark::State &state) { rasterize(state, true); }
BENCHMARK(BM_RasterizeDepth)->Unit(benchmark::kMillisecond);

} /* namespace */

BENCHMARK_MAIN();
