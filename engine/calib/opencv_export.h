#pragma once
// Tsai's camera as OpenCV's model, for the calibration file: K from f, sx
// and the pixel pitch; Tsai's division-style radial term (undistorted =
// distorted (1 + kappa1 r_d^2)) refitted as OpenCV's polynomial (distorted =
// undistorted (1 + k1 r^2 + k2 r^4 + k3 r^6)) over the whole image; the
// same R and t. cv::projectPoints then reproduces Tsai's projection.

#include <opencv2/core.hpp>

#include "engine/calib/tsai_model.h"
#include "engine/core/camera.h"

namespace mt::calib {

struct OpenCvExport {
  CameraModel model;
  double max_model_difference_px = 0;  // largest |projectPoints - Tsai| over an image grid
};

OpenCvExport ToOpenCvModel(const TsaiCamera& tsai, cv::Size image_size, const std::string& name);

// The other way, for a model refined in OpenCV's terms: Tsai's camera with
// the same R and t, f and sx from fx and fy, the centre, and kappa1 fitted
// (least squares over the image) to the polynomial distortion. The aspect
// and tangential terms have no place in Tsai's model and are dropped.
TsaiCamera ToTsaiModel(const CameraModel& model, const TsaiCamera& constants);

}  // namespace mt::calib
