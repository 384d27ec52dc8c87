#pragma once
// Tsai's camera model in Reg Willson's conventions (Tsai-method v3.0b3;
// R. Y. Tsai, IEEE J. Robotics and Automation RA-3(4), 1987):
//
//   camera:      Pc = R Pw + T,  R = Rz(rz) Ry(ry) Rx(rx)
//   projection:  Xu = f xc / zc,  Yu = f yc / zc              (sensor plane, mm)
//   distortion:  Xu = Xd (1 + kappa1 r^2),  r^2 = Xd^2 + Yd^2  (distorted -> undistorted)
//   frame buffer: Xf = sx Xd / dpx + Cx,  Yf = Yd / dpy + Cy   (pixels)
//
// with dpx = dx Ncx / Nfx, dpy = dy. Without a camera data sheet dx = dy = 1
// and Ncx = Nfx, so f is in pixels and kappa1 in 1/px^2.

#include <opencv2/core.hpp>

#include "engine/io/clicks_file.h"

namespace mt::calib {

struct TsaiCamera {
  // camera constants (known, not estimated)
  double ncx = 1, nfx = 1;     // sensor elements / frame-buffer pixels per row
  double dx_mm = 1, dy_mm = 1; // sensor element pitch
  // intrinsics
  double f = 1;                // effective focal length (mm, or px when dx = dy = 1)
  double kappa1 = 0;           // 1st-order radial distortion (1/mm^2 or 1/px^2)
  double cx_px = 0, cy_px = 0; // centre of distortion / principal point, frame-buffer pixels
  double sx = 1;               // horizontal scale uncertainty
  // extrinsics: display (world) frame -> camera frame
  double rx_rad = 0, ry_rad = 0, rz_rad = 0;
  double tx_mm = 0, ty_mm = 0, tz_mm = 0;

  double dpx() const { return dx_mm * ncx / nfx; }
  double dpy() const { return dy_mm; }
  cv::Matx33d R() const;
  cv::Vec3d T() const { return {tx_mm, ty_mm, tz_mm}; }
  void SetR(const cv::Matx33d& R);  // Willson's angles of a rotation matrix

  // World point to frame-buffer pixel, through the exact inverse of the
  // distortion (a cubic in r, solved by Newton's method). Returns false when
  // the point is behind the camera or the distortion has no inverse there.
  bool Project(const cv::Point3d& world, cv::Point2d* pixel) const;
  // Frame-buffer pixel to undistorted sensor-plane coordinates.
  cv::Point2d Undistort(const cv::Point2d& pixel) const;

  static TsaiCamera FromSensor(const std::optional<SensorConstants>& sensor, cv::Size image_size);
};

// Willson's R = Rz Ry Rx and its inverse (solve_RPY_transform).
cv::Matx33d WillsonRotation(double rx, double ry, double rz);
void WillsonAngles(const cv::Matx33d& R, double* rx, double* ry, double* rz);

}  // namespace mt::calib
