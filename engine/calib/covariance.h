#pragma once
// Parameter covariance from a solved Ceres problem: (J^T J)^-1 of the given
// blocks from the Jacobian at their current values, columns scaled to unit
// norm first (angles, millimetres, pixels and distortion terms differ by
// many orders of magnitude) and inverted through an SVD, so that a direction
// the data cannot see shows up as singular instead of as a tiny variance.
// Computed here with Eigen rather than by ceres::Covariance, whose dense SVD
// path mixes Eigen instantiations with the library's (AddressSanitizer
// reported a mismatched free).

#include <vector>

#include <Eigen/Core>
#include <ceres/ceres.h>

namespace mt::calib {

struct JacobianCovariance {
  Eigen::MatrixXd covariance;  // blocks in the order given, each block's parameters in order
  bool singular = false;       // a direction without information (its variance is not to be trusted)
  double cost = 0;             // the problem's cost (half the sum of squared residuals)
  int residuals = 0;
};

JacobianCovariance CovarianceFromJacobian(ceres::Problem& problem, const std::vector<double*>& blocks);

}  // namespace mt::calib
