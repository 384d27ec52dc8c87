#pragma once
// The least-squares plane through 3D points (mm): its centroid, a frame
// whose first two rows span the plane and whose third is the normal, and the
// RMS distance of the points from it.

#include <vector>

#include <opencv2/core.hpp>

namespace mt {

struct PlaneFit {
  cv::Vec3d centroid{0, 0, 0};
  cv::Matx33d plane_from_world = cv::Matx33d::eye();  // right-handed; row 2 is the normal
  double rms_mm = 0;                                 // 0 for fewer than 4 points
};

PlaneFit FitPlane(const std::vector<cv::Point3d>& points);

}  // namespace mt
