#include "engine/sim/scene.h"

#include <gtest/gtest.h>

namespace mt::sim {
namespace {

TEST(MirrorScene, FingersPressSlideAndHoverOverTheDisplay) {
  SceneOptions o;
  o.hands = 3;
  o.duration_s = 20;
  const DisplayGeometry d;
  const MirrorScene scene(o, d);
  int touching = 0, hovering = 0;
  for (double t = 0; t < 20; t += 1.0 / 30) {
    const SceneState s = scene.At(t);
    ASSERT_EQ(s.fingers.size(), 3u);
    for (const auto& f : s.fingers) {
      const cv::Vec3d tip = f.TipPoint();
      EXPECT_GE(tip[2], -1e-9);           // never through the glass
      EXPECT_TRUE(d.Contains(tip[0], tip[1])) << tip;
      EXPECT_GT(f.PitchDeg(), 30);        // pointing down at the glass
      EXPECT_LT(f.PitchDeg(), 65);
      EXPECT_NEAR(cv::norm(f.direction), 1.0, 1e-12);
      (f.Touching() ? touching : hovering)++;
    }
    EXPECT_GT(s.gain, 0.8);
    EXPECT_LT(s.gain, 1.2);
  }
  // both touches and hovers happen, in proportions a session can test
  EXPECT_GT(touching, 300);
  EXPECT_GT(hovering, 300);
}

TEST(MirrorScene, SameSeedSameMotion) {
  SceneOptions o;
  o.seed = 4;
  const MirrorScene a(o, DisplayGeometry{}), b(o, DisplayGeometry{});
  o.seed = 5;
  const MirrorScene c(o, DisplayGeometry{});
  EXPECT_EQ(a.At(3.3).fingers[0].tip_centre, b.At(3.3).fingers[0].tip_centre);
  EXPECT_NE(a.At(3.3).fingers[0].tip_centre, c.At(3.3).fingers[0].tip_centre);
}

}  // namespace
}  // namespace mt::sim
