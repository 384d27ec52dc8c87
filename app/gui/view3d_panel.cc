#include <algorithm>
#include <cmath>
#include <cstdio>

#include "app/gui/panels.h"

namespace mt::gui {

namespace {

// An orbit camera about the display's centre, display frame (z up out of the glass).
struct Orbit {
  cv::Vec3d target;
  double yaw, pitch, distance, focal;
  ImVec2 centre;
  bool Screen(const cv::Vec3d& p, ImVec2* s) const {
    const cv::Vec3d r = p - target;
    // Rotate about z by yaw, then tilt about x by pitch; view along +y.
    const double cy = std::cos(yaw), sy = std::sin(yaw);
    const double x1 = cy * r[0] - sy * r[1], y1 = sy * r[0] + cy * r[1], z1 = r[2];
    const double cp = std::cos(pitch), sp = std::sin(pitch);
    const double depth = cp * y1 + sp * z1 + distance, up = -sp * y1 + cp * z1;
    if (depth < 30) return false;
    *s = ImVec2(centre.x + static_cast<float>(focal * x1 / depth), centre.y - static_cast<float>(focal * up / depth));
    return true;
  }
};

void Line3(ImDrawList* dl, const Orbit& o, const cv::Vec3d& a, const cv::Vec3d& b, ImU32 c, float w = 1.f) {
  ImVec2 p, q;
  if (o.Screen(a, &p) && o.Screen(b, &q)) dl->AddLine(p, q, c, w);
}

}  // namespace

void Draw3dPanel(AppState& app, ImVec2 pos, ImVec2 size) {
  BeginFixedPanel("3D view", pos, size, ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse);
  const ImVec2 p0 = ImGui::GetCursorScreenPos(), avail = ImGui::GetContentRegionAvail();
  ImGui::InvisibleButton("##orbit", avail, ImGuiButtonFlags_MouseButtonLeft);
  if (ImGui::IsItemActive() && ImGui::IsMouseDragging(ImGuiMouseButton_Left)) {
    app.view_yaw_deg += ImGui::GetIO().MouseDelta.x * 0.4f;
    app.view_pitch_deg = std::clamp(app.view_pitch_deg + ImGui::GetIO().MouseDelta.y * 0.4f, 5.f, 89.f);
  }
  if (ImGui::IsItemHovered() && ImGui::GetIO().MouseWheel != 0)
    app.view_distance_mm = std::clamp(app.view_distance_mm * std::pow(0.9f, ImGui::GetIO().MouseWheel), 200.f, 5000.f);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 p1(p0.x + avail.x, p0.y + avail.y);
  dl->PushClipRect(p0, p1, true);
  const DisplayGeometry& d = app.display();
  Orbit o{{d.width_mm / 2, d.height_mm / 2, 0}, app.view_yaw_deg * CV_PI / 180, app.view_pitch_deg * CV_PI / 180,
          app.view_distance_mm, 0.8 * std::min(avail.x, avail.y), ImVec2(p0.x + avail.x / 2, p0.y + avail.y / 2)};
  // The display: its outline and a 50 mm grid on the glass.
  for (double x = 0; x <= d.width_mm + 1e-6; x += 50) Line3(dl, o, {x, 0, 0}, {x, d.height_mm, 0}, IM_COL32(60, 70, 90, 255));
  for (double y = 0; y <= d.height_mm + 1e-6; y += 50) Line3(dl, o, {0, y, 0}, {d.width_mm, y, 0}, IM_COL32(60, 70, 90, 255));
  const cv::Vec3d c[4] = {{0, 0, 0}, {d.width_mm, 0, 0}, {d.width_mm, d.height_mm, 0}, {0, d.height_mm, 0}};
  for (int i = 0; i < 4; ++i) Line3(dl, o, c[i], c[(i + 1) % 4], IM_COL32(150, 170, 210, 255), 2.f);
  // Cameras as frusta (60 mm deep).
  if (app.calibration())
    for (const auto& cc : app.calibration()->cameras) {
      const CameraModel& m = cc.model;
      const cv::Vec3d ctr = m.CenterInDisplay();
      const cv::Point2d corners[4] = {{0, 0}, {m.image_size.width - 1.0, 0}, {m.image_size.width - 1.0, m.image_size.height - 1.0},
                                      {0, m.image_size.height - 1.0}};
      cv::Vec3d far[4];
      for (int i = 0; i < 4; ++i) far[i] = ctr + 60.0 * m.RayInDisplay(corners[i]);
      for (int i = 0; i < 4; ++i) {
        Line3(dl, o, ctr, far[i], IM_COL32(255, 200, 80, 220));
        Line3(dl, o, far[i], far[(i + 1) % 4], IM_COL32(255, 200, 80, 220));
      }
      ImVec2 s;
      if (o.Screen(ctr, &s)) dl->AddText(ImVec2(s.x + 4, s.y - 14), IM_COL32(255, 200, 80, 255), m.name.c_str());
    }
  // The calibration box's marks.
  for (const auto& p : app.box_points()) {
    ImVec2 s;
    if (o.Screen({p.x, p.y, p.z}, &s)) dl->AddCircleFilled(s, 2, IM_COL32(200, 200, 200, 200));
  }
  // The tracker's fingertips: spheres with their trails, height and pointing
  // direction, red touching, green hovering.
  for (const auto& [id, trail] : app.track_trails())
    for (size_t i = 1; i < trail.size(); ++i)
      Line3(dl, o, trail[i - 1], trail[i], IM_COL32(120, 160, 255, static_cast<int>(60 + 190 * i / trail.size())), 1.5f);
  for (const auto& t : app.tracks()) {
    ImVec2 s, g;
    const cv::Vec3d p(t.position.x, t.position.y, t.position.z);
    if (!o.Screen(p, &s)) continue;
    const ImU32 col = t.touching ? IM_COL32(255, 80, 60, 255) : IM_COL32(80, 230, 120, 255);
    if (o.Screen({p[0], p[1], 0}, &g)) dl->AddLine(s, g, IM_COL32(150, 150, 150, 160));  // height above the glass
    if (t.has_direction) {
      const double a = t.yaw_deg * CV_PI / 180, e = t.pitch_deg * CV_PI / 180;
      Line3(dl, o, p - 40.0 * cv::Vec3d(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), -std::sin(e)), p, col, 2.f);
    }
    dl->AddCircleFilled(s, 7, col, 20);
    dl->AddCircleFilled(ImVec2(s.x - 2, s.y - 2), 3, IM_COL32(255, 255, 255, 160), 12);
    char label[48];
    std::snprintf(label, sizeof label, "%d  z %.1f mm", t.id, p[2]);
    dl->AddText(ImVec2(s.x + 9, s.y - 7), col, label);
  }
  // The ground truth, when there is one: hollow rings to compare with.
  if (app.show_groundtruth)
    for (const TipInDisplay& t : app.tips()) {
      ImVec2 s;
      if (o.Screen({t.x_mm, t.y_mm, t.z_mm}, &s)) dl->AddCircle(s, 10, IM_COL32(255, 255, 255, 140), 20, 1.5f);
    }
  char head[160];
  std::snprintf(head, sizeof head, "%zu tracked fingertips (filled), ground truth (rings)   drag: orbit  wheel: zoom",
                app.tracks().size());
  dl->AddText(ImVec2(p0.x + 8, p0.y + 6), IM_COL32(200, 210, 230, 255), head);
  dl->PopClipRect();
  ImGui::End();
}

}  // namespace mt::gui
