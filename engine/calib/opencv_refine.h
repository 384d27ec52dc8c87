#pragma once
// The last step of a camera's calibration: Tsai's model carried over into
// OpenCV's (fx, fy, cx, cy, k1, k2, p1, p2) and refined on the same clicks.
// Tsai's model has one radial term, square pixels and no decentring; real
// lenses (and the simulator's) have a second radial term, a slight aspect
// ratio and a little tangential distortion, and over a display seen at a
// low angle those few tenths of a pixel become millimetres. The extra terms
// get Gaussian priors around "none" so that they move only where the clicks
// ask for it; f and the principal point keep the webcam priors Tsai had.

#include <vector>

#include <Eigen/Core>

#include "engine/calib/tsai.h"
#include "engine/core/camera.h"

namespace mt::calib {

struct OpenCvRefineOptions {
  double aspect_sigma = 0.002;      // sd of fy / fx - 1
  double tangential_sigma = 3e-4;   // sd of p1 and p2
  double k2_sigma = 0.01;           // sd of k2 about 0 (normalised coordinates)
  double robust_scale = 3.0;        // Huber loss beyond this many click sigmas; <= 0 plain least squares
  // webcam priors as for Tsai (0 = off): f ~ N(focal_prior_px, focal_prior_sigma),
  // principal point ~ N(nominal_center, center_prior_sigma_px)
  double focal_prior_px = 0, focal_prior_sigma = 0;
  cv::Point2d nominal_center;
  double center_prior_sigma_px = 0;
  int max_iterations = 200;
  bool hold_camera = false;         // keep this camera as it is (to solve only the placements)
  // Joint refinement of a rig: the cameras are usually one webcam model, so
  // f over the image width and k1 are drawn about rig-wide means that are
  // estimated too (sd this fraction of f, this much k1). What one camera's
  // clicks leave open (one box face, the box small in its image) the others
  // then decide. 0 = independent cameras.
  double shared_focal_fraction = 0.05;
  double shared_k1_sigma = 0.01;
};

struct OpenCvRefineResult {
  CameraModel model;
  double rms_px = 0;        // over the clicks, through cv::projectPoints' model
  double max_px = 0;
  bool converged = false;
  // fx, fy, cx, cy, k1, k2, p1, p2, then the rotation vector and t
  std::vector<double> stddev;
};

struct RefineCamera {
  CameraModel start;              // k3 is held at 0
  std::vector<TsaiPoint> points;  // world points in the display frame, as for Tsai
  OpenCvRefineOptions options;    // per camera: its own priors
  // Per point: the index of the placement whose pose moves it, or -1 for a
  // point that stays where it is given (empty: all stay).
  std::vector<int> moves_with;
};

// Where a placement of the box really stood, relative to where its box file
// says: turned by yaw about `pivot` (display frame, mm) and moved by (dx,
// dy); the box stands on the glass, so z and the mirror images follow.
struct PlacementPose {
  cv::Point2d pivot;
  double dx_mm = 0, dy_mm = 0, yaw_rad = 0;
  double sd_dx_mm = 0, sd_dy_mm = 0, sd_yaw_rad = 0;  // after the refinement
};

// Refines every camera; with shared priors in options[0] they are refined
// together (when there are two or more), otherwise each alone. With poses,
// the placements are estimated too, shared by all cameras (each with a
// weak prior: placed within a few centimetres and degrees of its mark).
std::vector<OpenCvRefineResult> RefineOpenCvModels(const std::vector<RefineCamera>& cameras,
                                                   std::vector<PlacementPose>* poses = nullptr);

}  // namespace mt::calib
