// The per-camera 2D pipeline at 640x480 on one core, side by side with its
// baselines over the same preloaded frames of the simulated rig:
//   Multires  - the published design (low resolution 1/4 of each side, then
//               Canny only inside the windows around reflection pairs)
//   Fullres   - the same pipeline with the low-resolution stages at full size
//   MultiresNoise5 - Multires on the same scene from a noisier sensor (sigma 5)
//   OpenCvCannyHough - plain full-frame Canny + HoughLinesP
//   AreaDownscale4 / CvResizeArea, Canny16 / CvCanny - the detector's own
//               kernels beside the OpenCV calls they replace
// Run: build/tests/detector_bench --benchmark_min_time=1
#include <benchmark/benchmark.h>

#include <opencv2/imgproc.hpp>

#include "engine/core/memory.h"
#include "engine/mirror/detector.h"
#include "engine/mirror/fast_image.h"
#include "engine/sim/sim_source.h"

namespace {

struct Frames {
  std::vector<cv::Mat> images;  // camera 0, consecutive frames
  mt::sim::Rig rig;
};

Frames Render(double noise_sigma_dn) {
  mt::sim::SimSourceOptions o;
  o.render.noise_sigma_dn = noise_sigma_dn;
  mt::sim::SimSource src(o);
  Frames out;
  out.rig = src.rig();
  for (int i = 0; i < 120; ++i) out.images.push_back(src.Render(i).frames[0].image);
  return out;
}

const Frames& Preloaded() {
  static const Frames f = Render(mt::sim::RenderOptions{}.noise_sigma_dn);
  return f;
}

// The same scene from a noisier sensor (sigma 5 grey levels, the default 2):
// every window is then smoothed before Canny.
const Frames& PreloadedNoisy() {
  static const Frames f = Render(5);
  return f;
}

void RunDetector(benchmark::State& state, int factor, const Frames& f = Preloaded()) {
  mt::mirror::CameraDetector det(mt::mirror::DetectorOptions{},
                                 mt::mirror::MirrorGeometry(f.rig.cameras[0], f.rig.display), factor);
  det.Process(f.images[0]);  // the first frame has no background yet: all of it is of interest
  size_t i = 1;
  std::array<double, static_cast<int>(mt::mirror::Stage::kCount)> stage_sum{};
  double windows = 0;
  for (auto _ : state) {
    const auto& st = det.Process(f.images[i]);
    for (size_t k = 0; k < stage_sum.size(); ++k) stage_sum[k] += st.stage_ms[k];
    windows += static_cast<double>(st.rois.size());
    i = i + 1 < f.images.size() ? i + 1 : 1;
  }
  const double n = static_cast<double>(state.iterations());
  for (size_t k = 0; k < stage_sum.size(); ++k)
    state.counters[std::string(mt::mirror::kStageNames[k]) + "_ms"] = stage_sum[k] / n;
  state.counters["windows"] = windows / n;
  state.counters["frames_per_s"] = benchmark::Counter(n, benchmark::Counter::kIsRate);
}

void BM_Multires(benchmark::State& state) { RunDetector(state, 4); }
void BM_Fullres(benchmark::State& state) { RunDetector(state, 1); }
void BM_MultiresNoise5(benchmark::State& state) { RunDetector(state, 4, PreloadedNoisy()); }

void BM_OpenCvCannyHough(benchmark::State& state) {
  const Frames& f = Preloaded();
  size_t i = 1;
  cv::Mat grey, edges;
  std::vector<cv::Vec4i> lines;
  for (auto _ : state) {
    cv::cvtColor(f.images[i], grey, cv::COLOR_BGR2GRAY);
    cv::Canny(grey, edges, 24, 56);
    cv::HoughLinesP(edges, lines, 1, CV_PI / 180, 30, 20, 4);
    benchmark::DoNotOptimize(lines.data());
    i = i + 1 < f.images.size() ? i + 1 : 1;
  }
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// The kernels of engine/mirror/fast_image.h beside the OpenCV calls they
// replace (and equal bit for bit), over the same frames' grey images.
const std::vector<cv::Mat>& Greys() {
  static const std::vector<cv::Mat> g = [] {
    std::vector<cv::Mat> out;
    for (const cv::Mat& im : Preloaded().images) {
      cv::Mat grey;
      cv::cvtColor(im, grey, cv::COLOR_BGR2GRAY);
      out.push_back(grey);
    }
    return out;
  }();
  return g;
}

void BM_AreaDownscale4(benchmark::State& state) {
  cv::Mat small;
  size_t i = 0;
  for (auto _ : state) {
    mt::mirror::AreaDownscale4(Greys()[i], small);
    benchmark::DoNotOptimize(small.data);
    i = (i + 1) % Greys().size();
  }
}
// R - G at low resolution (chroma_background), each 4x4 block's mean; with
// the CPU's SSSE3 path (range(0) 1) and without (0).
void BM_BlockMeanRedMinusGreen4(benchmark::State& state) {
  cv::Mat small;
  std::vector<int16_t> scratch;
  size_t i = 0;
  mt::mirror::UseCpuExtensions(state.range(0) != 0);
  for (auto _ : state) {
    mt::mirror::BlockMeanRedMinusGreen(Preloaded().images[i], 4, small, scratch);
    benchmark::DoNotOptimize(small.data);
    i = (i + 1) % Preloaded().images.size();
  }
  mt::mirror::UseCpuExtensions(true);
}
// The skin mask of a whole frame (the detector takes it over window groups),
// with the CPU's AVX2 path (range(0) 1) and without (0).
void BM_SkinMask(benchmark::State& state) {
  cv::Mat skin;
  const mt::mirror::DetectorOptions o;
  size_t i = 0;
  mt::mirror::UseCpuExtensions(state.range(0) != 0);
  for (auto _ : state) {
    mt::mirror::SkinMask(Preloaded().images[i], o, skin);
    benchmark::DoNotOptimize(skin.data);
    i = (i + 1) % Preloaded().images.size();
  }
  mt::mirror::UseCpuExtensions(true);
}
void BM_CvResizeArea(benchmark::State& state) {
  cv::Mat small;
  size_t i = 0;
  for (auto _ : state) {
    cv::resize(Greys()[i], small, Greys()[i].size() / 4, 0, 0, cv::INTER_AREA);
    benchmark::DoNotOptimize(small.data);
    i = (i + 1) % Greys().size();
  }
}

// Both Sobel gradients of a whole frame (the detector takes them over window
// groups), border isolated as there.
void BM_Sobel3x3(benchmark::State& state) {
  cv::Mat dx, dy;
  std::vector<int16_t> rows;
  size_t i = 0;
  for (auto _ : state) {
    mt::mirror::Sobel3x3(Greys()[i], dx, dy, rows);
    benchmark::DoNotOptimize(dx.data);
    benchmark::DoNotOptimize(dy.data);
    i = (i + 1) % Greys().size();
  }
}
void BM_CvSobel(benchmark::State& state) {
  cv::Mat dx, dy;
  size_t i = 0;
  for (auto _ : state) {
    cv::Sobel(Greys()[i], dx, CV_16S, 1, 0, 3, 1, 0, cv::BORDER_DEFAULT | cv::BORDER_ISOLATED);
    cv::Sobel(Greys()[i], dy, CV_16S, 0, 1, 3, 1, 0, cv::BORDER_DEFAULT | cv::BORDER_ISOLATED);
    benchmark::DoNotOptimize(dx.data);
    benchmark::DoNotOptimize(dy.data);
    i = (i + 1) % Greys().size();
  }
}

// Canny of the whole frame's gradients (the detector runs it on window groups).
// mode 0: cv::Canny; 1: Canny16 in 32 bits; 2: Canny16 told the gradients
// are an 8-bit image's (16-bit suppression, as the detector runs it).
void RunCanny(benchmark::State& state, int mode) {
  std::vector<std::pair<cv::Mat, cv::Mat>> gradients;
  for (const cv::Mat& g : Greys()) {
    cv::Mat dx, dy;
    cv::Sobel(g, dx, CV_16S, 1, 0);
    cv::Sobel(g, dy, CV_16S, 0, 1);
    gradients.emplace_back(dx, dy);
  }
  mt::mirror::CannyScratch scratch;
  cv::Mat edges;
  size_t i = 0;
  for (auto _ : state) {
    const auto& [dx, dy] = gradients[i];
    if (mode > 0)
      mt::mirror::Canny16(dx, dy, edges, 20, 80, false, scratch, mode == 2 ? 4 * 255 : 32767);
    else
      cv::Canny(dx, dy, edges, 20, 80);
    benchmark::DoNotOptimize(edges.data);
    i = (i + 1) % gradients.size();
  }
}
void BM_Canny16(benchmark::State& state) { RunCanny(state, 1); }
void BM_Canny16Sobel8(benchmark::State& state) { RunCanny(state, 2); }
void BM_CvCanny(benchmark::State& state) { RunCanny(state, 0); }

BENCHMARK(BM_Multires)->Unit(benchmark::kMillisecond)->ComputeStatistics("median", [](const std::vector<double>& v) {
  std::vector<double> s = v;
  std::nth_element(s.begin(), s.begin() + static_cast<long>(s.size() / 2), s.end());
  return s[s.size() / 2];
});
BENCHMARK(BM_Fullres)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MultiresNoise5)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OpenCvCannyHough)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AreaDownscale4)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CvResizeArea)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BlockMeanRedMinusGreen4)->Arg(1)->Arg(0)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SkinMask)->Arg(1)->Arg(0)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Sobel3x3)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CvSobel)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Canny16)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Canny16Sobel8)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CvCanny)->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) {
  mt::KeepFreedMemory();  // as mirrortrack does: the same allocator settings for every case
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
