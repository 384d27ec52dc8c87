#include "engine/calib/covariance.h"

#include <Eigen/SVD>

namespace mt::calib {

JacobianCovariance CovarianceFromJacobian(ceres::Problem& problem, const std::vector<double*>& blocks) {
  JacobianCovariance out;
  ceres::Problem::EvaluateOptions eo;
  eo.parameter_blocks = blocks;
  ceres::CRSMatrix crs;
  problem.Evaluate(eo, &out.cost, nullptr, nullptr, &crs);
  out.residuals = crs.num_rows;
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int r = 0; r < crs.num_rows; ++r)
    for (int k = crs.rows[r]; k < crs.rows[r + 1]; ++k) J(r, crs.cols[k]) = crs.values[k];
  Eigen::VectorXd scale = J.colwise().norm().transpose();
  for (int k = 0; k < scale.size(); ++k)
    if (scale(k) == 0) scale(k) = 1, out.singular = true;
  const Eigen::MatrixXd Js = J * scale.cwiseInverse().asDiagonal();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Js, Eigen::ComputeThinV);
  const Eigen::VectorXd sv = svd.singularValues();
  Eigen::MatrixXd inv = Eigen::MatrixXd::Zero(sv.size(), sv.size());
  for (int k = 0; k < sv.size(); ++k) {
    if (sv(k) > 1e-12 * sv(0))
      inv(k, k) = 1.0 / (sv(k) * sv(k));
    else
      out.singular = true;
  }
  if (sv.size() < crs.num_cols) out.singular = true;
  out.covariance = scale.cwiseInverse().asDiagonal() * (svd.matrixV() * inv * svd.matrixV().transpose()) *
                   scale.cwiseInverse().asDiagonal();
  return out;
}

}  // namespace mt::calib
