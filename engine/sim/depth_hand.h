#pragma once
// A simulated depth + colour camera (pinhole, registered) looking at an open
// right hand 0.4-0.7 m away that turns and moves, in front of the person's
// body and face (skin-coloured, but farther away) and a wall. Ground truth
// per the spec: each fingertip is the end of the finger, its point farthest
// from the palm along the finger.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "engine/io/session.h"
#include "engine/sim/ray_scene.h"

namespace mt::sim {

struct DepthHandOptions {
  cv::Size image_size{320, 240};
  double hfov_deg = 58;            // Kinect/RealSense-like
  double near_mm = 400, far_mm = 700;  // the hand's distance range
  double roll_deg = 35;            // in-plane turning, +-
  double yaw_deg = 20;             // out-of-plane turning, +-
  double depth_noise_mm = 1.0;     // at 0.5 m; grows with distance squared
  double duration_s = 10;
  uint64_t seed = 1;
  void Check() const;
};

inline constexpr std::array<const char*, 5> kFingerNames = {"thumb", "index", "middle", "ring", "little"};

struct DepthHandState {
  std::vector<Capsule> capsules;   // camera frame, mm
  std::array<cv::Vec3d, 5> tips;   // fingertip points (camera frame), thumb..little
  cv::Vec3d palm_centre;
};

class DepthHandScene {
 public:
  explicit DepthHandScene(const DepthHandOptions& options);
  DepthHandState At(double time_s) const;
  // Renders colour (8-bit BGR) and depth (16-bit mm, 0 = no data).
  void Render(const DepthHandState& s, int frame, cv::Mat* color, cv::Mat* depth) const;
  DepthIntrinsics Intrinsics() const { return intr_; }
  cv::Point2d Project(const cv::Vec3d& p) const {
    return {intr_.fx * p[0] / p[2] + intr_.cx, intr_.fy * p[1] / p[2] + intr_.cy};
  }

 private:
  DepthHandOptions options_;
  DepthIntrinsics intr_;
  double phase_[4];
};

}  // namespace mt::sim
