#include "engine/core/plane_fit.h"

#include <Eigen/Dense>

namespace mt {

PlaneFit FitPlane(const std::vector<cv::Point3d>& pts) {
  PlaneFit fit;
  if (pts.empty()) return fit;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : pts) mean += Eigen::Vector3d(p.x, p.y, p.z);
  mean /= static_cast<double>(pts.size());
  fit.centroid = cv::Vec3d(mean(0), mean(1), mean(2));
  if (pts.size() < 3) return fit;
  Eigen::MatrixXd A(pts.size(), 3);
  for (size_t i = 0; i < pts.size(); ++i) A.row(i) = Eigen::Vector3d(pts[i].x, pts[i].y, pts[i].z) - mean;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeThinV);
  Eigen::Matrix3d V = svd.matrixV();
  if (V.determinant() < 0) V.col(2) = -V.col(2);
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) fit.plane_from_world(r, k) = V(k, r);
  fit.rms_mm = pts.size() < 4 ? 0.0 : svd.singularValues()(2) / std::sqrt(static_cast<double>(pts.size()));
  return fit;
}

}  // namespace mt
