#pragma once
// What moves in the simulated mirror scene: hands with a pointing finger that
// press, slide and hover over the glass, and a person walking past behind
// the display. Everything is a pure function of time and the seed.

#include <cstdint>
#include <vector>

#include "engine/core/display.h"
#include "engine/sim/ray_scene.h"

namespace mt::sim {

struct SceneOptions {
  int hands = 2;               // 1..3 hands, each pointing one finger
  double duration_s = 10;      // length of the motion script
  double finger_radius_mm = 8; // tip radius of the pointing finger
  double finger_length_mm = 75;
  bool person = true;          // a person walking behind the display
  double exposure_swing = 0.08;  // +- relative change of the camera gain
  uint64_t seed = 1;
  void Check() const;
};

// One pointing finger at an instant.
struct FingerState {
  int id = 0;               // stable per hand
  cv::Vec3d tip_centre;     // centre of the fingertip's hemisphere, mm
  cv::Vec3d direction;      // unit, knuckle to tip
  double radius_mm = 8;
  // The fingertip point of the spec: the surface point nearest the glass.
  cv::Vec3d TipPoint() const;
  double YawDeg() const;    // atan2(dy, dx) of the direction in the glass plane
  double PitchDeg() const;  // down into the glass, 0 = parallel
  bool Touching() const { return TipPoint()[2] < 0.5; }
};

struct SceneState {
  double time_s = 0;
  std::vector<Capsule> capsules;  // everything that moves; owner = hand index or -1
  std::vector<FingerState> fingers;
  double gain = 1.0;              // camera exposure multiplier
};

class MirrorScene {
 public:
  MirrorScene(const SceneOptions& options, const DisplayGeometry& display);
  SceneState At(double time_s) const;
  const SceneOptions& options() const { return options_; }

 private:
  struct Key {
    double t;
    double x, y, z;        // fingertip point, mm
    double yaw_deg, pitch_deg;
  };
  SceneOptions options_;
  DisplayGeometry display_;
  std::vector<std::vector<Key>> keys_;  // per hand
  std::vector<cv::Vec3f> skin_;         // per hand
};

}  // namespace mt::sim
