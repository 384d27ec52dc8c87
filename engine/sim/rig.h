#pragma once
// The simulated rig: a display in the glass plane z = 0 and three or more
// webcams at a very low angle around it, with realistic webcam intrinsics and
// mild OpenCV distortion. Deterministic for a seed.

#include <cstdint>
#include <vector>

#include "engine/core/camera.h"
#include "engine/core/display.h"
#include "engine/io/calibration_file.h"

namespace mt::sim {

struct RigOptions {
  DisplayGeometry display;        // active area, mm
  int cameras = 3;                // >= 2; placed around the display
  cv::Size image_size{640, 480};
  double height_mm = 32;          // camera centre above the glass
  double outside_mm = 70;         // how far outside the display edge the cameras stand
  double hfov_deg = 62;           // horizontal field of view (webcam-like)
  double k1 = -0.06, k2 = 0.015;  // radial distortion
  double jitter = 1.0;            // 0 = exact nominal placement; 1 = seeded variation
  uint64_t seed = 1;

  void Check() const;  // throws std::invalid_argument on nonsense
};

struct Rig {
  DisplayGeometry display;
  std::vector<CameraModel> cameras;
  Calibration ToCalibration() const;
};

Rig MakeRig(const RigOptions& options);

}  // namespace mt::sim
