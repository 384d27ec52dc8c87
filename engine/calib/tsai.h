#pragma once
// Tsai's calibration of one camera from known 3D points and their pixels
// (R. Y. Tsai 1987, Sections III-IV; Willson's v3.0b3 staging):
//   non-coplanar (>= 11 points): 7-unknown linear solve -> Ty, sx, Tx, R ->
//     f, Tz -> nonlinear f, Tz, kappa1 -> all but the centre -> everything
//     (f, kappa1, Cx, Cy, sx, R, T);
//   coplanar (>= 5 points on one plane): 5-unknown linear solve, the same
//     stages without sx (which a plane cannot determine).
// Results carry residuals, parameter standard deviations and suspect points.

#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "engine/calib/tsai_model.h"

namespace mt::calib {

struct TsaiPoint {
  cv::Point3d world;       // display frame, mm
  cv::Point2d pixel;       // frame-buffer pixel
  double sigma_px = 0.25;  // click uncertainty (1 sd per axis)
  std::string label;       // for naming a suspect point, e.g. "cam1 point S3"
};

enum class TsaiObjective {
  kUndistortedSensor,  // Willson's: error in the undistorted sensor plane (reproduces his results)
  kImagePixels,        // error where the noise is: in pixels, weighted by 1/sigma, robust loss
};

enum class TsaiSolver {
  kConverged,       // Ceres, run until nothing moves; analytic derivatives
  kWillsonMinpack,  // Willson's exact path: his closed-form steps and MINPACK lmdif stages with
                    // his tolerances (ftol 1e-5 stops short of the minimum); to reproduce his
                    // published numbers. Non-coplanar only; coplanar falls back to kConverged.
};

struct TsaiOptions {
  TsaiObjective objective = TsaiObjective::kImagePixels;
  TsaiSolver solver = TsaiSolver::kConverged;
  bool estimate_center = true;   // Cx, Cy in the final stage
  bool estimate_sx = true;       // non-coplanar only
  double robust_scale = 3.0;     // kImagePixels: Huber loss beyond this many sigmas; <= 0 plain least squares
  double suspect_px = 2.0;       // a point is suspect when its residual exceeds this and 5 robust sigmas
  int max_iterations = 500;
  // Weak priors for cameras without a data sheet, which matter only where the
  // clicks cannot tell (a plane seen squarely does not separate f from
  // distance). 0 switches a prior off.
  double focal_prior_px = 0;        // prior mean of f (pixels), e.g. a 60 deg webcam: 0.866 x width
  double focal_prior_sigma = 0;     // its standard deviation (pixels)
  double center_prior_sigma_px = 0; // principal point's sd about the nominal centre
  void Check() const;            // throws std::invalid_argument
};

struct TsaiResult {
  bool ok = false;
  std::string reason;            // why not, when !ok (too few points, degenerate geometry, ...)
  bool coplanar = false;
  TsaiCamera camera;
  double rms_px = 0;             // forward projection through the exact distortion inverse
  double max_px = 0;
  double rms_sensor = 0;         // Willson's objective: RMS undistorted sensor-plane error (mm or px)
  std::vector<cv::Point2d> residuals_px;  // projected - clicked, one per input point
  std::vector<int> suspects;     // indices of points far off the fit
  std::vector<std::string> param_names;
  std::vector<double> params, stddev;
  Eigen::MatrixXd covariance;    // of params, in their units
  int iterations = 0;
  bool converged = false;
};

// Chooses the method by the points' geometry.
TsaiResult CalibrateTsai(const std::vector<TsaiPoint>& points, const TsaiCamera& constants, const TsaiOptions& options);
TsaiResult CalibrateTsaiNonCoplanar(const std::vector<TsaiPoint>& points, const TsaiCamera& constants,
                                    const TsaiOptions& options);
TsaiResult CalibrateTsaiCoplanar(const std::vector<TsaiPoint>& points, const TsaiCamera& constants,
                                 const TsaiOptions& options);

}  // namespace mt::calib
