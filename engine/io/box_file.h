#pragma once
// Calibration box file (shared/spec "Calibration box file"): control points
// in the display frame (mm) for the box standing at its marked place.

#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "engine/core/display.h"

namespace mt {

struct CalibrationBox {
  std::string name;
  std::vector<cv::Point3d> points_in_display;  // mm
  std::vector<std::string> labels;             // empty, or one per point
  std::optional<DisplayGeometry> display;      // when the file gives it

  // True when all points lie on one plane (within tol_mm): Tsai's coplanar case.
  bool IsCoplanar(double tol_mm = 1e-6) const;
};

// Throws InputError naming the file and field on any problem.
CalibrationBox ReadBoxFile(const std::string& path);
CalibrationBox ParseBoxJson(const std::string& text, const std::string& file_name);
std::string BoxToJson(const CalibrationBox& box);
void WriteBoxFile(const std::string& path, const CalibrationBox& box);

// A rectangular box of size_mm (x, y, z) standing on the glass with its
// centre at centre_xy, with cols x rows marks spread evenly over each of its
// four vertical faces (south, east, north, west; labels "S1".."W12").
// *normals, when given, receives each mark's outward face normal.
// yaw_deg turns the box about its vertical axis (counter-clockwise seen from above).
CalibrationBox MakeFaceGridBox(const DisplayGeometry& display, cv::Vec3d size_mm, cv::Point2d centre_xy, int cols,
                               int rows, const std::string& name, std::vector<cv::Vec3d>* normals = nullptr,
                               double yaw_deg = 0);

// The shipped 48-point box: a 160 x 100 x 60 mm box centred on the display,
// 4 columns x 3 rows of marks (z = 15, 30, 45 mm) on each vertical face,
// turned 22.5 deg so that each camera of the three-camera layout
// (bottom-left, bottom-right, top-middle) sees two faces obliquely. A face
// seen squarely is a plane nearly parallel to the image, from which no
// method separates focal length from distance.
CalibrationBox DefaultBox48(const DisplayGeometry& display = {});

}  // namespace mt
