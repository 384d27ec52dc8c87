#include <algorithm>
#include <cmath>
#include <cstdio>

#include "app/gui/panels.h"

namespace mt::gui {

void DrawDisplayMapPanel(AppState& app, ImVec2 pos, ImVec2 size) {
  ImGui::SetNextWindowPos(pos);
  ImGui::SetNextWindowSize(size);
  ImGui::Begin("Display (top view)", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize |
                                                  ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoScrollbar);
  const DisplayGeometry& d = app.display();
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  // fit the display and the cameras around it, display y up on screen
  double x0 = 0, y0 = 0, x1 = d.width_mm, y1 = d.height_mm;
  std::vector<cv::Vec3d> centres;
  if (app.calibration())
    for (const auto& c : app.calibration()->cameras) {
      centres.push_back(c.model.CenterInDisplay());
      x0 = std::min(x0, centres.back()[0]);
      y0 = std::min(y0, centres.back()[1]);
      x1 = std::max(x1, centres.back()[0]);
      y1 = std::max(y1, centres.back()[1]);
    }
  const double margin = 30;
  const float s = static_cast<float>(std::min((avail.x - 2 * margin) / (x1 - x0), (avail.y - 2 * margin) / (y1 - y0)));
  auto map = [&](double x, double y) {
    return ImVec2(p0.x + static_cast<float>(margin + (x - x0) * s), p0.y + static_cast<float>(margin + (y1 - y) * s));
  };
  dl->AddRectFilled(map(0, d.height_mm), map(d.width_mm, 0), IM_COL32(30, 40, 70, 255));
  dl->AddRect(map(0, d.height_mm), map(d.width_mm, 0), IM_COL32(150, 160, 200, 255), 0, 0, 2);
  // cameras with their horizontal field of view
  if (app.calibration()) {
    const auto& cams = app.calibration()->cameras;
    for (size_t i = 0; i < cams.size(); ++i) {
      const CameraModel& m = cams[i].model;
      const ImVec2 c = map(centres[i][0], centres[i][1]);
      for (double u : {0.0, static_cast<double>(m.image_size.width - 1)}) {
        const cv::Vec3d r = m.RayInDisplay(cv::Point2d(u, m.image_size.height / 2.0));
        const double len = std::hypot(d.width_mm, d.height_mm) * 0.6 / std::max(1e-6, std::hypot(r[0], r[1]));
        dl->AddLine(c, map(centres[i][0] + r[0] * len, centres[i][1] + r[1] * len), IM_COL32(200, 200, 90, 120), 1);
      }
      dl->AddCircleFilled(c, 6, IM_COL32(230, 220, 90, 255));
      dl->AddText(ImVec2(c.x + 8, c.y - 7), IM_COL32(230, 220, 90, 255), m.name.c_str());
    }
  }
  // ground-truth fingertips with their pointing direction; red when touching
  if (app.show_groundtruth) {
    for (const TipInDisplay& t : app.tips()) {
      const ImVec2 c = map(t.x_mm, t.y_mm);
      const ImU32 col = t.touching ? IM_COL32(255, 80, 60, 255) : IM_COL32(80, 230, 120, 255);
      const float r = static_cast<float>(std::max(4.0, 9.0 - t.z_mm / 8));  // nearer the glass, bigger
      dl->AddCircleFilled(c, r, col);
      const double yaw = t.yaw_deg * CV_PI / 180;
      dl->AddLine(c, map(t.x_mm - 40 * std::cos(yaw), t.y_mm - 40 * std::sin(yaw)), col, 2);
      char label[48];
      std::snprintf(label, sizeof label, "%d  z %.1f mm", t.id, t.z_mm);
      dl->AddText(ImVec2(c.x + 10, c.y - 6), col, label);
    }
  }
  ImGui::Dummy(avail);
  ImGui::End();
}

}  // namespace mt::gui
