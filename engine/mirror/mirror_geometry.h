#pragma once
// What one calibrated camera knows about the glass: the display is the plane
// z = 0 and mirrors each point (x, y, z) to (x, y, -z), so a fingertip and
// its reflection are two views of one point, from the camera and from its
// mirror image. This fixes a tip's height from a single camera and says
// where, in each image, the mirror line between a point and its reflection
// lies.

#include <algorithm>
#include <optional>

#include <opencv2/core.hpp>

#include "engine/core/camera.h"
#include "engine/core/display.h"

namespace mt::mirror {

struct MirrorPoint {
  cv::Point3d point_in_display;  // mm; z is the height above the glass
  double ray_gap_mm = 0;         // closest distance of the two rays
};

class MirrorGeometry {
 public:
  MirrorGeometry(CameraModel camera, DisplayGeometry display);

  // The point imaged at finger_px whose reflection is imaged at
  // reflection_px (both full-resolution pixels); nullopt when the rays are
  // parallel or meet behind the camera.
  std::optional<MirrorPoint> Triangulate(const cv::Point2d& finger_px, const cv::Point2d& reflection_px) const;
  // Where the ray through px meets the glass; nullopt when it does not go down.
  std::optional<cv::Point3d> GlassPoint(const cv::Point2d& px) const;
  // The middle of the part of the ray through px that lies in the volume a
  // hovering fingertip can be in: over the display (grown by margin_mm), at
  // most max_height_mm above the glass; nullopt when the ray misses it. At a
  // low camera a tip hovering over the display's far part is seen above the
  // horizon, or where the ray meets the glass beyond the display.
  std::optional<cv::Point3d> VolumePoint(const cv::Point2d& px, double max_height_mm, double margin_mm) const;
  // Image direction of "straight down into the glass" at the glass point
  // under px, as an angle from the image vertical (deg, same sign convention
  // as EdgeLine::AngleDeg).
  double MirrorDirectionDeg(const cv::Point2d& px) const;
  // The same from a table over the image (every kTableStepPx), for the
  // per-frame stages: exact projection per line cost more than the rest of
  // the low-resolution pass.
  double MirrorDirectionDegFast(const cv::Point2d& px) const { return Lookup(mirror_deg_, px); }
  double DepressionRadFast(const cv::Point2d& px) const { return Lookup(depression_rad_, px); }
  static constexpr int kTableStepPx = 8;
  // Pixels per millimetre at a point (the focal length over its depth).
  double PxPerMm(const cv::Point3d& point_in_display) const;
  // How far below the horizontal the ray through px looks (rad).
  double DepressionRad(const cv::Point2d& px) const;

  const CameraModel& camera() const { return camera_; }
  const DisplayGeometry& display() const { return display_; }

 private:
  CameraModel camera_;
  DisplayGeometry display_;
  cv::Vec3d center_;
  cv::Mat1f mirror_deg_, depression_rad_;
  static float Lookup(const cv::Mat1f& table, const cv::Point2d& px) {
    int c = std::clamp(static_cast<int>(px.x / kTableStepPx + 0.5), 0, table.cols - 1);
    int r = std::clamp(static_cast<int>(px.y / kTableStepPx + 0.5), 0, table.rows - 1);
    return table(r, c);
  }
};

}  // namespace mt::mirror
