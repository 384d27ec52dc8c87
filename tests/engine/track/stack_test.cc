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
#include "engine/track/track_score.h"
#include "engine/track/tracker.h"
#include "tests/support/temp_dir.h"

namespace mt {
namespace {

struct StackResult {
  track::TrackScore score;
  double yaw_err_sum = 0;
  int yaw_n = 0;
};

StackResult RunStack(const std::string& dir, double noise_px, uint64_t seed) {
  Session s = OpenSession(dir);
  std::vector<const CameraModel*> cams;
  for (const auto& name : s.info.cameras) cams.push_back(&s.calibration->Find(name)->model);
  track::FingertipTracker tracker;
  track::TrackScorer scorer(s.groundtruth, s.groundtruth_views);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0, noise_px);
  StackResult out;
  for (int f = 0; f < s.info.frames; ++f) {
    std::vector<std::vector<stereo::ViewDetection>> det(cams.size());
    std::map<int, GroundTruthTipRow> gt;
    for (const auto& g : s.groundtruth)
      if (g.frame == f) gt[g.id] = g;
    for (const auto& v : s.groundtruth_views) {
      if (v.frame != f || v.hidden) continue;
      const size_t c = std::find(s.info.cameras.begin(), s.info.cameras.end(), v.camera) - s.info.cameras.begin();
      const auto& g = gt[v.id];
      const double image_yaw = track::ImageYawDeg(*cams[c], {g.x_mm, g.y_mm, g.z_mm}, track::DirectionFromAngles(g.yaw_deg, g.pitch_deg));
      det[c].push_back({{v.u + noise(rng), v.v + noise(rng)}, image_yaw, 1});
    }
    const double t = f / s.info.fps;
    const auto tracks = tracker.Update(t, stereo::Correspond(cams, det, s.calibration->display, tracker.Predict(t), {}));
    scorer.Add(f, 1.0 / s.info.fps, tracks);
    // The tracked direction against the truth's, for every track near a tip.
    for (const auto& tr : tracks)
      for (const auto& [id, g] : gt)
        if (tr.has_direction && cv::norm(cv::Vec3d(tr.position - cv::Point3d(g.x_mm, g.y_mm, g.z_mm))) < 10) {
          out.yaw_err_sum += std::abs(std::fmod(tr.yaw_deg - g.yaw_deg + 540.0, 360.0) - 180.0);
          ++out.yaw_n;
        }
  }
  out.score = scorer.score();
  return out;
}

TEST(TrackingStack, GroundTruthViewsGiveTracksWithin2mm) {
  const auto dir = (testing::TempDir() / "s").string();
  sim::MirrorSessionOptions o;
  o.frames = 150;
  o.seed = 4;
  sim::WriteMirrorSession(dir, o);
  const StackResult r = RunStack(dir, 0.5, 7);
  const track::TrackScore& s = r.score;
  std::printf("3D stack on ground-truth views (0.5 px noise): recall %.3f precision %.3f 3D RMS %.2f mm touch right %.3f "
              "id switches %d, yaw error %.1f deg\n",
              s.Recall(), s.Precision(), s.RmsMm(), s.TouchAccuracy(), s.id_switches, r.yaw_err_sum / std::max(1, r.yaw_n));
  EXPECT_GE(s.Recall(), 0.97);
  EXPECT_GE(s.Precision(), 0.97);
  EXPECT_LE(s.RmsMm(), 2.0);
  EXPECT_GE(s.TouchAccuracy(), 0.98);
  EXPECT_LE(s.id_switches, 1);
  EXPECT_LT(r.yaw_err_sum / std::max(1, r.yaw_n), 5.0);
}

}  // namespace
}  // namespace mt
