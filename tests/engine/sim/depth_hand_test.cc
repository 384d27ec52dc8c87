#include "engine/sim/depth_hand.h"

#include <gtest/gtest.h>

namespace mt::sim {
namespace {

TEST(DepthHandScene, DepthImageShowsTheHandAtItsDistance) {
  DepthHandOptions o;
  const DepthHandScene scene(o);
  for (double t : {0.0, 1.7, 4.2}) {
    const DepthHandState s = scene.At(t);
    cv::Mat color, depth;
    scene.Render(s, 0, &color, &depth);
    ASSERT_EQ(depth.type(), CV_16UC1);
    ASSERT_EQ(color.size(), o.image_size);
    const cv::Point2d pc = scene.Project(s.palm_centre);
    const uint16_t d = depth.at<uint16_t>(cvRound(pc.y), cvRound(pc.x));
    // the palm's front surface lies about one palm radius before its centre
    EXPECT_NEAR(d, s.palm_centre[2] - 24, 8) << "t=" << t;
    EXPECT_GE(s.palm_centre[2], o.near_mm - 1);
    EXPECT_LE(s.palm_centre[2], o.far_mm + 1);
    for (int i = 0; i < 5; ++i) {
      const cv::Point2d tip = scene.Project(s.tips[i]);
      EXPECT_TRUE(tip.x > 0 && tip.y > 0 && tip.x < o.image_size.width && tip.y < o.image_size.height)
          << kFingerNames[i] << " t=" << t;
      // just inside the tip along the finger there is hand at hand depth
      const cv::Vec3d inside = s.tips[i] - 12.0 * cv::normalize(s.tips[i] - s.palm_centre);
      const cv::Point2d pi = scene.Project(inside);
      const uint16_t di = depth.at<uint16_t>(cvRound(pi.y), cvRound(pi.x));
      if (di != 0) {
        EXPECT_NEAR(di, inside[2], 25) << kFingerNames[i] << " t=" << t;
      }
    }
  }
}

TEST(DepthHandScene, TheFaceIsSkinButFarther) {
  const DepthHandScene scene(DepthHandOptions{});
  const DepthHandState s = scene.At(0.5);
  bool face = false;
  for (const auto& c : s.capsules)
    if (c.part == 4) {
      face = true;
      EXPECT_GT(c.a[2], s.palm_centre[2] + 200);
    }
  EXPECT_TRUE(face);
}

}  // namespace
}  // namespace mt::sim
