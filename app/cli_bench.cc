#include "app/cli_bench.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <memory>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "app/cli_common.h"
#include "engine/core/error.h"
#include "engine/hand/hand_tracker.h"
#include "engine/io/source.h"
#include "engine/mirror/fast_image.h"
#include "engine/pipeline/mirror_pipeline.h"
#include "engine/sim/depth_hand.h"
#include "engine/sim/sim_source.h"

namespace mt::cli {

namespace {

struct BenchArgs {
  std::string session;
  int frames = 90;
  double seconds_per_case = 2.0;
  bool baseline_kernels = false;
};

struct Timing {
  std::vector<double> ms;
  double Rate() const {
    double total = 0;
    for (double v : ms) total += v;
    return total > 0 ? 1000.0 * ms.size() / total : 0;
  }
  double Quantile(double q) const {
    std::vector<double> s = ms;
    std::sort(s.begin(), s.end());
    return s.empty() ? 0 : s[static_cast<size_t>(q * (s.size() - 1))];
  }
};

// Runs body over the preloaded frame sets, round after round, for at least
// `seconds`; each call timed.
Timing TimeOver(const std::vector<FrameSet>& sets, double seconds, const std::function<void(const FrameSet&)>& body) {
  Timing t;
  const auto start = std::chrono::steady_clock::now();
  for (size_t i = 0;; i = (i + 1) % sets.size()) {
    const auto t0 = std::chrono::steady_clock::now();
    body(sets[i]);
    const auto t1 = std::chrono::steady_clock::now();
    t.ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    if (std::chrono::duration<double>(t1 - start).count() >= seconds && t.ms.size() >= sets.size()) break;
  }
  return t;
}

int RunBench(const BenchArgs& a) {
  cv::setNumThreads(1);  // one core: OpenCV's own workers off too
  // The detector's kernels take their SSSE3 and AVX2 paths where the CPU
  // has them; --baseline-kernels times the x86-64 baseline paths instead.
  mirror::UseCpuExtensions(!a.baseline_kernels);
  std::vector<FrameSet> sets;
  std::vector<std::string> cameras;
  Calibration cal;
  std::string source;
  if (!a.session.empty()) {
    SessionSource src(a.session);
    const Session s = OpenSession(a.session);
    if (!s.calibration) throw InputError(a.session + "/calibration.yaml", "", "bench needs the session's calibration");
    cal = *s.calibration;
    cameras = s.info.cameras;
    for (int f = 0; f < std::min(a.frames, s.info.frames); ++f) {
      FrameSet set = src.Load(f);
      bool ok = true;
      for (const auto& fr : set.frames) ok = ok && fr.ok();
      if (ok) sets.push_back(std::move(set));
    }
    source = a.session;
  } else {
    sim::SimSourceOptions so;
    sim::SimSource src(so);
    cal = src.rig().ToCalibration();
    cameras = src.CameraNames();
    for (int f = 0; f < a.frames; ++f) sets.push_back(src.Render(f));
    source = "simulated rig";
  }
  if (sets.empty()) throw InputError(a.session, "", "no complete frame set to time");
  const int width = sets[0].frames[0].image.cols, height = sets[0].frames[0].image.rows;
  std::fprintf(stderr, "bench: %zu frame sets of %zu cameras at %dx%d preloaded; timing on one thread...\n", sets.size(),
               cameras.size(), width, height);

  auto pipeline_case = [&](int factor) {
    pipeline::MirrorPipelineOptions o;
    o.low_res_factor = factor;
    o.parallel = false;
    pipeline::MirrorPipeline p(cal, cameras, o);
    return TimeOver(sets, a.seconds_per_case, [&](const FrameSet& s) { p.Process(s); });
  };
  const Timing multi = pipeline_case(4);
  const Timing full = pipeline_case(1);
  cv::Mat grey, edges;
  std::vector<cv::Vec4i> lines;
  const Timing ocv = TimeOver(sets, a.seconds_per_case, [&](const FrameSet& s) {
    for (const auto& f : s.frames) {
      cv::cvtColor(f.image, grey, cv::COLOR_BGR2GRAY);
      cv::Canny(grey, edges, 24, 56);
      cv::HoughLinesP(edges, lines, 1, CV_PI / 180, 30, 20, 4);
    }
  });
  // The depth hand tracker, its sibling, at 320x240 and 640x480.
  auto hand_case = [&](int w) {
    sim::DepthHandOptions ho;
    ho.image_size = {w, w * 3 / 4};
    sim::DepthHandScene scene(ho);
    std::vector<std::pair<cv::Mat, cv::Mat>> frames;
    for (int i = 0; i < 60; ++i) {
      cv::Mat c, d;
      scene.Render(scene.At(i / 30.0), i, &c, &d);
      frames.emplace_back(c, d);
    }
    hand::HandTracker t(hand::HandOptions{}, scene.Intrinsics(), 1.0);
    std::vector<FrameSet> dummy(frames.size());
    size_t k = 0;
    return TimeOver(dummy, a.seconds_per_case / 2, [&](const FrameSet&) {
      t.Process(frames[k].first, frames[k].second);
      k = (k + 1) % frames.size();
    });
  };
  const Timing hand320 = hand_case(320), hand640 = hand_case(640);

  nlohmann::json j = {{"command", "bench"},
                      {"source", source},
                      {"frame_sets", sets.size()},
                      {"hand_fps_320x240", hand320.Rate()},
                      {"hand_fps_640x480", hand640.Rate()},
                      {"speedup_vs_fullres", full.Rate() > 0 ? multi.Rate() / full.Rate() : 0},
                      {"speedup_vs_opencv", ocv.Rate() > 0 ? multi.Rate() / ocv.Rate() : 0},
                      {"multires_fps", multi.Rate()},
                      {"fullres_fps", full.Rate()},
                      {"opencv_fps", ocv.Rate()},
                      {"multires_p50_ms", multi.Quantile(0.5)},
                      {"multires_p99_ms", multi.Quantile(0.99)},
                      {"cameras", cameras.size()},
                      {"width", width},
                      {"height", height},
                      {"cpu_paths", {{"ssse3", mirror::CpuHasSsse3()}, {"avx2", mirror::CpuHasAvx2()}}}};
  PrintSummary(j);
  return 0;
}

}  // namespace

void AddBenchCommand(CLI::App& app, int& exit_code) {
  auto a = std::make_shared<BenchArgs>();
  CLI::App* cmd = app.add_subcommand(
      "bench", "Preloads a session's frames (default: the simulated rig) and times on one thread, in the same run over the "
               "same frames: the multi-resolution tracker, the same at full resolution, and plain OpenCV Canny + "
               "HoughLinesP; also the depth hand tracker. Last line: JSON with multires_fps, fullres_fps, opencv_fps "
               "(frame sets per second), multires_p50_ms, multires_p99_ms, cameras, width, height, and cpu_paths (which of "
               "the detector's SSSE3 and AVX2 kernel paths ran)");
  cmd->add_option("--session", a->session, "Mirror session to time (needs its calibration.yaml)");
  cmd->add_option("--frames", a->frames, "Frame sets to preload")->check(CLI::Range(1, 10000))->capture_default_str();
  cmd->add_option("--seconds", a->seconds_per_case, "At least this long per case")->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_flag("--baseline-kernels", a->baseline_kernels,
                "Time the detector's x86-64 baseline kernels, not the SSSE3 and AVX2 paths it takes where the CPU has "
                "them (the detections are the same either way)");
  cmd->callback([a, &exit_code] { exit_code = Guarded([&] { return RunBench(*a); }); });
}

}  // namespace mt::cli
