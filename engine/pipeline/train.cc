#include "engine/pipeline/train.h"

#include <algorithm>
#include <cmath>
#include <future>
#include <map>

#include "engine/core/error.h"
#include "engine/hand/hand_tracker.h"
#include "engine/mirror/detector.h"

namespace mt::pipeline {

namespace {

int FrameCount(const Session& s, int max_frames) {
  return max_frames > 0 ? std::min(max_frames, s.info.frames) : s.info.frames;
}

template <class Options, class Eval>
Options CoordinateSearch(Options best, std::span<const OptionInfo<Options>> table, const Eval& eval, int rounds,
                         const std::function<void()>& step) {
  double best_score = eval(best);
  step();
  for (int round = 0; round < rounds; ++round) {
    bool improved = false;
    for (const auto& info : table) {
      for (double v : CandidateValues(best.*info.field, info.min, info.max)) {
        Options trial = best;
        trial.*info.field = v;
        try {
          trial.Check();
        } catch (const std::invalid_argument&) {
          continue;  // e.g. a Canny low threshold above the high one
        }
        const double score = eval(trial);
        step();
        if (score > best_score + 1e-9) {
          best = trial;
          best_score = score;
          improved = true;
        }
      }
    }
    if (!improved) break;
  }
  return best;
}

template <class Options>
void ListChanges(const Options& from, const Options& to, std::span<const OptionInfo<Options>> table,
                 const std::string& section, std::vector<TrainedSetting>& out) {
  for (const auto& info : table)
    if (from.*info.field != to.*info.field) out.push_back({section, info.name, from.*info.field, to.*info.field});
}

template <class Options>
int Evaluations(std::span<const OptionInfo<Options>> table, const Options& o, int rounds) {
  int n = 0;
  for (const auto& info : table) n += static_cast<int>(CandidateValues(o.*info.field, info.min, info.max).size());
  return 1 + rounds * n;
}

}  // namespace

std::vector<double> CandidateValues(double value, double min, double max) {
  std::vector<double> out;
  auto add = [&](double v) {
    v = std::clamp(v, min, max);
    if (std::abs(v - value) < 1e-12 * std::max(1.0, std::abs(value))) return;
    for (double o : out)
      if (std::abs(o - v) < 1e-12 * std::max(1.0, std::abs(v))) return;
    out.push_back(v);
  };
  if (value == 0) {
    for (double f : {0.05, 0.15}) add(min + f * (max - min));
  } else {
    for (double f : {0.6, 0.8, 1.25, 1.6}) add(value * f);
  }
  return out;
}

MirrorTrainSet LoadMirrorTrainSet(const Session& s, int max_frames) {
  if (!s.calibration) throw InputError(s.dir + "/calibration.yaml", "", "a mirror session needs its calibration to train");
  if (s.groundtruth_views.empty())
    throw InputError(s.dir + "/groundtruth_cameras.csv", "", "no ground truth: train needs sessions with ground truth");
  const int frames = FrameCount(s, max_frames);
  MirrorTrainSet set;
  set.dir = s.dir;
  for (const std::string& name : s.info.cameras) {
    const CameraCalibration* cal = s.calibration->Find(name);
    if (!cal) throw InputError(s.dir + "/calibration.yaml", name, "no calibration for this camera");
    MirrorTrainSet::Camera cam{name, mirror::MirrorGeometry(cal->model, s.calibration->display), {}, {}};
    cam.frames.resize(frames);
    cam.truth.resize(frames);
    set.cameras.push_back(std::move(cam));
  }
  // Decode in parallel, one camera per task.
  std::vector<std::future<void>> jobs;
  for (auto& cam : set.cameras)
    jobs.push_back(std::async(std::launch::async, [&s, &cam, frames] {
      for (int f = 0; f < frames; ++f) cam.frames[f] = LoadMirrorFrame(s.dir, cam.name, f, s.info.fps).image;
    }));
  for (auto& j : jobs) j.get();
  std::map<std::string, size_t> index;
  for (size_t i = 0; i < set.cameras.size(); ++i) index[set.cameras[i].name] = i;
  for (const auto& g : s.groundtruth_views) {
    auto it = index.find(g.camera);
    if (g.hidden || g.frame < 0 || g.frame >= frames || it == index.end()) continue;
    auto& cam = set.cameras[it->second];
    if (!cam.geometry.camera().InImage({g.u, g.v}, 2)) continue;
    cam.truth[g.frame].push_back({g.u, g.v});
  }
  return set;
}

DepthTrainSet LoadDepthTrainSet(const Session& s, int max_frames) {
  if (s.depth_groundtruth.empty())
    throw InputError(s.dir + "/groundtruth.csv", "", "no ground truth: train needs sessions with ground truth");
  const int frames = FrameCount(s, max_frames);
  DepthTrainSet set;
  set.dir = s.dir;
  set.intrinsics = s.info.intrinsics;
  set.depth_units_mm = s.info.depth_units_mm;
  set.frames.resize(frames);
  set.truth.resize(frames);
  for (int f = 0; f < frames; ++f) set.frames[f] = LoadDepthFrame(s.dir, f);
  for (const auto& g : s.depth_groundtruth)
    if (g.frame >= 0 && g.frame < frames) set.truth[g.frame].push_back({hand::FingerIndex(g.finger), {g.u, g.v}});
  return set;
}

mirror::DetectionScore ScoreDetector(const MirrorTrainSet& set, const mirror::DetectorOptions& options) {
  // Cameras in parallel: each has its own detector state.
  std::vector<std::future<mirror::DetectionScore>> jobs;
  for (const auto& cam : set.cameras)
    jobs.push_back(std::async(std::launch::async, [&cam, &options] {
      mirror::CameraDetector det(options, cam.geometry);
      mirror::DetectionScore score;
      for (size_t f = 0; f < cam.frames.size(); ++f) {
        if (cam.frames[f].empty()) continue;
        const auto& st = det.Process(cam.frames[f]);
        std::vector<cv::Point2d> found;
        for (const auto& d : st.detections) found.push_back(d.tip_px);
        score.Add(mirror::ScoreDetections(found, cam.truth[f]));
      }
      return score;
    }));
  mirror::DetectionScore total;
  for (auto& j : jobs) total.Add(j.get());
  return total;
}

hand::TipScore ScoreHand(const DepthTrainSet& set, const hand::HandOptions& options) {
  hand::HandTracker tracker(options, set.intrinsics, set.depth_units_mm);
  hand::TipScore score;
  for (size_t f = 0; f < set.frames.size(); ++f) {
    if (!set.frames[f].ok()) continue;
    const auto& r = tracker.Process(set.frames[f].color, set.frames[f].depth);
    score.Add(hand::ScoreTips(r.tips, set.truth[f]));
  }
  return score;
}

double Objective(const mirror::DetectionScore& s) {
  const double r = s.Recall(), p = s.Precision();
  const double f1 = r + p > 0 ? 2 * r * p / (r + p) : 0.0;
  return f1 - (s.matched ? 0.002 * s.MedianErrorPx() : 0.0);
}

double Objective(const hand::TipScore& s) {
  const int denominator = s.truths + s.false_tips;
  return denominator ? static_cast<double>(s.named_right) / denominator : 0.0;
}

TrainReport Train(const std::vector<std::string>& dirs, const Settings& start, const TrainOptions& options,
                  const std::function<void(int, int)>& progress) {
  if (dirs.empty()) throw InputError("SESSION", "", "give at least one session with ground truth");
  std::vector<MirrorTrainSet> mirror_sets;
  std::vector<DepthTrainSet> depth_sets;
  for (const auto& dir : dirs) {
    const Session s = OpenSession(dir);
    if (s.info.kind == SessionKind::kMirror)
      mirror_sets.push_back(LoadMirrorTrainSet(s, options.max_frames));
    else
      depth_sets.push_back(LoadDepthTrainSet(s, options.max_frames));
  }
  TrainReport report;
  report.settings = start;
  const int total = (mirror_sets.empty() ? 0 : Evaluations(mirror::DetectorOptionTable(), start.detector, options.rounds)) +
                    (depth_sets.empty() ? 0 : Evaluations(hand::HandOptionTable(), start.hand, options.rounds));
  auto step = [&] {
    ++report.evaluations;
    if (progress) progress(std::min(report.evaluations, total), total);
  };
  if (!mirror_sets.empty()) {
    auto eval = [&](const mirror::DetectorOptions& o) {
      mirror::DetectionScore all;
      for (const auto& set : mirror_sets) all.Add(ScoreDetector(set, o));
      return Objective(all);
    };
    report.settings.detector =
        CoordinateSearch(start.detector, mirror::DetectorOptionTable(), eval, options.rounds, step);
    ListChanges(start.detector, report.settings.detector, mirror::DetectorOptionTable(), "detector", report.changed);
    for (const auto& set : mirror_sets) {
      const auto b = ScoreDetector(set, start.detector), a = ScoreDetector(set, report.settings.detector);
      SessionResult r;
      r.dir = set.dir;
      r.before = Objective(b);
      r.after = Objective(a);
      r.recall_before = b.Recall(), r.recall_after = a.Recall();
      r.precision_before = b.Precision(), r.precision_after = a.Precision();
      r.median_px_before = b.MedianErrorPx(), r.median_px_after = a.MedianErrorPx();
      report.sessions.push_back(r);
    }
  }
  if (!depth_sets.empty()) {
    auto eval = [&](const hand::HandOptions& o) {
      hand::TipScore all;
      for (const auto& set : depth_sets) all.Add(ScoreHand(set, o));
      return Objective(all);
    };
    report.settings.hand = CoordinateSearch(start.hand, hand::HandOptionTable(), eval, options.rounds, step);
    ListChanges(start.hand, report.settings.hand, hand::HandOptionTable(), "hand", report.changed);
    for (const auto& set : depth_sets) {
      const auto b = ScoreHand(set, start.hand), a = ScoreHand(set, report.settings.hand);
      SessionResult r;
      r.dir = set.dir;
      r.before = Objective(b);
      r.after = Objective(a);
      r.found_before = b.Found(), r.found_after = a.Found();
      r.named_before = b.Named(), r.named_after = a.Named();
      report.sessions.push_back(r);
    }
  }
  return report;
}

}  // namespace mt::pipeline
