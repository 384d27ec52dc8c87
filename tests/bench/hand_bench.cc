// The depth hand tracker on one core, over preloaded simulated frames
// (colour + depth), at 320x240 and 640x480. Run:
//   taskset -c 0 build/tests/hand_bench --benchmark_min_time=1
#include <benchmark/benchmark.h>

#include <map>

#include <opencv2/core/utility.hpp>

#include "engine/hand/hand_tracker.h"
#include "engine/sim/depth_hand.h"

namespace {

struct Frames {
  std::vector<cv::Mat> color, depth;
  mt::DepthIntrinsics intrinsics;
};

const Frames& Preloaded(int width) {
  static std::map<int, Frames> cache;
  auto it = cache.find(width);
  if (it != cache.end()) return it->second;
  mt::sim::DepthHandOptions o;
  o.image_size = {width, width * 3 / 4};
  mt::sim::DepthHandScene scene(o);
  Frames f;
  f.intrinsics = scene.Intrinsics();
  for (int i = 0; i < 150; ++i) {
    cv::Mat c, d;
    scene.Render(scene.At(i / 30.0), i, &c, &d);
    f.color.push_back(c);
    f.depth.push_back(d);
  }
  return cache.emplace(width, std::move(f)).first->second;
}

void BM_HandTracker(benchmark::State& state) {
  cv::setNumThreads(1);  // one core: no OpenCV worker threads either
  const Frames& f = Preloaded(static_cast<int>(state.range(0)));
  mt::hand::HandOptions options;
  options.use_skin = static_cast<double>(state.range(1));
  mt::hand::HandTracker tracker(options, f.intrinsics, 1.0);
  size_t i = 0;
  double tips = 0;
  std::array<double, 4> stage{};
  for (auto _ : state) {
    const auto& r = tracker.Process(f.color[i], f.depth[i]);
    tips += static_cast<double>(r.tips.size());
    for (size_t k = 0; k < stage.size(); ++k) stage[k] += r.stage_ms[k];
    i = (i + 1) % f.color.size();
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["frames_per_s"] = benchmark::Counter(n, benchmark::Counter::kIsRate);
  state.counters["tips_per_frame"] = tips / n;
  const char* names[] = {"candidates_ms", "segment_ms", "tips_ms", "names_ms"};
  for (size_t k = 0; k < stage.size(); ++k) state.counters[names[k]] = stage[k] / n;
}
BENCHMARK(BM_HandTracker)
    ->ArgNames({"width", "skin"})
    ->Args({320, 0})
    ->Args({320, 1})
    ->Args({640, 0})
    ->Args({640, 1})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
