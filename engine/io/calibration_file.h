#pragma once
// Calibration file (shared/spec "Calibration file"): cv::FileStorage YAML,
// one map per camera with OpenCV's model and Tsai's, plus the display.

#include <optional>
#include <string>
#include <vector>

#include "engine/core/camera.h"
#include "engine/core/display.h"

namespace mt {

// Tsai's model of a camera in Willson's conventions:
//   Xu = Xd (1 + kappa1 r^2),  Xf = sx Xd / dx + Cx,  Yf = Yd / dy + Cy.
// f in mm and kappa1 in 1/mm^2 when dx, dy are the sensor pitch in mm;
// f in pixels and kappa1 in 1/px^2 when dx = dy = 1.
struct TsaiSection {
  double f = 0, kappa1 = 0, sx = 1, cx_px = 0, cy_px = 0, dx_mm = 1, dy_mm = 1;
  bool operator==(const TsaiSection&) const = default;
};

struct CameraCalibration {
  CameraModel model;
  std::optional<double> reprojection_rms_px;
  std::optional<TsaiSection> tsai;
};

struct Calibration {
  std::vector<CameraCalibration> cameras;
  DisplayGeometry display;

  const CameraCalibration* Find(const std::string& name) const;
};

// Throws InputError naming the file and field on any problem (bad YAML,
// missing camera, non-finite or wrong-shaped matrix, R not a rotation).
Calibration ReadCalibrationFile(const std::string& path);
std::string CalibrationToYaml(const Calibration& cal);
void WriteCalibrationFile(const std::string& path, const Calibration& cal);

}  // namespace mt
