#include <algorithm>
#include <cmath>
#include <cstdio>

#include "app/gui/hand_panel.h"
#include "app/gui/panels.h"

namespace mt::gui {

namespace {

const ImU32 kFingerColours[5] = {IM_COL32(255, 120, 90, 255), IM_COL32(255, 210, 80, 255), IM_COL32(120, 230, 110, 255),
                                 IM_COL32(90, 190, 255, 255), IM_COL32(210, 130, 255, 255)};

ImU32 Shade(ImU32 c, float k, float alpha = 1) {
  auto ch = [&](int shift) { return static_cast<int>(std::clamp(((c >> shift) & 0xFF) * k, 0.f, 255.f)); };
  return IM_COL32(ch(IM_COL32_R_SHIFT), ch(IM_COL32_G_SHIFT), ch(IM_COL32_B_SHIFT), static_cast<int>(255 * alpha));
}

// An orbit camera about a target, over the depth camera's frame (x right,
// y down, z away from the camera), drawn with ImGui's draw list: spheres as
// shaded discs and cylinders as shaded quads, painter's order.
struct Orbit {
  cv::Point3d target;
  double yaw, pitch, distance, focal_px;
  ImVec2 centre;
  // View coordinates: z is the distance in front of the viewer.
  cv::Point3d View(const cv::Point3d& p) const {
    const cv::Point3d r = p - target;
    const double cy = std::cos(yaw), sy = std::sin(yaw), cp = std::cos(pitch), sp = std::sin(pitch);
    const double x1 = cy * r.x - sy * r.z, z1 = sy * r.x + cy * r.z;
    const double y2 = cp * r.y - sp * z1, z2 = sp * r.y + cp * z1;
    return {x1, y2, z2 + distance};
  }
  bool Screen(const cv::Point3d& p, ImVec2* s, double* scale = nullptr) const {
    const cv::Point3d v = View(p);
    if (v.z < 20) return false;
    *s = ImVec2(centre.x + static_cast<float>(focal_px * v.x / v.z), centre.y + static_cast<float>(focal_px * v.y / v.z));
    if (scale) *scale = focal_px / v.z;
    return true;
  }
};

struct Primitive {
  double depth;
  int kind;  // 0 sphere, 1 cylinder
  cv::Point3d a, b;
  double radius_mm;
  ImU32 colour;
};

void DrawHand3d(HandState& st, ImVec2 p0, ImVec2 size) {
  ImGui::SetCursorScreenPos(p0);
  ImGui::InvisibleButton("##hand3d", size, ImGuiButtonFlags_MouseButtonLeft);
  if (ImGui::IsItemActive() && ImGui::IsMouseDragging(ImGuiMouseButton_Left)) {
    const ImVec2 d = ImGui::GetIO().MouseDelta;
    st.yaw_deg += d.x * 0.4f;
    st.pitch_deg = std::clamp(st.pitch_deg + d.y * 0.4f, -85.f, 85.f);
  }
  if (ImGui::IsItemHovered() && ImGui::GetIO().MouseWheel != 0)
    st.distance_mm = std::clamp(st.distance_mm * std::pow(0.9f, ImGui::GetIO().MouseWheel), 150.f, 3000.f);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 p1(p0.x + size.x, p0.y + size.y);
  dl->AddRectFilled(p0, p1, IM_COL32(18, 22, 30, 255));
  dl->PushClipRect(p0, p1, true);
  const hand::HandResult& r = st.result();
  Orbit cam{st.palm_mm(), st.yaw_deg * CV_PI / 180, st.pitch_deg * CV_PI / 180, st.distance_mm,
            0.9 * std::min(size.x, size.y), ImVec2(p0.x + size.x / 2, p0.y + size.y / 2)};
  if (!r.palm_px) cam.target = {0, 0, st.surface_depth_mm};

  // The water surface at its depth: a height field drawn as lines, heights exaggerated.
  const WaterSurface& w = st.water();
  const double hx = 260, hy = 195, lift = 4.0;
  auto grid = [&](int ix, int iy) {
    return cv::Point3d(-hx + 2 * hx * ix / (w.cells_x() - 1), -hy + 2 * hy * iy / (w.cells_y() - 1),
                       st.surface_depth_mm + lift * w.Height(ix, iy));
  };
  for (int iy = 0; iy < w.cells_y(); iy += 2)
    for (int ix = 0; ix + 1 < w.cells_x(); ++ix) {
      ImVec2 a, b;
      if (cam.Screen(grid(ix, iy), &a) && cam.Screen(grid(ix + 1, iy), &b))
        dl->AddLine(a, b, IM_COL32(60, 130, 220, 150), 1.0f);
    }
  for (int ix = 0; ix < w.cells_x(); ix += 2)
    for (int iy = 0; iy + 1 < w.cells_y(); ++iy) {
      ImVec2 a, b;
      if (cam.Screen(grid(ix, iy), &a) && cam.Screen(grid(ix, iy + 1), &b))
        dl->AddLine(a, b, IM_COL32(60, 130, 220, 150), 1.0f);
    }

  // The hand: palm sphere, per finger a knuckle, a cylinder and the tip.
  std::vector<Primitive> prims;
  if (r.palm_px) {
    const cv::Point3d palm = st.palm_mm();
    const double pr = st.palm_radius_mm();
    prims.push_back({0, 0, palm, palm, pr, IM_COL32(225, 180, 150, 255)});
    for (const auto& t : r.tips) {
      cv::Point3d dir = t.point_mm - palm;
      const double len = std::sqrt(dir.dot(dir));
      if (len < 1e-6) continue;
      dir *= 1.0 / len;
      const cv::Point3d knuckle = palm + dir * std::min(0.85 * pr, 0.5 * len);
      const ImU32 c = Shade(kFingerColours[t.finger], t.predicted ? 0.55f : 1.0f);
      prims.push_back({0, 0, knuckle, knuckle, 0.28 * pr, Shade(c, 0.8f)});
      prims.push_back({0, 1, knuckle, t.point_mm, 0.2 * pr, c});
      prims.push_back({0, 0, t.point_mm, t.point_mm, 0.22 * pr, c});
    }
  }
  for (auto& p : prims) p.depth = cam.View(0.5 * (p.a + p.b)).z;
  std::sort(prims.begin(), prims.end(), [](const Primitive& a, const Primitive& b) { return a.depth > b.depth; });
  for (const auto& p : prims) {
    ImVec2 a, b;
    double sa, sb;
    if (!cam.Screen(p.a, &a, &sa) || !cam.Screen(p.b, &b, &sb)) continue;
    if (p.kind == 0) {
      const float rad = static_cast<float>(p.radius_mm * sa);
      dl->AddCircleFilled(a, rad, Shade(p.colour, 0.55f), 28);
      dl->AddCircleFilled(ImVec2(a.x - 0.15f * rad, a.y - 0.15f * rad), 0.75f * rad, Shade(p.colour, 0.8f), 28);
      dl->AddCircleFilled(ImVec2(a.x - 0.35f * rad, a.y - 0.35f * rad), 0.3f * rad, Shade(p.colour, 1.1f), 16);
    } else {
      ImVec2 d(b.x - a.x, b.y - a.y);
      const float l = std::sqrt(d.x * d.x + d.y * d.y);
      if (l < 1e-3f) continue;
      const ImVec2 n(-d.y / l, d.x / l);
      const float ra = static_cast<float>(p.radius_mm * sa), rb = static_cast<float>(p.radius_mm * sb);
      dl->AddQuadFilled(ImVec2(a.x + n.x * ra, a.y + n.y * ra), ImVec2(b.x + n.x * rb, b.y + n.y * rb),
                        ImVec2(b.x - n.x * rb, b.y - n.y * rb), ImVec2(a.x - n.x * ra, a.y - n.y * ra),
                        Shade(p.colour, 0.7f));
      dl->AddQuadFilled(ImVec2(a.x + n.x * ra * 0.5f, a.y + n.y * ra * 0.5f),
                        ImVec2(b.x + n.x * rb * 0.5f, b.y + n.y * rb * 0.5f), ImVec2(b.x, b.y), ImVec2(a.x, a.y),
                        Shade(p.colour, 0.9f));
    }
  }
  char text[160];
  std::snprintf(text, sizeof text, "3D hand: %zu tips   surface at %.0f mm: %d crossings   drag: orbit  wheel: zoom",
                r.tips.size(), st.surface_depth_mm, st.crossings());
  dl->AddText(ImVec2(p0.x + 8, p0.y + 6), IM_COL32(200, 210, 230, 255), text);
  dl->PopClipRect();
}

}  // namespace

void DrawHandPanel(HandState& st, ImVec2 pos, ImVec2 size) {
  BeginFixedPanel("Hand tracker", pos, size, ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse);
  if (ImGui::Button(st.playing() ? "Pause" : "Play ")) st.SetPlaying(!st.playing());
  ImGui::SameLine();
  if (ImGui::Button("<")) st.SetPlaying(false), st.Seek(st.frame_index() - 1);
  ImGui::SameLine();
  if (ImGui::Button(">")) st.SetPlaying(false), st.Seek(st.frame_index() + 1);
  ImGui::SameLine();
  int frame = st.frame_index();
  ImGui::SetNextItemWidth(220);
  if (ImGui::SliderInt("frame", &frame, 0, std::max(0, st.frame_count() - 1))) st.SetPlaying(false), st.Seek(frame);
  ImGui::SameLine();
  bool changed = ImGui::Checkbox("depth", &st.overlays.depth_mask);
  ImGui::SameLine();
  changed |= ImGui::Checkbox("skin", &st.overlays.skin_mask);
  ImGui::SameLine();
  ImGui::Checkbox("contour", &st.overlays.contour);
  ImGui::SameLine();
  ImGui::Checkbox("polygon", &st.overlays.polygon);
  ImGui::SameLine();
  ImGui::Checkbox("tips", &st.overlays.tips);
  if (changed) st.RefreshTexture();
  ImGui::SameLine();
  ImGui::SetNextItemWidth(160);
  ImGui::SliderFloat("surface depth", &st.surface_depth_mm, 300, 900, "%.0f mm");
  const hand::HandResult& r = st.result();
  ImGui::Text("%s   frame %d   hand at %.0f mm   %zu tips   skin: %s", st.source_label().c_str(), st.frame_index(),
              r.near_mm, r.tips.size(),
              st.skin_from_user() ? "from your box" : r.skin_calibrated ? "self-calibrated" : "not yet");

  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const ImVec2 left_size(avail.x * 0.5f - 4, avail.y - ImGui::GetTextLineHeightWithSpacing());
  const ImVec2 top = ImGui::GetCursorScreenPos();
  ImGui::BeginChild("##handimage", ImVec2(left_size.x, avail.y), false, ImGuiWindowFlags_NoScrollbar);
  const widgets::Texture& tex = st.texture();
  const widgets::ImageView v = widgets::DrawImageView("##handview", tex.id(), tex.width(), tex.height(), &st.view, left_size);
  st.last_view = v;
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->PushClipRect(v.view_min, v.view_max, true);
  auto S = [&](cv::Point2d p) { return v.ToScreen(ImVec2(static_cast<float>(p.x), static_cast<float>(p.y))); };
  if (st.overlays.contour && r.contour.size() > 2)
    for (size_t i = 0; i < r.contour.size(); ++i)
      dl->AddLine(S(r.contour[i]), S(r.contour[(i + 1) % r.contour.size()]), IM_COL32(80, 255, 120, 255), 1.5f);
  if (st.overlays.polygon)
    for (const auto& p : r.polygon) dl->AddCircleFilled(S(p), 3, IM_COL32(90, 140, 255, 255));
  if (st.overlays.tips) {
    if (r.palm_px)
      dl->AddCircle(S(*r.palm_px), static_cast<float>(r.palm_radius_px * v.scale), IM_COL32(0, 230, 230, 255), 40, 1.5f);
    for (const auto& t : r.tips) {
      const ImVec2 p = S(t.px);
      dl->AddCircle(p, 6, kFingerColours[t.finger], 16, 2.0f);
      dl->AddText(ImVec2(p.x + 7, p.y - 14), kFingerColours[t.finger], hand::kFingers[t.finger]);
    }
  }
  // Skin calibration: drag a box over the hand with the left button.
  static bool dragging = false;
  static ImVec2 drag_from;
  if (v.hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) dragging = true, drag_from = v.mouse_px;
  if (dragging) {
    const ImVec2 to = v.hovered ? v.mouse_px : drag_from;
    dl->AddRect(v.ToScreen(drag_from), v.ToScreen(to), IM_COL32(255, 180, 40, 255), 0, 0, 2.0f);
    if (ImGui::IsMouseReleased(ImGuiMouseButton_Left)) {
      dragging = false;
      const cv::Rect box(cv::Point(static_cast<int>(std::min(drag_from.x, to.x)), static_cast<int>(std::min(drag_from.y, to.y))),
                         cv::Point(static_cast<int>(std::max(drag_from.x, to.x)), static_cast<int>(std::max(drag_from.y, to.y))));
      st.CalibrateSkinFromBox(box);
    }
  }
  dl->PopClipRect();
  ImGui::TextDisabled("left-drag a box over the hand: calibrate skin   wheel: zoom   right-drag: pan");
  ImGui::EndChild();
  DrawHand3d(st, ImVec2(top.x + left_size.x + 8, top.y), ImVec2(avail.x - left_size.x - 8, avail.y));
  ImGui::End();
}

}  // namespace mt::gui
