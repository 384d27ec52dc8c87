#include "app/cli_hand.h"

#include <chrono>
#include <cstdio>
#include <map>
#include <memory>

#include "app/cli_common.h"
#include "engine/core/error.h"
#include "engine/hand/hand_tracker.h"
#include "engine/hand/tip_score.h"
#include "engine/io/csv.h"
#include "engine/io/depth_camera.h"
#include "engine/io/session.h"
#include "engine/pipeline/settings.h"

namespace mt::cli {

namespace {

struct HandArgs {
  std::string session, out, settings;
  bool live = false;
  std::string live_uri;
  double seconds = 10;
};

// A live depth camera: track until --seconds have passed; fingertips.csv is
// rewritten (atomically) every second so a crash loses at most that.
int RunHandLive(const HandArgs& a) {
  hand::HandOptions options;
  if (!a.settings.empty()) options = pipeline::ReadSettings(a.settings).hand;
  auto camera = OpenDepthCamera(a.live_uri);
  hand::HandTracker tracker(options, camera->intrinsics(), camera->depth_units_mm());
  std::vector<FingertipRow> rows;
  int frames = 0, failed = 0;
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  double last_save = 0;
  while (elapsed() < a.seconds) {
    const DepthFrame f = camera->Read(1000);
    if (!f.ok()) {
      ++failed;
      std::fprintf(stderr, "mirrortrack: warning: %s: %s\n", camera->description().c_str(), f.error.c_str());
      if (failed >= 5) throw InputError(camera->description(), "", "no frames: " + f.error);
      continue;
    }
    const hand::HandResult& r = tracker.Process(f.color, f.depth);
    for (const auto& t : r.tips)
      rows.push_back({frames, hand::kFingers[t.finger], t.px.x, t.px.y, t.point_mm.x, t.point_mm.y, t.point_mm.z});
    ++frames;
    if (elapsed() - last_save >= 1.0) WriteCsvRows(a.out, rows), last_save = elapsed();
  }
  WriteCsvRows(a.out, rows);
  PrintSummary({{"command", "hand"}, {"live", camera->description()}, {"out", a.out}, {"frames", frames},
                {"tips", rows.size()}, {"seconds", elapsed()}});
  return 0;
}

int RunHand(const HandArgs& a) {
  if (a.live) return RunHandLive(a);
  if (a.session.empty()) throw InputError("SESSION", "", "give a depth session directory, or --live for a camera");
  const Session s = OpenSession(a.session);
  if (s.info.kind != SessionKind::kDepth)
    throw InputError(a.session + "/session.json", "kind", "expected a depth session (\"kind\": \"depth\")");
  hand::HandOptions options;
  if (!a.settings.empty()) options = pipeline::ReadSettings(a.settings).hand;
  hand::HandTracker tracker(options, s.info.intrinsics, s.info.depth_units_mm);

  std::vector<FingertipRow> rows;
  int missing = 0, with_hand = 0;
  double tracker_ms = 0;
  // Scored against the session's ground truth when it has some: a tip is
  // found when one of ours lies within 10 px, named right when that one has
  // its name.
  hand::TipScore score;
  std::map<int, std::vector<hand::TrueTip>> truth_by_frame;
  for (const auto& g : s.depth_groundtruth) truth_by_frame[g.frame].push_back({hand::FingerIndex(g.finger), {g.u, g.v}});
  ProgressBar bar("hand");
  for (int f = 0; f < s.info.frames; ++f) {
    bar.Update(f, s.info.frames);
    const DepthFrame frame = LoadDepthFrame(a.session, f);
    if (!frame.ok()) {
      ++missing;
      std::fprintf(stderr, "mirrortrack: warning: %s: frame %d: %s; going on\n", a.session.c_str(), f,
                   frame.error.c_str());
      continue;
    }
    const hand::HandResult& r = tracker.Process(frame.color, frame.depth);
    tracker_ms += r.ms;
    with_hand += !r.tips.empty();
    for (const auto& t : r.tips)
      rows.push_back({f, hand::kFingers[t.finger], t.px.x, t.px.y, t.point_mm.x, t.point_mm.y, t.point_mm.z});
    if (!s.depth_groundtruth.empty()) score.Add(hand::ScoreTips(r.tips, truth_by_frame[f]));
  }
  bar.Update(s.info.frames, s.info.frames);
  const int processed = s.info.frames - missing;
  if (processed == 0) throw InputError(a.session, "", "no readable depth frame: nothing to track");
  WriteCsvRows(a.out, rows);
  nlohmann::json summary = {{"command", "hand"},
                            {"session", a.session},
                            {"out", a.out},
                            {"frames", s.info.frames},
                            {"frames_missing", missing},
                            {"frames_with_hand", with_hand},
                            {"tips", rows.size()},
                            {"tracker_ms_per_frame", tracker_ms / processed}};
  if (score.truths > 0)
    summary["groundtruth"] = {{"tips", score.truths},
                              {"found_within_10px", score.Found()},
                              {"named_right", score.Named()},
                              {"mean_error_px", score.MeanErrorPx()},
                              {"false_tips_per_frame", score.FalsePerFrame()}};
  PrintSummary(summary);
  return 0;
}

}  // namespace

void AddHandCommand(CLI::App& app, int& exit_code) {
  auto a = std::make_shared<HandArgs>();
  CLI::App* cmd = app.add_subcommand(
      "hand",
      "Depth-camera hand tracker over a depth session: each fingertip found, named (thumb..little) and placed in 3D; "
      "writes fingertips.csv and, when the session has ground truth, scores against it");
  cmd->add_option("session", a->session, "Depth session directory (session.json with \"kind\": \"depth\")");
  cmd->add_flag("--live", a->live, "Track a live depth camera through OpenNI2 instead of a session");
  cmd->add_option("--device", a->live_uri, "With --live: the OpenNI2 device URI (default: the first camera)");
  cmd->add_option("--seconds", a->seconds, "With --live: how long to track")->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_option("--out", a->out, "fingertips.csv to write: frame,finger,u,v,x_mm,y_mm,z_mm (depth camera frame)")
      ->required();
  cmd->add_option("--settings", a->settings, "Settings file (YAML; its \"hand\" section)");
  cmd->callback([a, &exit_code] { exit_code = Guarded([&] { return RunHand(*a); }); });
}

}  // namespace mt::cli
