#include "engine/calib/tsai_model.h"

#include <cmath>

namespace mt::calib {

cv::Matx33d WillsonRotation(double rx, double ry, double rz) {
  const double sa = std::sin(rx), ca = std::cos(rx), sb = std::sin(ry), cb = std::cos(ry), sg = std::sin(rz),
               cg = std::cos(rz);
  return cv::Matx33d(cb * cg, cg * sa * sb - ca * sg, sa * sg + ca * cg * sb,  //
                     cb * sg, sa * sb * sg + ca * cg, ca * sb * sg - cg * sa,  //
                     -sb, cb * sa, ca * cb);
}

void WillsonAngles(const cv::Matx33d& R, double* rx, double* ry, double* rz) {
  // Willson's solve_RPY_transform: rz from the first column, then ry, then rx.
  *rz = std::atan2(R(1, 0), R(0, 0));
  const double sg = std::sin(*rz), cg = std::cos(*rz);
  *ry = std::atan2(-R(2, 0), R(0, 0) * cg + R(1, 0) * sg);
  *rx = std::atan2(R(0, 2) * sg - R(1, 2) * cg, R(1, 1) * cg - R(0, 1) * sg);
}

cv::Matx33d TsaiCamera::R() const { return WillsonRotation(rx_rad, ry_rad, rz_rad); }

void TsaiCamera::SetR(const cv::Matx33d& R) { WillsonAngles(R, &rx_rad, &ry_rad, &rz_rad); }

bool TsaiCamera::Project(const cv::Point3d& w, cv::Point2d* pixel) const {
  const cv::Vec3d pc = R() * cv::Vec3d(w.x, w.y, w.z) + T();
  if (pc[2] <= 0) return false;
  const double xu = f * pc[0] / pc[2], yu = f * pc[1] / pc[2];
  const double ru = std::hypot(xu, yu);
  // Solve ru = rd (1 + kappa1 rd^2) for the distorted radius rd.
  double rd = ru;
  if (kappa1 != 0 && ru > 0) {
    for (int i = 0; i < 60; ++i) {
      const double g = rd + kappa1 * rd * rd * rd - ru;
      const double dg = 1 + 3 * kappa1 * rd * rd;
      if (dg <= 0) return false;  // beyond the turning point: no inverse
      const double step = g / dg;
      rd -= step;
      if (std::abs(step) < 1e-15 * std::max(1.0, ru)) break;
    }
    if (!(rd >= 0) || std::abs(rd + kappa1 * rd * rd * rd - ru) > 1e-9 * std::max(1.0, ru)) return false;
  }
  const double s = ru > 0 ? rd / ru : 1.0;
  const double xd = xu * s, yd = yu * s;
  *pixel = cv::Point2d(sx * xd / dpx() + cx_px, yd / dpy() + cy_px);
  return true;
}

cv::Point2d TsaiCamera::Undistort(const cv::Point2d& p) const {
  const double xd = dpx() * (p.x - cx_px) / sx, yd = dpy() * (p.y - cy_px);
  const double k = 1 + kappa1 * (xd * xd + yd * yd);
  return {xd * k, yd * k};
}

TsaiCamera TsaiCamera::FromSensor(const std::optional<SensorConstants>& sensor, cv::Size image_size) {
  TsaiCamera c;
  if (sensor) {
    c.ncx = sensor->ncx;
    c.nfx = sensor->nfx;
    c.dx_mm = sensor->dx_mm;
    c.dy_mm = sensor->dy_mm;
    c.cx_px = sensor->cx_px;
    c.cy_px = sensor->cy_px;
  } else {
    c.cx_px = (image_size.width - 1) / 2.0;
    c.cy_px = (image_size.height - 1) / 2.0;
  }
  return c;
}

}  // namespace mt::calib
