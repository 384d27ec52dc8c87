#include "engine/pipeline/mirror_pipeline.h"

#include <gtest/gtest.h>

#include "engine/sim/rig.h"

namespace mt::pipeline {
namespace {

// A tip only camera 0 sees becomes a sight line for the tracker: through the
// tip, with its knuckle side up the tip's image direction, and a run of the
// frames in a row the camera has shown a lone tip within 8 px of it.
TEST(MirrorPipeline, ALoneTipsSightLineKnowsItsKnuckleSideAndHowLongItWasSeen) {
  const sim::Rig rig = sim::MakeRig(sim::RigOptions{});
  std::vector<std::string> names;
  for (const auto& c : rig.cameras) names.push_back(c.name);
  MirrorPipeline pipe(rig.ToCalibration(), names, MirrorPipelineOptions{});
  const CameraModel& cam = rig.cameras[0];
  auto lone_at = [&](int frame, cv::Point2d px, double yaw_deg) {
    std::vector<std::vector<mirror::Detection>> det(names.size());
    mirror::Detection d;
    d.tip_px = px;
    d.yaw_deg = yaw_deg;
    d.score = 1;
    det[0].push_back(d);
    const MirrorFrameResult& r = pipe.ProcessDetections(frame, frame / 30.0, det);
    EXPECT_EQ(r.lone_tips.size(), 1u);
    return r.lone_tips.empty() ? track::SightLine{} : r.lone_tips[0];
  };
  const cv::Point2d px(320, 240);
  std::vector<int> runs;
  for (int f = 0; f < 3; ++f) runs.push_back(lone_at(f, px + cv::Point2d(2 * f, 0), 90).frames);
  runs.push_back(lone_at(3, px + cv::Point2d(30, 0), 90).frames);  // moved further than 8 px: a new run
  EXPECT_EQ(runs, (std::vector<int>{1, 2, 3, 1}));

  // The line passes through the tip; a point off it on the knuckle side
  // shows up the image direction from the tip: above it for a tip pointing
  // down the image (90 deg), to its left for one pointing right (0 deg).
  for (const auto& [yaw, toward] : {std::pair{90.0, cv::Point2d(0, -1)}, std::pair{0.0, cv::Point2d(-1, 0)}}) {
    const track::SightLine l = lone_at(10, px, yaw);
    EXPECT_NEAR(cv::norm(l.dir), 1, 1e-9);
    EXPECT_NEAR(l.dir.dot(l.knuckle), 0, 1e-9);
    const cv::Vec3d on = l.origin + 300 * l.dir, off = on + 10 * l.knuckle;
    EXPECT_LT(cv::norm(cam.Project(cv::Point3d(on[0], on[1], on[2])) - px), 1e-6);
    const cv::Point2d seen = cam.Project(cv::Point3d(off[0], off[1], off[2])) - px;
    EXPECT_GT(seen.dot(toward), 0.99 * cv::norm(seen)) << "yaw " << yaw << ": " << seen;
  }
}

}  // namespace
}  // namespace mt::pipeline
