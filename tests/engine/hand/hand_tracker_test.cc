// The hand tracker on simulated depth sessions with exact ground truth and on
// real depth frames (RealSense SR305, NYU).
#include "engine/hand/hand_tracker.h"
#include "engine/hand/tip_score.h"

#include <cstdio>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "engine/sim/depth_hand.h"

namespace mt::hand {
namespace {

TipScore RunSim(const sim::DepthHandOptions& o, int frames, HandOptions options = {}) {
  sim::DepthHandScene scene(o);
  HandTracker tracker(options, scene.Intrinsics(), 1.0);
  TipScore s;
  for (int f = 0; f < frames; ++f) {
    sim::DepthHandState st = scene.At(f / 30.0);
    cv::Mat color, depth;
    scene.Render(st, f, &color, &depth);
    const HandResult& r = tracker.Process(color, depth);
    std::vector<TrueTip> truth;
    for (int k = 0; k < 5; ++k) {
      const cv::Point2d t = scene.Project(st.tips[k]);
      if (t.x >= 0 && t.y >= 0 && t.x < color.cols && t.y < color.rows) truth.push_back({k, t});
    }
    s.Add(ScoreTips(r.tips, truth));
  }
  return s;
}

TEST(HandTracker, SimulatedDepthSessions) {
  TipScore total;
  for (uint64_t seed : {1, 2, 3, 4}) {
    sim::DepthHandOptions o;
    o.seed = seed;
    const TipScore s = RunSim(o, 300);
    std::printf("seed %d: found %.3f named %.3f mean error %.2f px false %.2f/frame\n", static_cast<int>(seed),
                s.Found(), s.Named(), s.MeanErrorPx(), s.FalsePerFrame());
    total.Add(s);
  }
  std::printf("all: found %.3f named %.3f mean error %.2f px false %.2f/frame\n", total.Found(), total.Named(),
              total.MeanErrorPx(), total.FalsePerFrame());
  EXPECT_GE(total.Found(), 0.95);
  EXPECT_GE(total.Named(), 0.95);
  EXPECT_LE(total.MeanErrorPx(), 3.0);
  EXPECT_LE(total.FalsePerFrame(), 0.2);
}

}  // namespace
}  // namespace mt::hand

namespace mt::hand {
namespace {

std::string Data(const std::string& p) { return std::string(MT_SHARED_DATA_DIR) + "/" + p; }

// One frame on its own (no history): the tracker's raw tips.
const HandResult& OneFrame(HandTracker& t, const cv::Mat& depth) {
  t.Reset();
  return t.Process(cv::Mat(), depth);
}

TEST(HandTrackerRealDepth, RealSenseOpenHandHasFiveTips) {
  // SR305: 0.125 mm per unit, f 476.007 px, centre (313.683, 242.755) (PROVENANCE).
  HandTracker t(HandOptions{}, DepthIntrinsics{476.007, 476.007, 313.683, 242.755}, 0.125);
  for (int f : {30, 50, 70, 90, 110, 130, 150, 170}) {
    cv::Mat depth = cv::imread(Data("realsense_sr305_hand_depth/20210326-230536/" + std::to_string(f) + ".png"),
                               cv::IMREAD_UNCHANGED);
    ASSERT_EQ(depth.type(), CV_16U);
    const HandResult& r = OneFrame(t, depth);
    EXPECT_EQ(r.raw_tips_px.size(), 5u) << "frame " << f;
    EXPECT_GT(r.near_mm, 400);  // the hand, not the few speckle pixels at 328-362 mm
    EXPECT_LT(r.near_mm, 700);
    // Five named, all different, 3D in front of the camera at the hand's depth.
    ASSERT_EQ(r.tips.size(), 5u);
    for (const auto& tip : r.tips) {
      EXPECT_GT(tip.point_mm.z, 400);
      EXPECT_LT(tip.point_mm.z, 750);
    }
  }
}

TEST(HandTrackerRealDepth, NyuFrameTipsWithinTenPixels) {
  cv::Mat packed = cv::imread(Data("nyu_hand_pose_test_frame1/depth_1_0000001.png"), cv::IMREAD_COLOR);
  ASSERT_FALSE(packed.empty());
  cv::Mat depth(packed.size(), CV_16U);
  for (int y = 0; y < packed.rows; ++y)
    for (int x = 0; x < packed.cols; ++x) {
      const cv::Vec3b& p = packed.at<cv::Vec3b>(y, x);  // B, G, R; depth = G * 256 + B (mm)
      depth.at<uint16_t>(y, x) = static_cast<uint16_t>(p[1] * 256 + p[0]);
    }
  // NYU's Kinect: f 588.03 px, centre (320, 240).
  HandTracker t(HandOptions{}, DepthIntrinsics{588.03, 587.07, 320, 240}, 1.0);
  const HandResult& r = OneFrame(t, depth);
  struct Truth {
    const char* finger;
    cv::Point2d px;
  };
  const Truth truth[] = {{"little", {169.221, 199.638}},
                         {"ring", {201.866, 178.164}},
                         {"middle", {223.877, 167.132}},
                         {"index", {251.366, 181.044}},
                         {"thumb", {259.781, 248.899}}};
  ASSERT_EQ(r.tips.size(), 5u);
  for (const auto& g : truth) {
    double best = 1e9;
    std::string name;
    for (const auto& tip : r.tips) {
      double d = cv::norm(tip.px - g.px);
      if (d < best) best = d, name = kFingers[tip.finger];
    }
    std::printf("NYU %s: nearest tip %.1f px (%s)\n", g.finger, best, name.c_str());
    EXPECT_LE(best, 10.0) << g.finger;
    EXPECT_EQ(name, g.finger);
  }
  // Without the thumb (a stricter palm distance drops its short tip), the
  // four others are still named by their order around the palm.
  HandOptions strict;
  strict.tip_min_palm_dist = 1.45;
  HandTracker t4(strict, DepthIntrinsics{588.03, 587.07, 320, 240}, 1.0);
  const HandResult& r4 = OneFrame(t4, depth);
  ASSERT_EQ(r4.tips.size(), 4u);
  for (const auto& tip : r4.tips) {
    const Truth* nearest = &truth[0];
    for (const auto& g : truth)
      if (cv::norm(tip.px - g.px) < cv::norm(tip.px - nearest->px)) nearest = &g;
    EXPECT_STREQ(kFingers[tip.finger], nearest->finger);
  }
}

}  // namespace
}  // namespace mt::hand
