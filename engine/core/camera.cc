#include "engine/core/camera.h"

#include <opencv2/calib3d.hpp>

namespace mt {

std::vector<cv::Point2d> CameraModel::Project(const std::vector<cv::Point3d>& points_in_display) const {
  std::vector<cv::Point2d> out;
  if (points_in_display.empty()) return out;
  cv::Vec3d rvec;
  cv::Rodrigues(cv::Mat(cam_from_display_R), rvec);
  cv::projectPoints(points_in_display, rvec, cam_from_display_t, camera_matrix, distortion, out);
  return out;
}

cv::Point2d CameraModel::Project(const cv::Point3d& p) const { return Project(std::vector<cv::Point3d>{p})[0]; }

cv::Vec3d CameraModel::ToCamera(const cv::Point3d& p) const {
  return cam_from_display_R * cv::Vec3d(p.x, p.y, p.z) + cam_from_display_t;
}

cv::Vec3d CameraModel::CenterInDisplay() const { return -(cam_from_display_R.t() * cam_from_display_t); }

cv::Vec3d CameraModel::RayInDisplay(const cv::Point2d& pixel) const {
  std::vector<cv::Point2d> in{pixel}, norm;
  cv::undistortPoints(in, norm, camera_matrix, distortion);
  cv::Vec3d d_cam(norm[0].x, norm[0].y, 1.0);
  cv::Vec3d d = cam_from_display_R.t() * d_cam;
  return d / cv::norm(d);
}

cv::Matx33d LookAtRotation(const cv::Vec3d& eye, const cv::Vec3d& target, const cv::Vec3d& up) {
  // Camera axes: z forward, y down, x right, right-handed (x = y cross z).
  // With y close to -up: x = z cross up, y = z cross x.
  cv::Vec3d z = target - eye;
  z /= cv::norm(z);
  cv::Vec3d x = z.cross(up);
  x /= cv::norm(x);
  cv::Vec3d y = z.cross(x);
  cv::Matx33d R;
  for (int c = 0; c < 3; ++c) {
    R(0, c) = x[c];
    R(1, c) = y[c];
    R(2, c) = z[c];
  }
  return R;
}

}  // namespace mt
