#include "engine/sim/rig.h"

#include <gtest/gtest.h>

namespace mt::sim {
namespace {

TEST(MakeRig, CamerasStandLowOutsideTheDisplayAndSeeIt) {
  RigOptions o;
  const Rig rig = MakeRig(o);
  ASSERT_EQ(rig.cameras.size(), 3u);
  for (const auto& c : rig.cameras) {
    const cv::Vec3d centre = c.CenterInDisplay();
    EXPECT_NEAR(centre[2], o.height_mm, 5.0 + 1e-9) << c.name;
    EXPECT_FALSE(rig.display.Contains(centre[0], centre[1])) << c.name;
    // the display centre and a touch point near it are in view
    const cv::Point2d px = c.Project(cv::Point3d(rig.display.width_mm / 2, rig.display.height_mm / 2, 0));
    EXPECT_TRUE(c.InImage(px, 20)) << c.name << " " << px;
    // very low angle: the optical axis dips less than 15 degrees below horizontal
    const cv::Vec3d axis = c.cam_from_display_R.t() * cv::Vec3d(0, 0, 1);
    EXPECT_LT(std::asin(-axis[2]) * 180 / CV_PI, 15.0);
    EXPECT_GT(-axis[2], 0.0);
  }
}

TEST(MakeRig, DeterministicForASeed) {
  RigOptions o;
  o.seed = 42;
  const Rig a = MakeRig(o), b = MakeRig(o);
  o.seed = 43;
  const Rig c = MakeRig(o);
  for (size_t i = 0; i < a.cameras.size(); ++i) {
    EXPECT_EQ(a.cameras[i].camera_matrix, b.cameras[i].camera_matrix);
    EXPECT_EQ(a.cameras[i].cam_from_display_t, b.cameras[i].cam_from_display_t);
    EXPECT_NE(a.cameras[i].cam_from_display_t, c.cameras[i].cam_from_display_t);
  }
}

TEST(MakeRig, RejectsNonsense) {
  RigOptions o;
  o.cameras = 1;
  EXPECT_THROW(MakeRig(o), std::invalid_argument);
  o = RigOptions{};
  o.height_mm = -3;
  EXPECT_THROW(MakeRig(o), std::invalid_argument);
}

TEST(MakeRig, MoreCamerasAreSpreadAround) {
  RigOptions o;
  o.cameras = 5;
  const Rig rig = MakeRig(o);
  ASSERT_EQ(rig.cameras.size(), 5u);
  for (size_t i = 0; i < rig.cameras.size(); ++i)
    for (size_t j = i + 1; j < rig.cameras.size(); ++j)
      EXPECT_GT(cv::norm(rig.cameras[i].CenterInDisplay() - rig.cameras[j].CenterInDisplay()), 100.0);
}

}  // namespace
}  // namespace mt::sim
