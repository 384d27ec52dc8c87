#include "engine/calib/opencv_export.h"

#include <Eigen/Dense>
#include <opencv2/calib3d.hpp>

namespace mt::calib {

OpenCvExport ToOpenCvModel(const TsaiCamera& t, cv::Size size, const std::string& name) {
  OpenCvExport out;
  CameraModel& m = out.model;
  m.name = name;
  m.image_size = size;
  const double fx = t.sx * t.f / t.dpx(), fy = t.f / t.dpy();
  m.camera_matrix = cv::Matx33d(fx, 0, t.cx_px, 0, fy, t.cy_px, 0, 0, 1);
  m.cam_from_display_R = t.R();
  m.cam_from_display_t = t.T();
  // In normalised coordinates Tsai's model is u = d (1 + K |d|^2), K = kappa1 f^2.
  const double K = t.kappa1 * t.f * t.f;
  std::vector<Eigen::Vector3d> rows;
  std::vector<double> rhs;
  std::vector<cv::Point2d> grid;
  for (int y = 0; y < size.height; y += 8)
    for (int x = 0; x < size.width; x += 8) grid.emplace_back(x, y);
  for (const auto& p : grid) {
    const double dx = (p.x - t.cx_px) / fx, dy = (p.y - t.cy_px) / fy;
    const double rd2 = dx * dx + dy * dy;
    if (rd2 < 1e-12) continue;
    const double s = 1 + K * rd2;  // u = d s
    if (s <= 0) continue;
    const double ru2 = rd2 * s * s;
    // d = u (1 + k1 ru^2 + k2 ru^4 + k3 ru^6)  <=>  1/s - 1 = k1 ru^2 + k2 ru^4 + k3 ru^6
    rows.emplace_back(ru2, ru2 * ru2, ru2 * ru2 * ru2);
    rhs.push_back(1.0 / s - 1.0);
  }
  Eigen::MatrixXd A(rows.size(), 3);
  Eigen::VectorXd b(rows.size());
  for (size_t i = 0; i < rows.size(); ++i) {
    A.row(i) = rows[i].transpose();
    b(i) = rhs[i];
  }
  const Eigen::Vector3d k = A.colPivHouseholderQr().solve(b);
  m.distortion = cv::Vec<double, 5>(k(0), k(1), 0, 0, k(2));
  // how closely OpenCV's model now follows Tsai's, over the image
  std::vector<cv::Point3d> pts;
  std::vector<cv::Point2d> tsai_px;
  const cv::Matx33d Rt = t.R().t();
  for (const auto& p : grid) {
    // a point one metre along this pixel's undistorted ray
    const cv::Point2d u = t.Undistort(p);
    const cv::Vec3d pc(u.x / t.f, u.y / t.f, 1.0);
    const cv::Vec3d w = Rt * (pc * 1000.0 - t.T());
    pts.emplace_back(w[0], w[1], w[2]);
    tsai_px.push_back(p);
  }
  const std::vector<cv::Point2d> cv_px = m.Project(pts);
  for (size_t i = 0; i < cv_px.size(); ++i)
    out.max_model_difference_px = std::max(out.max_model_difference_px, cv::norm(cv_px[i] - tsai_px[i]));
  return out;
}

TsaiCamera ToTsaiModel(const CameraModel& m, const TsaiCamera& constants) {
  TsaiCamera t = constants;
  const double fx = m.camera_matrix(0, 0), fy = m.camera_matrix(1, 1);
  t.f = fy * t.dpy();
  t.sx = fx * t.dpx() / t.f;
  t.cx_px = m.camera_matrix(0, 2);
  t.cy_px = m.camera_matrix(1, 2);
  t.SetR(m.cam_from_display_R);
  t.tx_mm = m.cam_from_display_t[0];
  t.ty_mm = m.cam_from_display_t[1];
  t.tz_mm = m.cam_from_display_t[2];
  // u = d (1 + K |d|^2) in normalised coordinates, K = kappa1 f^2: least
  // squares over a grid of the image, d from the pixel, u from OpenCV's
  // inverse of its distortion
  std::vector<cv::Point2d> grid, und;
  for (int y = 0; y < m.image_size.height; y += 16)
    for (int x = 0; x < m.image_size.width; x += 16) grid.emplace_back(x, y);
  cv::undistortPoints(grid, und, m.camera_matrix, m.distortion);
  double num = 0, den = 0;
  for (size_t i = 0; i < grid.size(); ++i) {
    const cv::Point2d d((grid[i].x - t.cx_px) / fx, (grid[i].y - t.cy_px) / fy);
    const double r2 = d.dot(d);
    num += (und[i] - d).dot(d) * r2;
    den += r2 * r2 * r2;
  }
  t.kappa1 = den > 0 ? num / den / (t.f * t.f) : 0;
  return t;
}

}  // namespace mt::calib
