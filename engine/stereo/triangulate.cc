#include "engine/stereo/triangulate.h"

#include <Eigen/Dense>

namespace mt::stereo {

std::optional<Triangulated> Triangulate(const std::vector<Observation>& obs, int refine_iterations) {
  if (obs.size() < 2) return std::nullopt;
  // Closest point to all rays: sum over rays of (I - d d^T) (X - o) = 0.
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (const auto& o : obs) {
    const cv::Vec3d c = o.camera->CenterInDisplay();
    const cv::Vec3d d = o.camera->RayInDisplay(o.pixel);
    const Eigen::Vector3d dv(d[0], d[1], d[2]), cv_(c[0], c[1], c[2]);
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - dv * dv.transpose();
    A += P;
    b += P * cv_;
  }
  // A is symmetric: its smallest eigenvalue says whether the rays cross
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(A, Eigen::EigenvaluesOnly);
  if (eig.eigenvalues()(0) < 1e-9 * eig.eigenvalues()(2)) return std::nullopt;
  Eigen::Vector3d X = A.ldlt().solve(b);
  // Gauss-Newton on the pixel error, with numeric Jacobians (3 unknowns).
  auto residuals = [&](const Eigen::Vector3d& p) {
    Eigen::VectorXd r(2 * obs.size());
    for (size_t i = 0; i < obs.size(); ++i) {
      const cv::Point2d q = obs[i].camera->Project(cv::Point3d(p(0), p(1), p(2)));
      r(2 * i) = q.x - obs[i].pixel.x;
      r(2 * i + 1) = q.y - obs[i].pixel.y;
    }
    return r;
  };
  for (int it = 0; it < refine_iterations; ++it) {
    const Eigen::VectorXd r0 = residuals(X);
    Eigen::MatrixXd J(r0.size(), 3);
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d Xh = X;
      const double h = 1e-4 * std::max(1.0, std::abs(X(k)));
      Xh(k) += h;
      J.col(k) = (residuals(Xh) - r0) / h;
    }
    const Eigen::Vector3d step = (J.transpose() * J).ldlt().solve(-J.transpose() * r0);
    if (!step.allFinite()) break;
    X += step;
    if (step.norm() < 1e-9) break;
  }
  const Eigen::VectorXd r = residuals(X);
  Triangulated t;
  t.point_in_display = cv::Point3d(X(0), X(1), X(2));
  t.rms_px = std::sqrt(r.squaredNorm() / static_cast<double>(obs.size()));
  return t;
}

}  // namespace mt::stereo
