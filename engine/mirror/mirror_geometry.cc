#include "engine/mirror/mirror_geometry.h"

#include <algorithm>
#include <cmath>

#include <opencv2/calib3d.hpp>

namespace mt::mirror {

MirrorGeometry::MirrorGeometry(CameraModel camera, DisplayGeometry display)
    : camera_(std::move(camera)), display_(display), center_(camera_.CenterInDisplay()) {
  // The tables in two batched OpenCV calls (one undistortPoints, one
  // projectPoints): per pixel they cost 0.1 s per camera, longer under a sanitizer.
  const int cols = camera_.image_size.width / kTableStepPx + 1, rows = camera_.image_size.height / kTableStepPx + 1;
  mirror_deg_.create(rows, cols);
  depression_rad_.create(rows, cols);
  std::vector<cv::Point2d> px, norm;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) px.emplace_back(c * kTableStepPx, r * kTableStepPx);
  cv::undistortPoints(px, norm, camera_.camera_matrix, camera_.distortion);
  std::vector<cv::Point3d> above, on;
  std::vector<int> index;
  for (size_t i = 0; i < px.size(); ++i) {
    cv::Vec3d d = camera_.cam_from_display_R.t() * cv::Vec3d(norm[i].x, norm[i].y, 1.0);
    d /= cv::norm(d);
    const int r = static_cast<int>(i) / cols, c = static_cast<int>(i) % cols;
    depression_rad_(r, c) = static_cast<float>(std::asin(std::clamp(-d[2], -1.0, 1.0)));
    mirror_deg_(r, c) = 0;
    if (d[2] >= -1e-9) continue;
    const cv::Vec3d g = center_ + (-center_[2] / d[2]) * d;
    above.emplace_back(g[0], g[1], 5.0);
    on.emplace_back(g[0], g[1], 0.0);
    index.push_back(static_cast<int>(i));
  }
  if (index.empty()) return;
  std::vector<cv::Point3d> both = above;
  both.insert(both.end(), on.begin(), on.end());
  const std::vector<cv::Point2d> proj = camera_.Project(both);
  for (size_t k = 0; k < index.size(); ++k) {
    const cv::Point2d down = proj[index.size() + k] - proj[k];
    const int r = index[k] / cols, c = index[k] % cols;
    mirror_deg_(r, c) = down.y > 1e-9 ? static_cast<float>(std::atan(down.x / down.y) * 180.0 / CV_PI) : 0.f;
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

std::optional<cv::Point3d> MirrorGeometry::VolumePoint(const cv::Point2d& px, double max_height_mm, double margin_mm) const {
  const cv::Vec3d d = camera_.RayInDisplay(px);
  // The ray's parameter s >= 0 where each coordinate lies within its bounds.
  double s0 = 0, s1 = 1e7;
  const double lo[3] = {-margin_mm, -margin_mm, 0.0};
  const double hi[3] = {display_.width_mm + margin_mm, display_.height_mm + margin_mm, max_height_mm};
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-12) {
      if (center_[k] < lo[k] || center_[k] > hi[k]) return std::nullopt;
      continue;
    }
    double a = (lo[k] - center_[k]) / d[k], b = (hi[k] - center_[k]) / d[k];
    if (a > b) std::swap(a, b);
    s0 = std::max(s0, a), s1 = std::min(s1, b);
  }
  if (s0 > s1) return std::nullopt;
  const cv::Vec3d p = center_ + 0.5 * (s0 + s1) * d;
  return cv::Point3d(p[0], p[1], p[2]);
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

double MirrorGeometry::PxPerMm(const cv::Point3d& p) const { return camera_.PxPerMm(p); }

double MirrorGeometry::DepressionRad(const cv::Point2d& px) const {
  return std::asin(std::clamp(-camera_.RayInDisplay(px)[2], -1.0, 1.0));
}

}  // namespace mt::mirror
