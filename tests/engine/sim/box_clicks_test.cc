#include "engine/sim/box_clicks.h"

#include <gtest/gtest.h>

namespace mt::sim {
namespace {

TEST(SimulateClicks, NoiseFreeClicksAreProjectionsAndEnoughForTsai) {
  const Rig rig = MakeRig(RigOptions{});
  const SimBox box = MakeSimBox48(rig.display);
  ClickOptions o;
  o.noise_px = 0;
  const Clicks clicks = SimulateClicks(rig, box, o);
  ASSERT_EQ(clicks.cameras.size(), 3u);
  for (const auto& cam : rig.cameras) {
    const CameraClicks& cc = clicks.cameras.at(cam.name);
    ASSERT_EQ(cc.points.size(), 48u);
    int n = 0, nr = 0;
    for (size_t i = 0; i < 48; ++i) {
      if (cc.points[i]) {
        ++n;
        EXPECT_LT(cv::norm(*cc.points[i] - cam.Project(box.box.points_in_display[i])), 1e-9);
        // a visible mark is on a face turned towards the camera
        const cv::Point3d& p = box.box.points_in_display[i];
        EXPECT_GT(box.normals[i].dot(cam.CenterInDisplay() - cv::Vec3d(p.x, p.y, p.z)), 0);
      }
      if (cc.reflections[i]) {
        ++nr;
        const cv::Point3d& p = box.box.points_in_display[i];
        EXPECT_LT(cv::norm(*cc.reflections[i] - cam.Project(cv::Point3d(p.x, p.y, -p.z))), 1e-9);
      }
    }
    // two faces of 12 marks are visible from a corner; at least one from the middle
    EXPECT_GE(n, 12) << cam.name;
    EXPECT_LE(n, 24) << cam.name;
    EXPECT_GE(nr, 6) << cam.name;
    ASSERT_EQ(cc.display_corners.size(), 4u);
  }
}

TEST(SimulateClicks, NoiseHasTheRequestedSpread) {
  const Rig rig = MakeRig(RigOptions{});
  const SimBox box = MakeSimBox(rig.display, {200, 140, 80}, {250, 170}, 6, 4);
  ClickOptions o;
  o.noise_px = 0.5;
  double sum2 = 0;
  int n = 0;
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    o.seed = seed;
    const Clicks clicks = SimulateClicks(rig, box, o);
    for (const auto& cam : rig.cameras) {
      const CameraClicks& cc = clicks.cameras.at(cam.name);
      for (size_t i = 0; i < cc.points.size(); ++i)
        if (cc.points[i]) {
          const cv::Point2d d = *cc.points[i] - cam.Project(box.box.points_in_display[i]);
          sum2 += d.dot(d);
          n += 2;
        }
    }
  }
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.5, 0.03);  // thousands of samples: +-6%
}

}  // namespace
}  // namespace mt::sim
