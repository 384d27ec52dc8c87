// The 3D stack (correspondence, triangulation, tracking, touch/hover) fed
// with where the ground truth says each camera sees each tip (plus click-like
// noise): what it does when the 2D detections are right.
#include <cstdio>
#include <map>
#include <random>

#include <gtest/gtest.h>

#include "engine/io/session.h"
#include "engine/sim/session_writer.h"
#include "engine/stereo/correspondence.h"
#include "engine/track/tracker.h"
#include "tests/support/temp_dir.h"

namespace mt {
namespace {

struct StackScore {
  int truths = 0, found = 0, reported = 0, matched_reports = 0, touch_right = 0, touch_scored = 0, id_switches = 0;
  double se = 0;
  double yaw_err_sum = 0;
  int yaw_n = 0;
};

StackScore RunStack(const std::string& dir, double noise_px, uint64_t seed) {
  Session s = OpenSession(dir);
  std::vector<const CameraModel*> cams;
  for (const auto& name : s.info.cameras) cams.push_back(&s.calibration->Find(name)->model);
  track::FingertipTracker tracker;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0, noise_px);
  std::map<int, int> truth_to_track;
  StackScore sc;
  for (int f = 0; f < s.info.frames; ++f) {
    std::vector<std::vector<stereo::ViewDetection>> det(cams.size());
    std::map<int, int> views;  // gt id -> unhidden views
    std::map<int, GroundTruthTipRow> gt;
    for (const auto& g : s.groundtruth)
      if (g.frame == f) gt[g.id] = g;
    for (const auto& v : s.groundtruth_views) {
      if (v.frame != f || v.hidden) continue;
      const size_t c = std::find(s.info.cameras.begin(), s.info.cameras.end(), v.camera) - s.info.cameras.begin();
      if (!cams[c]->InImage({v.u, v.v})) continue;
      const auto& g = gt[v.id];
      const double yaw = g.yaw_deg * CV_PI / 180, pitch = g.pitch_deg * CV_PI / 180;
      const cv::Point3d tip(g.x_mm, g.y_mm, g.z_mm);
      const cv::Point3d dir(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), -std::sin(pitch));
      const cv::Point2d a = cams[c]->Project(tip - 20 * dir), b = cams[c]->Project(tip);
      det[c].push_back({{v.u + noise(rng), v.v + noise(rng)}, std::atan2(b.y - a.y, b.x - a.x) * 180 / CV_PI, 1});
      ++views[v.id];
    }
    const double t = f / s.info.fps;
    const auto tips = stereo::Correspond(cams, det, s.calibration->display, tracker.Predict(t), {});
    const auto tracks = tracker.Update(t, tips);
    sc.reported += static_cast<int>(tracks.size());
    std::vector<char> used(tracks.size(), 0);
    for (const auto& [id, g] : gt) {
      if (views[id] < 2) continue;
      ++sc.truths;
      int best = -1;
      double bd = 10.0;
      for (size_t k = 0; k < tracks.size(); ++k) {
        double d = cv::norm(cv::Vec3d(tracks[k].position - cv::Point3d(g.x_mm, g.y_mm, g.z_mm)));
        if (!used[k] && d < bd) bd = d, best = static_cast<int>(k);
      }
      if (best < 0) continue;
      used[best] = 1;
      ++sc.found;
      sc.se += bd * bd;
      if (std::abs(g.z_mm - 3.0) > 1.5) {
        ++sc.touch_scored;
        sc.touch_right += tracks[best].touching == (g.z_mm <= 3.0);
      }
      if (tracks[best].has_direction) {
        double d = std::abs(std::fmod(tracks[best].yaw_deg - g.yaw_deg + 540.0, 360.0) - 180.0);
        sc.yaw_err_sum += d, ++sc.yaw_n;
      }
      auto it = truth_to_track.find(id);
      if (it != truth_to_track.end() && it->second != tracks[best].id) ++sc.id_switches;
      truth_to_track[id] = tracks[best].id;
    }
    for (char u : used) sc.matched_reports += u;
  }
  return sc;
}

TEST(TrackingStack, GroundTruthViewsGiveTracksWithin2mm) {
  const auto dir = (testing::TempDir() / "s").string();
  sim::MirrorSessionOptions o;
  o.frames = 150;
  o.seed = 4;
  sim::WriteMirrorSession(dir, o);
  const StackScore s = RunStack(dir, 0.5, 7);
  const double rms = std::sqrt(s.se / std::max(1, s.found));
  std::printf("3D stack on ground-truth views (0.5 px noise): recall %.3f precision %.3f 3D RMS %.2f mm touch right %.3f "
              "id switches %d, yaw error %.1f deg\n",
              double(s.found) / s.truths, double(s.matched_reports) / std::max(1, s.reported), rms,
              double(s.touch_right) / std::max(1, s.touch_scored), s.id_switches, s.yaw_err_sum / std::max(1, s.yaw_n));
  EXPECT_GE(double(s.found) / s.truths, 0.97);
  EXPECT_GE(double(s.matched_reports) / s.reported, 0.97);
  EXPECT_LE(rms, 2.0);
  EXPECT_GE(double(s.touch_right) / s.touch_scored, 0.98);
  EXPECT_LE(s.id_switches, 1);
}

}  // namespace
}  // namespace mt
