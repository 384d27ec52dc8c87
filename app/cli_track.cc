#include "app/cli_track.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <memory>
#include <random>

#include "app/cli_common.h"
#include "engine/core/error.h"
#include "engine/io/csv.h"
#include "engine/io/session.h"
#include "engine/io/source.h"
#include "engine/io/tuio.h"
#include "engine/mirror/detection_score.h"
#include "engine/pipeline/mirror_pipeline.h"
#include "engine/pipeline/settings.h"
#include "engine/track/track_score.h"

namespace mt::cli {

namespace {

struct TrackArgs {
  std::string session, out, detections, calibration, settings, tuio;
  double oracle_noise_px = -1;  // >= 0: 2D detections from the ground truth (diagnostic of the 3D stages)
};

struct TrackRun {
  std::vector<TrackRow> tracks;
  std::vector<DetectionRow> detections;
  int frames = 0, frames_with_problems = 0, tuio_bundles = 0;
  std::vector<double> latency_ms;
  double detect_ms = 0, correspond_ms = 0, track_ms = 0;
  std::optional<track::TrackScore> score;
  // eval, with the detector (not --oracle-views): each camera's 2D
  // detections against the tips it sees unhidden, and where the missed ones
  // were lost (mirror::WhyMissed).
  std::vector<mirror::DetectionScore> score_2d;  // per camera (cameras)
  std::vector<std::string> cameras;
  std::map<std::string, int> missed_2d;
};

TrackRun Run(const TrackArgs& a, bool want_score) {
  const Session s = OpenSession(a.session);
  if (s.info.kind != SessionKind::kMirror)
    throw InputError(a.session + "/session.json", "kind", "expected a mirror session (use `hand` for depth sessions)");
  std::optional<Calibration> cal;
  if (!a.calibration.empty())
    cal = ReadCalibrationFile(a.calibration);  // a broken file: InputError naming it (exit 2)
  else
    cal = s.calibration;
  if (!cal) throw InputError(a.session + "/calibration.yaml", "", "no calibration: calibrate first or pass --calibration");
  pipeline::MirrorPipelineOptions po;
  if (!a.settings.empty()) {
    const pipeline::Settings settings = pipeline::ReadSettings(a.settings);
    po.detector = settings.detector;
    po.correspondence = settings.correspondence;
    po.tracker = settings.tracker;
  }
  pipeline::MirrorPipeline pipe(*cal, s.info.cameras, po);
  std::unique_ptr<TuioSender> tuio;
  if (!a.tuio.empty()) tuio = std::make_unique<TuioSender>(a.tuio, cal->display);
  std::unique_ptr<track::TrackScorer> scorer;
  if (want_score) {
    if (!s.has_groundtruth || s.groundtruth_views.empty())
      throw InputError(a.session + "/groundtruth.csv", "", "eval needs groundtruth.csv and groundtruth_cameras.csv");
    scorer = std::make_unique<track::TrackScorer>(s.groundtruth, s.groundtruth_views, 2, 10, po.tracker.touch_mm);
  }
  if (a.oracle_noise_px >= 0 && s.groundtruth_views.empty())
    throw InputError(a.session + "/groundtruth_cameras.csv", "", "--oracle-views needs the per-camera ground truth");
  std::mt19937_64 rng(1);
  std::normal_distribution<double> noise(0, std::max(0.0, a.oracle_noise_px));
  // The ground truth by frame, read once (the oracle looks it up every frame).
  std::map<int, std::vector<const GroundTruthViewRow*>> views_by_frame;
  std::map<int, std::map<int, const GroundTruthTipRow*>> tips_by_frame;
  for (const auto& v : s.groundtruth_views) views_by_frame[v.frame].push_back(&v);
  for (const auto& g : s.groundtruth) tips_by_frame[g.frame][g.id] = &g;

  TrackRun r;
  r.cameras = s.info.cameras;
  SessionSource src(a.session);
  ProgressBar bar(want_score ? "eval" : "track");
  std::vector<std::string> last_error(s.info.cameras.size());
  for (int f = 0; f < s.info.frames; ++f) {
    bar.Update(f, s.info.frames);
    FrameSet set = src.Load(f);
    bool problem = false;
    for (size_t c = 0; c < set.frames.size(); ++c)
      if (!set.frames[c].ok()) {
        problem = true;
        std::fprintf(stderr, "mirrortrack: warning: %s: frame %d: %s: %s; going on without it\n", a.session.c_str(), f,
                     s.info.cameras[c].c_str(), set.frames[c].error.c_str());
      }
    r.frames_with_problems += problem;
    const pipeline::MirrorFrameResult* res;
    if (a.oracle_noise_px >= 0) {
      std::vector<std::vector<mirror::Detection>> det(s.info.cameras.size());
      for (const GroundTruthViewRow* v : views_by_frame[f]) {
        if (v->hidden) continue;
        const size_t c = std::find(s.info.cameras.begin(), s.info.cameras.end(), v->camera) - s.info.cameras.begin();
        if (c >= det.size() || !set.frames[c].ok()) continue;
        mirror::Detection d;
        d.tip_px = {v->u + noise(rng), v->v + noise(rng)};
        d.score = 1;
        // The image direction of the finger, from the ground truth's yaw and pitch.
        if (const auto g = tips_by_frame[f].find(v->id); g != tips_by_frame[f].end())
          d.yaw_deg = track::ImageYawDeg(cal->Find(s.info.cameras[c])->model, {g->second->x_mm, g->second->y_mm, g->second->z_mm},
                                         track::DirectionFromAngles(g->second->yaw_deg, g->second->pitch_deg));
        det[c].push_back(d);
      }
      res = &pipe.ProcessDetections(f, set.time_s, std::move(det));
    } else {
      res = &pipe.Process(set);
    }
    ++r.frames;
    r.latency_ms.push_back(res->total_ms);
    r.detect_ms += res->detect_ms, r.correspond_ms += res->correspond_ms, r.track_ms += res->track_ms;
    for (size_t c = 0; c < res->detections.size(); ++c)
      for (const auto& d : res->detections[c])
        r.detections.push_back({f, s.info.cameras[c], d.tip_px.x, d.tip_px.y, d.yaw_deg, d.score});
    std::vector<TuioCursor> cursors;
    for (const auto& t : res->tracks) {
      r.tracks.push_back({f, set.time_s, t.id, t.position.x, t.position.y, t.position.z, t.yaw_deg, t.pitch_deg,
                          t.touching ? "touch" : "hover"});
      cursors.push_back({t.id, t.position.x, t.position.y, t.position.z, t.velocity_mm_s[0], t.velocity_mm_s[1],
                         t.velocity_mm_s[2], cv::norm(t.acceleration_mm_s2)});
    }
    if (tuio) {
      std::string err;
      if (tuio->Send(f, cursors, &err)) ++r.tuio_bundles;
      else std::fprintf(stderr, "mirrortrack: warning: TUIO %s: %s\n", a.tuio.c_str(), err.c_str());
    }
    if (scorer) scorer->Add(f, 1.0 / std::max(1.0, s.info.fps), res->tracks);
    if (scorer && a.oracle_noise_px < 0) {
      r.score_2d.resize(s.info.cameras.size());
      for (size_t c = 0; c < s.info.cameras.size() && c < res->detections.size(); ++c) {
        if (!res->camera_errors[c].empty()) continue;  // no image: nothing to score
        std::vector<cv::Point2d> truth;
        for (const GroundTruthViewRow* v : views_by_frame[f])
          if (!v->hidden && v->camera == s.info.cameras[c]) truth.emplace_back(v->u, v->v);
        r.score_2d[c].Add(mirror::ScoreFrame(pipe.stages(c), truth, &r.missed_2d));
      }
    }
  }
  bar.Update(s.info.frames, s.info.frames);
  if (r.frames == 0) throw InputError(a.session, "", "no frames: nothing to track");
  if (scorer) r.score = scorer->score();
  return r;
}

nlohmann::json Timing(const TrackRun& r) {
  std::vector<double> l = r.latency_ms;
  std::sort(l.begin(), l.end());
  const double n = std::max(1, r.frames);
  return {{"detect_ms", r.detect_ms / n}, {"correspond_ms", r.correspond_ms / n}, {"track_ms", r.track_ms / n},
          {"latency_p50_ms", l.empty() ? 0 : l[l.size() / 2]}, {"latency_p99_ms", l.empty() ? 0 : l[l.size() * 99 / 100]}};
}

int RunTrack(const TrackArgs& a) {
  const TrackRun r = Run(a, false);
  WriteCsvRows(a.out, r.tracks);
  if (!a.detections.empty()) WriteCsvRows(a.detections, r.detections);
  nlohmann::json j = {{"command", "track"}, {"session", a.session}, {"out", a.out}, {"frames", r.frames},
                      {"frames_with_problems", r.frames_with_problems}, {"track_rows", r.tracks.size()},
                      {"detections", r.detections.size()}, {"timing", Timing(r)}};
  if (!a.tuio.empty()) j["tuio_bundles"] = r.tuio_bundles;
  if (a.oracle_noise_px >= 0) j["oracle_views_noise_px"] = a.oracle_noise_px;
  PrintSummary(j);
  return 0;
}

int RunEval(const TrackArgs& a) {
  const TrackRun r = Run(a, true);
  const track::TrackScore& s = *r.score;
  nlohmann::json j = {{"command", "eval"},
                      {"session", a.session},
                      {"frames", r.frames},
                      {"tips_seen_by_two_cameras", s.truths},
                      {"recall", s.Recall()},
                      {"precision", s.Precision()},
                      {"rms_3d_mm", s.RmsMm()},
                      {"touch_accuracy", s.TouchAccuracy()},
                      {"id_switches", s.id_switches},
                      {"id_switches_per_minute", s.IdSwitchesPerMinute()},
                      {"yaw_error_deg_median", s.YawErrorDeg(0.5)},
                      {"yaw_error_deg_p90", s.YawErrorDeg(0.9)},
                      {"pitch_error_deg_median", s.PitchErrorDeg(0.5)},
                      {"pitch_error_deg_p90", s.PitchErrorDeg(0.9)},
                      {"timing", Timing(r)}};
  // Each switch, for a look at the frames where it happened.
  nlohmann::json events = nlohmann::json::array();
  for (const auto& e : s.switches) events.push_back({{"frame", e.frame}, {"truth_id", e.truth_id}, {"from", e.from}, {"to", e.to}});
  j["id_switch_events"] = events;
  // Recall and RMS by the truth's height above the glass.
  nlohmann::json bands = nlohmann::json::array();
  for (int k = 0; k < track::TrackScore::kHeightBands; ++k) {
    const track::HeightBand& b = s.by_height[static_cast<size_t>(k)];
    const double from = k == 0 ? 0 : track::TrackScore::kHeightBandTopMm[k - 1];
    nlohmann::json band = {{"above_mm", from}, {"tips", b.truths}, {"recall", b.Recall()}, {"rms_3d_mm", b.RmsMm()}};
    if (k + 1 < track::TrackScore::kHeightBands) band["up_to_mm"] = track::TrackScore::kHeightBandTopMm[k];
    bands.push_back(band);
  }
  j["by_height"] = bands;
  if (!r.score_2d.empty()) {
    // The 2D detector alone: per camera, and pooled.
    auto scored = [](const mirror::DetectionScore& d) {
      return nlohmann::json{{"tips", d.truths},         {"detections", d.detections},
                            {"matched", d.matched},     {"recall", d.Recall()},
                            {"precision", d.Precision()}, {"median_error_px", d.MedianErrorPx()}};
    };
    mirror::DetectionScore all;
    nlohmann::json cameras = nlohmann::json::object();
    for (size_t c = 0; c < r.score_2d.size(); ++c) {
      all.Add(r.score_2d[c]);
      cameras[r.cameras[c]] = scored(r.score_2d[c]);
    }
    nlohmann::json d2 = scored(all);
    d2["match_px"] = 6.0;
    d2["cameras"] = cameras;
    d2["missed_by_stage"] = r.missed_2d;
    j["detections_2d"] = d2;
  }
  if (a.oracle_noise_px >= 0) j["oracle_views_noise_px"] = a.oracle_noise_px;
  PrintSummary(j);
  return 0;
}

void AddCommon(CLI::App* cmd, TrackArgs& a) {
  cmd->add_option("session", a.session, "Mirror session directory")->required();
  cmd->add_option("--calibration", a.calibration, "Calibration file (default: the session's calibration.yaml)");
  cmd->add_option("--settings", a.settings, "Settings file (YAML; its \"detector\", \"correspondence\" and \"tracker\" sections, e.g. tracker: touch_mm)");
  cmd->add_option("--oracle-views", a.oracle_noise_px,
                  "Diagnostic: take the 2D tips from groundtruth_cameras.csv with this much noise (px) instead of the "
                  "detector, to measure the 3D stages alone")
      ->check(CLI::NonNegativeNumber);
}

}  // namespace

void AddTrackCommands(CLI::App& app, int& exit_code) {
  auto t = std::make_shared<TrackArgs>();
  CLI::App* track = app.add_subcommand(
      "track", "The multi-camera tracker over a session: 2D fingertips per camera, 3D fingertips by triangulation and "
               "correspondence, tracks with ids and touch/hover; writes tracks.csv, optionally detections.csv and TUIO");
  AddCommon(track, *t);
  track->add_option("--out", t->out, "tracks.csv to write: frame,time_s,id,x_mm,y_mm,z_mm,yaw_deg,pitch_deg,state")->required();
  track->add_option("--detections", t->detections, "detections.csv to write: frame,camera,u,v,yaw_deg,score");
  track->add_option("--tuio", t->tuio, "Send TUIO 1.1 (/tuio/2Dcur and /tuio/3Dcur) to HOST:PORT, e.g. 127.0.0.1:3333");
  track->callback([t, &exit_code] { exit_code = Guarded([&] { return RunTrack(*t); }); });

  auto e = std::make_shared<TrackArgs>();
  CLI::App* eval = app.add_subcommand(
      "eval", "Tracks a session and scores it against its ground truth: recall and precision of the tips seen by two "
              "or more cameras, 3D RMS error, touch/hover accuracy, id switches");
  AddCommon(eval, *e);
  eval->callback([e, &exit_code] { exit_code = Guarded([&] { return RunEval(*e); }); });
}

}  // namespace mt::cli
