#include "engine/sim/sim_source.h"

#include <gtest/gtest.h>

namespace mt::sim {
namespace {

TEST(SimSource, RendersFrameSetsOfEveryCameraAndSeeks) {
  SimSourceOptions o;
  o.loop_frames = 10;
  SimSource src(o);
  EXPECT_EQ(src.CameraNames(), (std::vector<std::string>{"cam0", "cam1", "cam2"}));
  EXPECT_EQ(src.FrameCount(), 10);
  const auto a = src.Next();
  ASSERT_TRUE(a.has_value());
  ASSERT_EQ(a->frames.size(), 3u);
  for (const auto& f : a->frames) {
    ASSERT_TRUE(f.ok());
    EXPECT_EQ(f.image.size(), cv::Size(640, 480));
    EXPECT_EQ(f.image.type(), CV_8UC3);
  }
  ASSERT_TRUE(src.Seek(0));
  const auto b = src.Next();
  EXPECT_EQ(cv::norm(a->frames[1].image, b->frames[1].image, cv::NORM_INF), 0);  // deterministic
  EXPECT_FALSE(src.Seek(10));
  ASSERT_TRUE(src.Seek(9));
  src.Next();
  EXPECT_EQ(src.Next()->index, 0);  // loops
}

}  // namespace
}  // namespace mt::sim
