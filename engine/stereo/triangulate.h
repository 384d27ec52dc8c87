#pragma once
// Triangulation of one point seen by two or more calibrated cameras: the
// least-squares intersection of the back-projected rays (distortion removed
// through each camera's model), then Gauss-Newton on the reprojection error.

#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "engine/core/camera.h"

namespace mt::stereo {

struct Observation {
  const CameraModel* camera;
  cv::Point2d pixel;
};

struct Triangulated {
  cv::Point3d point_in_display;  // mm
  double rms_px = 0;             // reprojection RMS over the observations
};

// nullopt when fewer than two observations or the rays are (nearly) parallel.
std::optional<Triangulated> Triangulate(const std::vector<Observation>& obs, int refine_iterations = 5);

}  // namespace mt::stereo
