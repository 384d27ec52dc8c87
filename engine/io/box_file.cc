#include "engine/io/box_file.h"

#include <cmath>

#include "engine/core/plane_fit.h"

#include "engine/io/atomic_file.h"
#include "engine/io/json_cursor.h"

namespace mt {

bool CalibrationBox::IsCoplanar(double tol_mm) const { return FitPlane(points_in_display).rms_mm <= tol_mm; }

CalibrationBox ParseBoxJson(const std::string& text, const std::string& file_name) {
  const nlohmann::json j = JsonCursor::ParseText(text, file_name);
  JsonCursor root(j, file_name);
  CalibrationBox box;
  box.name = root.Has("name") ? root.Get("name").String() : "";
  if (root.Has("units") && root.Get("units").String() != "mm") root.Get("units").Fail("expected \"mm\"");
  JsonCursor pts = root.Get("points");
  for (size_t i = 0; i < pts.Size(); ++i) box.points_in_display.push_back(pts.At(i).Point3());
  if (box.points_in_display.size() < 5) pts.Fail("at least 5 points are needed");
  if (root.Has("labels")) {
    JsonCursor labels = root.Get("labels");
    if (labels.Size() != box.points_in_display.size()) labels.Fail("expected one label per point");
    for (size_t i = 0; i < labels.Size(); ++i) box.labels.push_back(labels.At(i).String());
  }
  if (root.Has("display")) {
    JsonCursor d = root.Get("display");
    DisplayGeometry g{d.Get("width_mm").Number(), d.Get("height_mm").Number()};
    if (g.width_mm <= 0) d.Get("width_mm").Fail("must be positive");
    if (g.height_mm <= 0) d.Get("height_mm").Fail("must be positive");
    box.display = g;
  }
  return box;
}

CalibrationBox ReadBoxFile(const std::string& path) { return ParseBoxJson(ReadTextFile(path), path); }

std::string BoxToJson(const CalibrationBox& box) {
  nlohmann::json j;
  j["name"] = box.name;
  j["units"] = "mm";
  j["points"] = nlohmann::json::array();
  for (const auto& p : box.points_in_display) j["points"].push_back({p.x, p.y, p.z});
  if (!box.labels.empty()) j["labels"] = box.labels;
  if (box.display) j["display"] = {{"width_mm", box.display->width_mm}, {"height_mm", box.display->height_mm}};
  return j.dump(2) + "\n";
}

void WriteBoxFile(const std::string& path, const CalibrationBox& box) { WriteFileAtomic(path, BoxToJson(box)); }

CalibrationBox MakeFaceGridBox(const DisplayGeometry& display, cv::Vec3d size, cv::Point2d centre, int cols, int rows,
                               const std::string& name, std::vector<cv::Vec3d>* normals, double yaw_deg) {
  const double ca = std::cos(yaw_deg * CV_PI / 180), sa = std::sin(yaw_deg * CV_PI / 180);
  CalibrationBox box;
  box.name = name;
  box.display = display;
  const double hx = size[0] / 2, hy = size[1] / 2;
  const char faces[4] = {'S', 'E', 'N', 'W'};
  const cv::Vec3d face_normals[4] = {{0, -1, 0}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}};
  for (int f = 0; f < 4; ++f)
    for (int row = 0; row < rows; ++row)
      for (int col = 0; col < cols; ++col) {
        const double s = (col + 1.0) / (cols + 1.0);
        const double z = size[2] * (row + 1.0) / (rows + 1.0);
        double x = 0, y = 0;  // in the box's own frame, centred
        switch (f) {
          case 0: x = -hx + s * 2 * hx; y = -hy; break;
          case 1: x = hx; y = -hy + s * 2 * hy; break;
          case 2: x = hx - s * 2 * hx; y = hy; break;
          default: x = -hx; y = hy - s * 2 * hy; break;
        }
        box.points_in_display.emplace_back(centre.x + ca * x - sa * y, centre.y + sa * x + ca * y, z);
        std::string label(1, faces[f]);
        label.append(std::to_string(row * cols + col + 1));  // append: GCC 12 warns falsely on operator+ here
        box.labels.push_back(std::move(label));
        const cv::Vec3d& n = face_normals[f];
        if (normals) normals->push_back(cv::Vec3d(ca * n[0] - sa * n[1], sa * n[0] + ca * n[1], 0));
      }
  return box;
}

CalibrationBox DefaultBox48(const DisplayGeometry& display) {
  return MakeFaceGridBox(display, {160, 100, 60}, {display.width_mm / 2, display.height_mm / 2}, 4, 3, "box48", nullptr,
                         22.5);
}

}  // namespace mt
