#include <algorithm>
#include <cmath>
#include <cstdio>

#include "app/gui/panels.h"

namespace mt::gui {

namespace {

const ImU32 kGroupColours[3] = {IM_COL32(90, 255, 120, 255), IM_COL32(80, 210, 255, 255), IM_COL32(255, 170, 60, 255)};

ImVec2 I(const cv::Point2d& p) { return ImVec2(static_cast<float>(p.x), static_cast<float>(p.y)); }

// A drag in progress: which camera and target.
struct Drag {
  int cam = -1;
  ClickTarget target;
  bool on_click = false;  // pressed on an existing click
  bool moving = false;    // and moved: a drag
  cv::Point2d pressed_at;
};
Drag g_drag;

const CameraModel* SolvedModel(const CalibrationSession& s, const std::string& cam) {
  if (!s.result() || !s.result()->ok) return nullptr;
  const CameraCalibration* c = s.result()->calibration.Find(cam);
  return c ? &c->model : nullptr;
}

}  // namespace

void DrawCalibrationOverlay(AppState& app, int cam, const widgets::ImageView& v, ImDrawList* dl) {
  CalibrationSession& s = app.calibration_session();
  const std::string& name = app.camera_names()[cam];
  const CameraModel* solved = SolvedModel(s, name);
  const auto next = s.Next(cam);
  // Clicks, residual vectors (x10) after solving, and predictions of what is left.
  for (int g = 0; g < 3; ++g) {
    const ClickGroup group = static_cast<ClickGroup>(g);
    for (int i = 0; i < s.GroupSize(group); ++i) {
      const auto p = s.Get(cam, group, i);
      if (p) {
        const ImVec2 q = v.ToScreen(I(*p));
        dl->AddCircle(q, 4, kGroupColours[g], 12, 1.5f);
        if (solved) {
          const cv::Point2d proj = solved->Project(s.PointOf(group, i));
          const cv::Point2d tip = *p + 10.0 * (proj - *p);
          dl->AddLine(q, v.ToScreen(I(tip)), IM_COL32(255, 60, 60, 255), 1.5f);
        }
      } else if (!s.Decided(cam, group, i)) {
        if (const auto pred = s.Predict(cam, {group, i})) {
          const bool is_next = next && next->group == group && next->index == i;
          dl->AddCircle(v.ToScreen(I(*pred)), is_next ? 9.f : 3.f, is_next ? IM_COL32(255, 255, 0, 255) : IM_COL32(255, 255, 0, 90),
                        12, is_next ? 2.f : 1.f);
        }
      }
    }
  }
  if (next) {
    char t[96];
    std::snprintf(t, sizeof t, "next: %s   Enter: accept prediction  Del: not visible", s.LabelOf(next->group, next->index).c_str());
    dl->AddText(ImVec2(v.view_min.x + 8, v.view_min.y + 6), IM_COL32(255, 255, 0, 255), t);
  } else {
    dl->AddText(ImVec2(v.view_min.x + 8, v.view_min.y + 6), IM_COL32(90, 255, 120, 255), "all clicked: Solve");
  }
  if (!v.hovered && g_drag.cam != cam) return;
  const cv::Mat& img = app.image(cam);
  const cv::Point2d mouse(v.mouse_px.x, v.mouse_px.y);
  ImGuiIO& io = ImGui::GetIO();
  // Magnifier: 8x of the 21x21 pixels around the cursor, in the pane's corner.
  if (v.hovered) {
    const widgets::Texture& tex = app.texture(cam);
    const float half = 10.5f, box = 168;
    const ImVec2 m0(v.view_max.x - box - 6, v.view_min.y + 24), m1(m0.x + box, m0.y + box);
    const ImVec2 uv0((v.mouse_px.x + 0.5f - half) / tex.width(), (v.mouse_px.y + 0.5f - half) / tex.height());
    const ImVec2 uv1((v.mouse_px.x + 0.5f + half) / tex.width(), (v.mouse_px.y + 0.5f + half) / tex.height());
    dl->AddImage(tex.id(), m0, m1, uv0, uv1);
    dl->AddRect(m0, m1, IM_COL32(255, 255, 255, 200));
    const ImVec2 c((m0.x + m1.x) / 2, (m0.y + m1.y) / 2);
    dl->AddLine(ImVec2(c.x - 10, c.y), ImVec2(c.x + 10, c.y), IM_COL32(255, 0, 0, 255));
    dl->AddLine(ImVec2(c.x, c.y - 10), ImVec2(c.x, c.y + 10), IM_COL32(255, 0, 0, 255));
  }
  // Mouse: a click places the next target (refined to the dot's centre); a
  // press on an existing click that then moves drags that click instead.
  if (v.hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
    const auto hit = s.Nearest(cam, mouse, 5.0 / std::max(0.1f, v.scale));
    g_drag = {cam, hit ? *hit : ClickTarget{}, hit.has_value(), false, mouse};
  }
  if (g_drag.cam == cam) {
    if (ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
      if (g_drag.on_click && cv::norm(mouse - g_drag.pressed_at) * v.scale > 3) g_drag.moving = true;
      if (g_drag.moving) dl->AddCircle(v.ToScreen(I(mouse)), 7, IM_COL32(255, 255, 255, 255), 12, 2.0f);
    } else {
      if (v.hovered) {
        if (g_drag.moving)
          s.Set(cam, g_drag.target, RefineClick(img, mouse, g_drag.target.group));
        else if (next)
          s.Set(cam, *next, RefineClick(img, g_drag.pressed_at, next->group));
      }
      g_drag = {};
    }
  }
  if (v.hovered && next) {
    if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Enter), false))
      if (const auto pred = s.Predict(cam, *next)) s.Set(cam, *next, RefineClick(img, *pred, next->group));
    if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Delete), false)) s.Set(cam, *next, std::nullopt);
  }
  if (v.hovered && io.KeyCtrl && ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Z), false)) s.Undo();
  if (v.hovered && io.KeyCtrl && ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Y), false)) s.Redo();
}

void DrawCalibrationPanel(AppState& app, ImVec2 pos, ImVec2 size) {
  BeginFixedPanel("Calibration", pos, size);
  CalibrationSession& s = app.calibration_session();
  ImGui::TextWrapped("Click each box point in every camera (a magnifier follows the cursor; clicks snap to the dot), "
                     "then the mirror images, then the display corners. Drag a click to correct it. Clicks save to %s.",
                     s.clicks_path().c_str());
  // The box at a second mark (turned, moved) calibrates cameras that saw one
  // face of it; Solve uses every placement with clicks.
  ImGui::TextUnformatted("Box at:");
  for (int k = 0; k < 2; ++k) {
    ImGui::SameLine();
    ImGui::BeginDisabled(!app.HasPlacement(k));
    if (ImGui::RadioButton(k == 0 ? "first mark" : "second mark", app.calibration_placement() == k))
      app.SetCalibrationPlacement(k);
    ImGui::EndDisabled();
    if (k == 1 && !app.HasPlacement(1) && ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
      ImGui::SetTooltip("needs box48_b.json (the box's points at its second mark) in the session");
  }
  // The box seen from above, turned as it stands: the next point of the first
  // camera that still needs one is highlighted.
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  const float bw = size.x - 20, bh = 150;
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->AddRectFilled(p0, ImVec2(p0.x + bw, p0.y + bh), IM_COL32(25, 28, 36, 255));
  const auto& pts = s.box().points_in_display;
  cv::Point2d lo(1e9, 1e9), hi(-1e9, -1e9);
  for (const auto& p : pts) lo.x = std::min(lo.x, p.x), lo.y = std::min(lo.y, p.y), hi.x = std::max(hi.x, p.x), hi.y = std::max(hi.y, p.y);
  const double sc = std::min((bw - 40) / std::max(1.0, hi.x - lo.x), (bh - 40) / std::max(1.0, hi.y - lo.y));
  int focus_cam = -1;
  std::optional<ClickTarget> focus;
  for (int c = 0; c < static_cast<int>(app.camera_names().size()) && !focus; ++c)
    if ((focus = s.Next(c))) focus_cam = c;
  for (size_t i = 0; i < pts.size(); ++i) {
    // Oblique view: height lifts a point up the drawing.
    const ImVec2 q(p0.x + 20 + static_cast<float>((pts[i].x - lo.x) * sc),
                   p0.y + bh - 20 - static_cast<float>((pts[i].y - lo.y) * sc) - static_cast<float>(pts[i].z * sc * 0.35));
    const bool is_next = focus && focus->group != ClickGroup::kCorners && focus->index == static_cast<int>(i);
    dl->AddCircleFilled(q, is_next ? 6.f : 2.5f, is_next ? IM_COL32(255, 255, 0, 255) : IM_COL32(170, 170, 180, 255));
  }
  ImGui::Dummy(ImVec2(bw, bh));
  if (focus)
    ImGui::Text("next: %s in %s", s.LabelOf(focus->group, focus->index).c_str(), app.camera_names()[focus_cam].c_str());
  if (ImGui::Button("Undo") ) s.Undo();
  ImGui::SameLine();
  if (ImGui::Button("Redo")) s.Redo();
  ImGui::SameLine();
  if (focus && ImGui::Button("Not visible")) s.Set(focus_cam, *focus, std::nullopt);
  ImGui::SameLine();
  if (focus && ImGui::Button("Accept prediction"))
    if (const auto pred = s.Predict(focus_cam, *focus))
      s.Set(focus_cam, *focus, RefineClick(app.image(focus_cam), *pred, focus->group));
  for (size_t c = 0; c < app.camera_names().size(); ++c)
    ImGui::Text("%s: %d clicks", app.camera_names()[c].c_str(), s.ClickCount(static_cast<int>(c)));
  app.solve_button_min = ImGui::GetCursorScreenPos();
  if (ImGui::Button("Solve", ImVec2(120, 0))) app.SolveCalibration();
  app.solve_button_max = ImVec2(app.solve_button_min.x + 120, app.solve_button_min.y + ImGui::GetFrameHeight());
  if (const auto& r = s.result()) {
    if (!r->ok) {
      ImGui::TextColored(ImVec4(1, 0.4f, 0.3f, 1), "%s", r->reason.c_str());
    } else {
      ImGui::Text("saved %s", app.options().calibration_path.c_str());
      for (const auto& c : r->cameras) {
        ImGui::Text("%s: RMS %.2f px (max %.2f), %d + %d + %d clicks", c.name.c_str(), c.tsai.rms_px, c.tsai.max_px, c.points,
                    c.reflections, c.display_corners);
        for (size_t k = 0; k < c.tsai.param_names.size() && k < 4; ++k)
          ImGui::TextDisabled("   %s = %.4g +- %.2g", c.tsai.param_names[k].c_str(), c.tsai.params[k], c.tsai.stddev[k]);
        for (const auto& sus : c.suspects)
          ImGui::TextColored(ImVec4(1, 0.6f, 0.2f, 1), "   suspect: %s %s (%.1f px)", sus.group.c_str(), sus.label.c_str(), sus.error_px);
      }
      for (const auto& pl : r->placements)
        ImGui::TextDisabled("second mark: the box stood %.1f, %.1f mm and %.2f deg off it", pl.dx_mm, pl.dy_mm, pl.yaw_deg);
      for (const auto& c : r->cameras)
        if (c.focal_from_rig)
          ImGui::TextColored(ImVec4(1, 0.8f, 0.3f, 1), "%s saw one face: f taken from the other cameras; click the box at its second mark",
                             c.name.c_str());
      for (const auto& p : r->pairs)
        ImGui::TextDisabled("%s-%s: baseline %.0f mm, epipolar %.2f px", p.first.c_str(), p.second.c_str(), p.baseline_mm,
                            p.epipolar_rms_px);
    }
  }
  ImGui::End();
}

}  // namespace mt::gui
