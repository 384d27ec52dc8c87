// Simulator speed: one camera image, and whole frame sets as the GUI gets
// them (three 640x480 cameras rendered in parallel). Run:
//   build/tests/sim_bench --benchmark_min_time=2
#include <benchmark/benchmark.h>

#include "engine/sim/sim_source.h"

namespace {

const mt::sim::SimSource& Source() {
  static const mt::sim::SimSource src(mt::sim::SimSourceOptions{});
  return src;
}

void BM_RenderOneCamera(benchmark::State& state) {
  const auto& src = Source();
  int frame = 0;
  for (auto _ : state) {
    const auto scene = src.StateAt(frame % 600);
    benchmark::DoNotOptimize(src.renderer().Render(static_cast<int>(state.range(0)), scene, frame));
    ++frame;
  }
  state.counters["images_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderOneCamera)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RenderEmptyScene(benchmark::State& state) {
  const auto& src = Source();
  const mt::sim::SceneState empty;
  int frame = 0;
  for (auto _ : state) benchmark::DoNotOptimize(src.renderer().Render(0, empty, frame++));
}
BENCHMARK(BM_RenderEmptyScene)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_FrameSetParallel(benchmark::State& state) {
  const auto& src = Source();
  int frame = 0;
  for (auto _ : state) benchmark::DoNotOptimize(src.Render(frame++ % 600));
  state.counters["frame_sets_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_FrameSetParallel)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
