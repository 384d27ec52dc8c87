#include "engine/mirror/mirror_geometry.h"

#include <cmath>

namespace mt::mirror {

MirrorGeometry::MirrorGeometry(CameraModel camera, DisplayGeometry display)
    : camera_(std::move(camera)), display_(display), center_(camera_.CenterInDisplay()) {
  const int cols = camera_.image_size.width / kTableStepPx + 1, rows = camera_.image_size.height / kTableStepPx + 1;
  mirror_deg_.create(rows, cols);
  depression_rad_.create(rows, cols);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      cv::Point2d px(c * kTableStepPx, r * kTableStepPx);
      mirror_deg_(r, c) = static_cast<float>(MirrorDirectionDeg(px));
      depression_rad_(r, c) = static_cast<float>(DepressionRad(px));
    }
}

std::optional<MirrorPoint> MirrorGeometry::Triangulate(const cv::Point2d& finger_px,
                                                       const cv::Point2d& reflection_px) const {
  // Ray 1 from the camera through the finger; ray 2 from the mirrored camera
  // along the mirrored ray through the reflection. Midpoint of closest approach.
  cv::Vec3d c1 = center_, d1 = camera_.RayInDisplay(finger_px);
  cv::Vec3d c2(center_[0], center_[1], -center_[2]);
  cv::Vec3d r = camera_.RayInDisplay(reflection_px);
  cv::Vec3d d2(r[0], r[1], -r[2]);
  double a = d1.dot(d1), b = d1.dot(d2), c = d2.dot(d2);
  cv::Vec3d w = c1 - c2;
  double d = d1.dot(w), e = d2.dot(w);
  double den = a * c - b * b;
  if (den < 1e-12) return std::nullopt;
  double s = (b * e - c * d) / den, t = (a * e - b * d) / den;
  if (s <= 0 || t <= 0) return std::nullopt;
  cv::Vec3d p1 = c1 + s * d1, p2 = c2 + t * d2;
  cv::Vec3d m = 0.5 * (p1 + p2);
  return MirrorPoint{{m[0], m[1], m[2]}, cv::norm(p1 - p2)};
}

std::optional<cv::Point3d> MirrorGeometry::GlassPoint(const cv::Point2d& px) const {
  cv::Vec3d d = camera_.RayInDisplay(px);
  if (d[2] >= -1e-9) return std::nullopt;
  double s = -center_[2] / d[2];
  cv::Vec3d p = center_ + s * d;
  return cv::Point3d(p[0], p[1], 0.0);
}

double MirrorGeometry::MirrorDirectionDeg(const cv::Point2d& px) const {
  auto g = GlassPoint(px);
  if (!g) return 0.0;
  // Project a short vertical segment standing on the glass point.
  cv::Point2d a = camera_.Project(cv::Point3d(g->x, g->y, 5.0));
  cv::Point2d b = camera_.Project(cv::Point3d(g->x, g->y, 0.0));
  cv::Point2d down = b - a;
  if (down.y <= 1e-9) return 0.0;
  return std::atan(down.x / down.y) * 180.0 / CV_PI;
}

double MirrorGeometry::PxPerMm(const cv::Point3d& p) const {
  double depth = camera_.ToCamera(p)[2];
  return depth > 1e-6 ? camera_.camera_matrix(0, 0) / depth : 0.0;
}

double MirrorGeometry::DepressionRad(const cv::Point2d& px) const {
  return std::asin(std::clamp(-camera_.RayInDisplay(px)[2], -1.0, 1.0));
}

}  // namespace mt::mirror
