#pragma once
// Simulated clicks of a calibration box: where a careful user would click
// each box point, its mirror image in the glass and the display corners in
// every camera of a rig, with Gaussian click noise. Visibility follows the
// geometry: a mark is clickable when its face turns towards the camera, it
// lies in the image, and (for a reflection) the glass point that mirrors it
// is on the display and not under or behind the box.

#include <cstdint>
#include <vector>

#include "engine/io/box_file.h"
#include "engine/io/clicks_file.h"
#include "engine/sim/rig.h"
#include "engine/sim/ray_scene.h"

namespace mt::sim {

// A box with what the simulator needs beyond the box file: each mark's face
// normal and the solid that can hide marks.
struct SimBox {
  CalibrationBox box;
  std::vector<cv::Vec3d> normals;  // outward normal of each mark's face
  Aabb solid;                      // the box itself, in its own frame (centred, unturned)
  cv::Point2d centre_xy;           // where it stands
  double yaw_deg = 0;              // how it is turned
  // The box's frame from the display frame, for occlusion tests.
  cv::Vec3d ToBoxFrame(const cv::Vec3d& p) const;
};

// A rectangular box of size_mm (x, y, z) standing on the glass with its
// centre at centre_xy, with cols x rows marks on each of
// its four vertical faces. MakeSimBox48() is the shipped box48.
SimBox MakeSimBox(const DisplayGeometry& display, cv::Vec3d size_mm, cv::Point2d centre_xy, int cols, int rows,
                  const std::string& name = "box", double yaw_deg = 0);
SimBox MakeSimBox48(const DisplayGeometry& display);
// The same box at a second marked place: turned 45 deg further and moved off
// centre, so that a camera that saw one face at the first place sees two.
SimBox MakeSimBox48Second(const DisplayGeometry& display);

struct ClickOptions {
  double noise_px = 0.25;       // standard deviation of each click, per axis
  bool reflections = true;      // also click the mirror images
  bool display_corners = true;  // also click the four display corners
  double margin_px = 3;         // marks closer than this to the border are not clicked
  uint64_t seed = 1;
};

Clicks SimulateClicks(const Rig& rig, const SimBox& box, const ClickOptions& options);

}  // namespace mt::sim
