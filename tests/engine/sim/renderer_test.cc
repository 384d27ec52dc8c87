#include "engine/sim/renderer.h"

#include <gtest/gtest.h>

namespace mt::sim {
namespace {

struct World {
  Rig rig = MakeRig(RigOptions{});
  RenderOptions ro;
  World() {
    ro.noise_sigma_dn = 0;
    ro.blur_sigma_px = 0;
  }
};

TEST(MirrorRenderer, SameSeedSameImage) {
  RigOptions o;
  const Rig rig = MakeRig(o);
  const MirrorRenderer r(rig, RenderOptions{});
  const MirrorScene scene(SceneOptions{}, rig.display);
  const SceneState s = scene.At(1.0);
  const cv::Mat a = r.Render(0, s, 30), b = r.Render(0, s, 30), c = r.Render(0, s, 31);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0);
  EXPECT_GT(cv::norm(a, c, cv::NORM_L1), 0);  // only noise differs between frames
  EXPECT_LT(cv::norm(a, c, cv::NORM_L1) / a.total(), 10.0);
}

// Ground truth and pixels agree: where the ground truth says a visible tip
// is, the finger is drawn just above it, and while it touches, its mirror
// image just below it.
TEST(MirrorRenderer, FingerAndReflectionMeetAtTheTouchPoint) {
  World w;
  const MirrorRenderer r(w.rig, w.ro);
  SceneOptions so;
  so.hands = 1;
  so.person = false;
  // a finger touching the glass at a known place
  SceneState s;
  FingerState f;
  f.id = 0;
  f.radius_mm = 8;
  const double pitch = 45 * CV_PI / 180;
  f.direction = cv::Vec3d(0, std::cos(pitch), -std::sin(pitch));
  f.tip_centre = cv::Vec3d(260, 170, 8);
  s.fingers.push_back(f);
  s.capsules.push_back(Capsule{f.tip_centre - 75.0 * f.direction, f.tip_centre, 8, {0.45f, 0.55f, 0.8f}, 0, 0});
  SceneState empty;
  int checked = 0;
  for (int cam = 0; cam < 3; ++cam) {
    const std::vector<TipView> views = r.Views(cam, s);
    ASSERT_EQ(views.size(), 1u);
    if (views[0].hidden) continue;
    const cv::Mat with = r.Render(cam, s, 0), without = r.Render(cam, empty, 0);
    const cv::Point p(cvRound(views[0].pixel.x), cvRound(views[0].pixel.y));
    const auto diff = [&](int dx, int dy) {
      const cv::Vec3b a = with.at<cv::Vec3b>(p.y + dy, p.x + dx), b = without.at<cv::Vec3b>(p.y + dy, p.x + dx);
      return std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]);
    };
    // noise-free renders: any difference at all is the finger or its image
    EXPECT_GT(diff(0, -3), 30) << "finger above the tip, cam" << cam;
    EXPECT_GT(diff(0, +3), 8) << "reflection below the tip, cam" << cam;
    const int side = p.x > with.cols / 2 ? -150 : 150;
    EXPECT_EQ(diff(side, 0), 0) << "far beside the finger nothing changes, cam" << cam;
    ++checked;
  }
  EXPECT_GE(checked, 2);
}

TEST(MirrorRenderer, HiddenWhenAnotherObjectIsInTheWay) {
  World w;
  const MirrorRenderer r(w.rig, w.ro);
  const CameraModel& cam = w.rig.cameras[0];
  SceneState s;
  FingerState f;
  f.id = 0;
  f.direction = cv::Vec3d(0, 0.7071, -0.7071);
  f.tip_centre = cv::Vec3d(260, 170, 8);
  s.fingers.push_back(f);
  s.capsules.push_back(Capsule{f.tip_centre - 75.0 * f.direction, f.tip_centre, 8, {}, 0, 0});
  EXPECT_FALSE(r.Views(0, s)[0].hidden);
  // a second hand's arm halfway between camera 0 and the tip
  const cv::Vec3d mid = 0.5 * (cam.CenterInDisplay() + f.TipPoint());
  s.capsules.push_back(Capsule{mid - cv::Vec3d(0, 0, 30), mid + cv::Vec3d(0, 0, 30), 15, {}, 1, 2});
  EXPECT_TRUE(r.Views(0, s)[0].hidden);
}

}  // namespace
}  // namespace mt::sim
