#include "engine/sim/session_writer.h"

#include <atomic>
#include <chrono>
#include <filesystem>
#include <future>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "engine/io/atomic_file.h"
#include "engine/io/csv.h"
#include "engine/io/session.h"
#include "engine/sim/box_clicks.h"

namespace fs = std::filesystem;

namespace mt::sim {

namespace {
double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Adds seconds to a total shared by worker threads.
void AddSeconds(std::atomic<double>& total, double dt) {
  double expected = total.load();
  while (!total.compare_exchange_weak(expected, expected + dt)) {
  }
}

// Runs work(i) for i in [0, n) on all cores, in order of completion.
template <class F>
void ParallelFor(int n, F work) {
  std::atomic<int> next{0};
  const unsigned threads = std::max(1u, std::min(8u, std::thread::hardware_concurrency()));
  std::vector<std::future<void>> jobs;
  for (unsigned k = 0; k < threads; ++k)
    jobs.push_back(std::async(std::launch::async, [&] {
      for (int i = next++; i < n; i = next++) work(i);
    }));
  for (auto& j : jobs) j.get();
}
}  // namespace

void MirrorSessionOptions::Check() const {
  if (frames < 1 || frames > 100000) throw std::invalid_argument("simulate: frames must be 1..100000");
  if (fps <= 0 || fps > 1000) throw std::invalid_argument("simulate: fps must be in (0, 1000]");
  rig.Check();
  scene.Check();
  render.Check();
}

void DepthSessionOptions::Check() const {
  if (frames < 1 || frames > 100000) throw std::invalid_argument("simulate: frames must be 1..100000");
  if (fps <= 0 || fps > 1000) throw std::invalid_argument("simulate: fps must be in (0, 1000]");
  hand.Check();
}

SimSessionSummary WriteMirrorSession(const std::string& dir, const MirrorSessionOptions& in, const Progress& progress) {
  MirrorSessionOptions o = in;
  o.rig.seed = o.scene.seed = o.render.seed = o.seed;
  o.scene.duration_s = o.frames / o.fps;
  o.Check();
  const double t0 = Now();
  const Rig rig = MakeRig(o.rig);
  const MirrorScene scene(o.scene, rig.display);
  const MirrorRenderer renderer(rig, o.render);

  SessionInfo info;
  info.kind = SessionKind::kMirror;
  info.fps = o.fps;
  info.frames = o.frames;
  info.display = rig.display;
  for (const auto& c : rig.cameras) {
    info.cameras.push_back(c.name);
    fs::create_directories(fs::path(dir) / c.name);
  }
  WriteCalibrationFile((fs::path(dir) / "calibration.yaml").string(), rig.ToCalibration());
  // the shipped box clicked in every camera (0.25 px), to try `calibrate` on
  const SimBox box = MakeSimBox48(rig.display);
  ClickOptions clicks;
  clicks.seed = o.seed;
  WriteBoxFile((fs::path(dir) / "box48.json").string(), box.box);
  WriteClicksFile((fs::path(dir) / "clicks.json").string(), SimulateClicks(rig, box, clicks));
  // ... and at a second marked place, turned and moved, for a calibration
  // from two placements (`calibrate --box box48.json --clicks clicks.json
  // --box box48_b.json --clicks clicks_b.json`)
  const SimBox second = MakeSimBox48Second(rig.display);
  clicks.seed = o.seed + 7919;
  WriteBoxFile((fs::path(dir) / "box48_b.json").string(), second.box);
  WriteClicksFile((fs::path(dir) / "clicks_b.json").string(), SimulateClicks(rig, second, clicks));

  std::vector<std::vector<GroundTruthTipRow>> gt(o.frames);
  std::vector<std::vector<GroundTruthViewRow>> views(o.frames);
  std::atomic<int> done{0};
  std::mutex progress_mu;
  std::atomic<double> render_s{0};
  ParallelFor(o.frames, [&](int f) {
    const SceneState s = scene.At(f / o.fps);
    for (const auto& fi : s.fingers) {
      const cv::Vec3d tip = fi.TipPoint();
      gt[f].push_back({f, fi.id, tip[0], tip[1], tip[2], fi.YawDeg(), fi.PitchDeg(), fi.Touching()});
    }
    for (size_t c = 0; c < rig.cameras.size(); ++c) {
      const double r0 = Now();
      const cv::Mat img = renderer.Render(static_cast<int>(c), s, f);
      AddSeconds(render_s, Now() - r0);
      WriteImageAtomic(FramePath(dir, rig.cameras[c].name, f), img);
      for (const auto& v : renderer.Views(static_cast<int>(c), s))
        views[f].push_back({f, rig.cameras[c].name, v.id, v.pixel.x, v.pixel.y, v.hidden});
    }
    const int d = ++done;
    if (progress) {
      std::lock_guard<std::mutex> lock(progress_mu);
      progress(d, o.frames);
    }
  });

  std::vector<GroundTruthTipRow> gt_rows;
  std::vector<GroundTruthViewRow> view_rows;
  SimSessionSummary sum;
  for (int f = 0; f < o.frames; ++f) {
    gt_rows.insert(gt_rows.end(), gt[f].begin(), gt[f].end());
    for (const auto& v : views[f]) sum.visible_views += !v.hidden;
    view_rows.insert(view_rows.end(), views[f].begin(), views[f].end());
  }
  WriteCsvRows((fs::path(dir) / "groundtruth.csv").string(), gt_rows);
  WriteCsvRows((fs::path(dir) / "groundtruth_cameras.csv").string(), view_rows);
  // session.json last: a session without it is visibly incomplete
  WriteSessionInfo(dir, info);
  sum.dir = dir;
  sum.frames = o.frames;
  sum.cameras = static_cast<int>(rig.cameras.size());
  sum.tips = static_cast<int>(gt_rows.size());
  sum.seconds = Now() - t0;
  // render time is summed over threads: per-thread-core frame sets per second
  sum.render_fps = render_s.load() > 0 ? o.frames / render_s.load() : 0;
  return sum;
}

SimSessionSummary WriteDepthSession(const std::string& dir, const DepthSessionOptions& in, const Progress& progress) {
  DepthSessionOptions o = in;
  o.hand.seed = o.seed;
  o.hand.duration_s = o.frames / o.fps;
  o.Check();
  const double t0 = Now();
  const DepthHandScene scene(o.hand);
  fs::create_directories(fs::path(dir) / "color");
  fs::create_directories(fs::path(dir) / "depth");
  std::vector<std::vector<DepthGroundTruthRow>> gt(o.frames);
  std::atomic<int> done{0};
  std::mutex progress_mu;
  std::atomic<double> render_s{0};
  ParallelFor(o.frames, [&](int f) {
    const DepthHandState s = scene.At(f / o.fps);
    cv::Mat color, depth;
    const double r0 = Now();
    scene.Render(s, f, &color, &depth);
    AddSeconds(render_s, Now() - r0);
    WriteImageAtomic(FramePath(dir, "color", f), color);
    WriteImageAtomic(FramePath(dir, "depth", f), depth);
    for (int i = 0; i < 5; ++i) {
      const cv::Point2d px = scene.Project(s.tips[i]);
      gt[f].push_back({f, kFingerNames[i], px.x, px.y, s.tips[i][2]});
    }
    const int d = ++done;
    if (progress) {
      std::lock_guard<std::mutex> lock(progress_mu);
      progress(d, o.frames);
    }
  });
  std::vector<DepthGroundTruthRow> rows;
  for (const auto& g : gt) rows.insert(rows.end(), g.begin(), g.end());
  WriteCsvRows((fs::path(dir) / "groundtruth.csv").string(), rows);
  SessionInfo info;
  info.kind = SessionKind::kDepth;
  info.fps = o.fps;
  info.frames = o.frames;
  info.intrinsics = scene.Intrinsics();
  info.depth_units_mm = 1.0;
  WriteSessionInfo(dir, info);
  SimSessionSummary sum;
  sum.dir = dir;
  sum.frames = o.frames;
  sum.cameras = 1;
  sum.tips = static_cast<int>(rows.size());
  sum.visible_views = sum.tips;
  sum.seconds = Now() - t0;
  sum.render_fps = render_s.load() > 0 ? o.frames / render_s.load() : 0;
  return sum;
}

}  // namespace mt::sim
