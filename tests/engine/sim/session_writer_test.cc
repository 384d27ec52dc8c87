#include "engine/sim/session_writer.h"

#include <gtest/gtest.h>

#include "engine/io/session.h"
#include "tests/support/temp_dir.h"

namespace mt::sim {
namespace {

// The acceptance check of the foundation: a simulated session loads, and its
// per-camera ground truth is the projection of the scene's tips through the
// session's own calibration.
TEST(WriteMirrorSession, GroundTruthAgreesWithTheCalibration) {
  const std::string dir = (mt::testing::TempDir() / "s").string();
  MirrorSessionOptions o;
  o.frames = 8;
  o.seed = 5;
  o.scene.hands = 3;
  const SimSessionSummary sum = WriteMirrorSession(dir, o);
  EXPECT_EQ(sum.frames, 8);
  const Session s = OpenSession(dir);
  ASSERT_TRUE(s.calibration.has_value());
  ASSERT_TRUE(s.has_groundtruth);
  EXPECT_EQ(s.info.frames, 8);
  EXPECT_EQ(s.info.cameras.size(), 3u);
  EXPECT_EQ(s.groundtruth.size(), 8u * 3);
  EXPECT_EQ(s.groundtruth_views.size(), 8u * 3 * 3);
  int visible = 0;
  for (const auto& v : s.groundtruth_views) {
    const GroundTruthTipRow* tip = nullptr;
    for (const auto& g : s.groundtruth)
      if (g.frame == v.frame && g.id == v.id) tip = &g;
    ASSERT_NE(tip, nullptr);
    const CameraCalibration* cam = s.calibration->Find(v.camera);
    ASSERT_NE(cam, nullptr);
    const cv::Point3d p(tip->x_mm, tip->y_mm, tip->z_mm);
    if (cam->model.ToCamera(p)[2] <= 1) continue;
    const cv::Point2d px = cam->model.Project(p);
    // through the written (text) calibration the projection agrees to 1e-4 px
    EXPECT_LT(cv::norm(px - cv::Point2d(v.u, v.v)), 1e-4);
    visible += !v.hidden;
    EXPECT_GE(tip->z_mm, -1e-9);
    EXPECT_EQ(tip->touching, tip->z_mm < 0.5);
  }
  EXPECT_GT(visible, 0);
  // every frame image is there and readable
  for (int f = 0; f < 8; ++f)
    for (const auto& c : s.info.cameras) EXPECT_TRUE(LoadMirrorFrame(dir, c, f, 30).ok());
}

TEST(WriteMirrorSession, DeterministicForASeed) {
  const auto root = mt::testing::TempDir();
  MirrorSessionOptions o;
  o.frames = 2;
  o.seed = 9;
  WriteMirrorSession((root / "a").string(), o);
  WriteMirrorSession((root / "b").string(), o);
  for (const char* cam : {"cam0", "cam1", "cam2"}) {
    const Frame a = LoadMirrorFrame((root / "a").string(), cam, 1, 30);
    const Frame b = LoadMirrorFrame((root / "b").string(), cam, 1, 30);
    EXPECT_EQ(cv::norm(a.image, b.image, cv::NORM_INF), 0) << cam;
  }
}

TEST(WriteDepthSession, WritesSpecSessionWithFiveNamedTips) {
  const std::string dir = (mt::testing::TempDir() / "d").string();
  DepthSessionOptions o;
  o.frames = 3;
  WriteDepthSession(dir, o);
  const Session s = OpenSession(dir);
  EXPECT_EQ(s.info.kind, SessionKind::kDepth);
  EXPECT_GT(s.info.intrinsics.fx, 0);
  ASSERT_EQ(s.depth_groundtruth.size(), 15u);
  EXPECT_EQ(s.depth_groundtruth[0].finger, "thumb");
  EXPECT_EQ(s.depth_groundtruth[4].finger, "little");
  const DepthFrame f = LoadDepthFrame(dir, 2);
  ASSERT_TRUE(f.ok());
  EXPECT_EQ(f.depth.size(), cv::Size(320, 240));
  EXPECT_EQ(f.color.size(), cv::Size(320, 240));
}

}  // namespace
}  // namespace mt::sim
