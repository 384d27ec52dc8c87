#include "engine/mirror/mirror_geometry.h"

#include <gtest/gtest.h>

#include "engine/sim/rig.h"

namespace mt::mirror {
namespace {

TEST(MirrorGeometry, TipAndReflectionGiveTheTipFromOneCamera) {
  sim::Rig rig = sim::MakeRig(sim::RigOptions{});
  for (const CameraModel& cam : rig.cameras) {
    MirrorGeometry g(cam, rig.display);
    for (double z : {0.0, 3.0, 25.0}) {
      cv::Point3d tip(260, 160, z);
      auto m = g.Triangulate(cam.Project(tip), cam.Project(cv::Point3d(tip.x, tip.y, -tip.z)));
      ASSERT_TRUE(m.has_value());
      // Exact projections through the same (distorted) model: the rays meet.
      EXPECT_LT(cv::norm(cv::Vec3d(m->point_in_display - tip)), 1e-6) << cam.name << " z " << z;
      EXPECT_LT(m->ray_gap_mm, 1e-6);
    }
  }
}

TEST(MirrorGeometry, VolumePointFindsATipHoveringWhereTheRayMissesTheGlass) {
  sim::Rig rig = sim::MakeRig(sim::RigOptions{});
  for (const CameraModel& cam : rig.cameras) {
    MirrorGeometry g(cam, rig.display);
    const cv::Vec3d c = cam.CenterInDisplay();
    // Over the display, 35 mm up, as far from this camera as the display goes.
    const cv::Point3d tip(c[0] < 260 ? 500 : 20, c[1] < 160 ? 310 : 15, 35);
    const cv::Point2d px = cam.Project(tip);
    const auto glass = g.GlassPoint(px);
    EXPECT_TRUE(!glass || !rig.display.Contains(glass->x, glass->y, 15)) << cam.name << ": the ray misses the display's glass";
    const auto v = g.VolumePoint(px, 40, 15);
    ASSERT_TRUE(v) << cam.name;
    EXPECT_GE(v->z, 0);
    EXPECT_LE(v->z, 40 + 1e-9);
    EXPECT_TRUE(rig.display.Contains(v->x, v->y, 15 + 1e-9));
    EXPECT_LT(cv::norm(cam.Project(*v) - px), 1e-3) << "on the ray (undistortion iterates)";
    // A ray high over everything misses the volume.
    EXPECT_FALSE(g.VolumePoint(cam.Project(cv::Point3d(tip.x, tip.y, 400)), 40, 15)) << cam.name;
  }
}

TEST(MirrorGeometry, GlassPointAndMirrorDirection) {
  sim::Rig rig = sim::MakeRig(sim::RigOptions{});
  const CameraModel& cam = rig.cameras[0];
  MirrorGeometry g(cam, rig.display);
  cv::Point3d foot(300, 120, 0);
  auto p = g.GlassPoint(cam.Project(foot));
  ASSERT_TRUE(p.has_value());
  EXPECT_LT(cv::norm(cv::Vec3d(*p - foot)), 1e-6);
  // Straight down at the foot, in the image: the direction from a point above it to it.
  cv::Point2d a = cam.Project(cv::Point3d(foot.x, foot.y, 20)), b = cam.Project(foot);
  double expected = std::atan((b - a).x / (b - a).y) * 180 / CV_PI;
  EXPECT_NEAR(g.MirrorDirectionDeg(b), expected, 0.5);
  // Rays above the horizon never reach the glass.
  EXPECT_FALSE(g.GlassPoint({320, 0}).has_value());
  EXPECT_GT(g.PxPerMm(foot), 0.5);
}

}  // namespace
}  // namespace mt::mirror
