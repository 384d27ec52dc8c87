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

cv::Point2d CameraModel::Project(const cv::Point3d& p) const {
  // cv::projectPoints' model for one point, without its per-call Rodrigues
  // and arrays (correspondence projects every hypothesis into every camera):
  // fx, fy, cx, cy of K (its skew unused, as there), radial k1 k2 k3,
  // tangential p1 p2; a point at z = 0 is not divided.
  const cv::Vec3d q = ToCamera(p);
  const double iz = q[2] != 0 ? 1.0 / q[2] : 1.0;
  const double x = q[0] * iz, y = q[1] * iz;
  const double k1 = distortion[0], k2 = distortion[1], p1 = distortion[2], p2 = distortion[3], k3 = distortion[4];
  const double r2 = x * x + y * y, r4 = r2 * r2, r6 = r4 * r2, a1 = 2 * x * y, a2 = r2 + 2 * x * x,
               a3 = r2 + 2 * y * y;
  const double radial = 1 + k1 * r2 + k2 * r4 + k3 * r6;
  const double xd = x * radial + p1 * a1 + p2 * a2, yd = y * radial + p1 * a3 + p2 * a1;
  return {xd * camera_matrix(0, 0) + camera_matrix(0, 2), yd * camera_matrix(1, 1) + camera_matrix(1, 2)};
}

cv::Vec3d CameraModel::ToCamera(const cv::Point3d& p) const {
  return cam_from_display_R * cv::Vec3d(p.x, p.y, p.z) + cam_from_display_t;
}

double CameraModel::PxPerMm(const cv::Point3d& p) const {
  const double depth = ToCamera(p)[2];
  return depth > 1e-6 ? camera_matrix(0, 0) / depth : 0.0;
}

cv::Vec3d CameraModel::CenterInDisplay() const { return -(cam_from_display_R.t() * cam_from_display_t); }

cv::Point2d CameraModel::Undistort(const cv::Point2d& pixel) const {
  // cv::undistortPoints' iteration for one point, in its order of operations
  // (five rounds of x = (x0 - tangential) / radial; no tilt, R or P, whose
  // identity steps are exact), without its per-call arrays: the detector
  // asks for thousands of rays a frame. A test holds it to OpenCV's bit for bit.
  const double fx = camera_matrix(0, 0), fy = camera_matrix(1, 1), ifx = 1. / fx, ify = 1. / fy;
  const double cx = camera_matrix(0, 2), cy = camera_matrix(1, 2);
  const double k1 = distortion[0], k2 = distortion[1], p1 = distortion[2], p2 = distortion[3], k3 = distortion[4];
  double x = (pixel.x - cx) * ifx, y = (pixel.y - cy) * ify;
  const double x0 = x, y0 = y;
  for (int j = 0; j < 5; ++j) {
    const double r2 = x * x + y * y;
    const double icdist = 1 / (1 + ((k3 * r2 + k2) * r2 + k1) * r2);
    if (icdist < 0) {  // OpenCV gives up where the model folds over
      x = (pixel.x - cx) * ifx;
      y = (pixel.y - cy) * ify;
      break;
    }
    const double delta_x = 2 * p1 * x * y + p2 * (r2 + 2 * x * x);
    const double delta_y = p1 * (r2 + 2 * y * y) + 2 * p2 * x * y;
    x = (x0 - delta_x) * icdist;
    y = (y0 - delta_y) * icdist;
  }
  return {x, y};
}

cv::Vec3d CameraModel::RayInDisplay(const cv::Point2d& pixel) const {
  const cv::Point2d n = Undistort(pixel);
  cv::Vec3d d_cam(n.x, n.y, 1.0);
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
