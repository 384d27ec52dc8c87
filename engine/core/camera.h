#pragma once
// One calibrated camera in OpenCV's model (see shared/spec):
//   x_cam = R * X_display + t   (mm), then distortion (k1 k2 p1 p2 k3), then K.
// Pixel (0,0) is the centre of the top-left pixel.

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace mt {

struct CameraModel {
  std::string name;                       // as in the clicks/calibration file, e.g. "cam0"
  cv::Size image_size{640, 480};          // pixels
  cv::Matx33d camera_matrix = cv::Matx33d::eye();  // K, pixels
  cv::Vec<double, 5> distortion{0, 0, 0, 0, 0};    // k1 k2 p1 p2 k3
  cv::Matx33d cam_from_display_R = cv::Matx33d::eye();
  cv::Vec3d cam_from_display_t{0, 0, 0};  // mm

  // Projects display-frame points (mm) to pixels, with distortion.
  std::vector<cv::Point2d> Project(const std::vector<cv::Point3d>& points_in_display) const;
  cv::Point2d Project(const cv::Point3d& point_in_display) const;

  // The point in camera coordinates (mm); z > 0 is in front of the camera.
  cv::Vec3d ToCamera(const cv::Point3d& point_in_display) const;

  // Image pixels per mm across the view at a point (fx over its depth; 0
  // behind the camera): how wide something there of a given size looks.
  double PxPerMm(const cv::Point3d& point_in_display) const;

  // The camera centre in the display frame (mm).
  cv::Vec3d CenterInDisplay() const;

  // Unit direction, in the display frame, of the ray through a pixel
  // (distortion removed).
  cv::Vec3d RayInDisplay(const cv::Point2d& pixel) const;
  // Normalised image coordinates of a pixel with the distortion removed:
  // what cv::undistortPoints gives for it (the same iteration, bit for bit).
  cv::Point2d Undistort(const cv::Point2d& pixel) const;

  bool InImage(const cv::Point2d& px, double margin_px = 0.0) const {
    return px.x >= -0.5 + margin_px && px.y >= -0.5 + margin_px &&
           px.x <= image_size.width - 0.5 - margin_px && px.y <= image_size.height - 0.5 - margin_px;
  }
};

// A rotation that turns a camera to look from `eye` towards `target` with
// image "up" as close to `up` as possible (all display frame). Returns
// cam_from_display R: camera x right, y down, z forward.
cv::Matx33d LookAtRotation(const cv::Vec3d& eye, const cv::Vec3d& target, const cv::Vec3d& up);

}  // namespace mt
