#include <cstdio>

#include "app/gui/panels.h"

namespace mt::gui {

void DrawCameraPanel(AppState& app, int cam, ImVec2 pos, ImVec2 size) {
  const std::string& name = app.camera_names()[cam];
  ImGui::SetNextWindowPos(pos);
  ImGui::SetNextWindowSize(size);
  ImGui::Begin(name.c_str(), nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                                          ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse);
  const widgets::Texture& tex = app.texture(cam);
  const FrameSet& cur = app.current();
  const bool failed = cam >= static_cast<int>(cur.frames.size()) || !cur.frames[cam].ok();
  ImVec2 avail = ImGui::GetContentRegionAvail();
  avail.y -= ImGui::GetTextLineHeightWithSpacing();
  const widgets::ImageView v =
      DrawImageView("##image", tex.id(), tex.width(), tex.height(), &app.view_states[cam], avail);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->PushClipRect(v.view_min, v.view_max, true);
  if (app.show_groundtruth && !failed) {
    for (const TipMark& m : app.marks(cam)) {
      const ImVec2 p = v.ToScreen(ImVec2(static_cast<float>(m.u), static_cast<float>(m.v)));
      const ImU32 col = m.hidden ? IM_COL32(160, 160, 160, 200) : m.touching ? IM_COL32(255, 80, 60, 255) : IM_COL32(80, 230, 120, 255);
      if (m.hidden) {
        dl->AddLine(ImVec2(p.x - 5, p.y - 5), ImVec2(p.x + 5, p.y + 5), col, 1.5f);
        dl->AddLine(ImVec2(p.x - 5, p.y + 5), ImVec2(p.x + 5, p.y - 5), col, 1.5f);
      } else {
        dl->AddCircle(p, 7, col, 16, 2.0f);
      }
      char label[16];
      std::snprintf(label, sizeof label, "%d", m.id);
      dl->AddText(ImVec2(p.x + 8, p.y - 16), col, label);
    }
  }
  if (failed) {
    const std::string err = cam < static_cast<int>(cur.frames.size()) ? cur.frames[cam].error : "no frame";
    dl->AddText(ImVec2(v.view_min.x + 10, v.view_min.y + 10), IM_COL32(255, 90, 70, 255), ("FAILED: " + err).c_str());
  }
  dl->PopClipRect();
  // pixel read-out
  if (v.hovered && !failed) {
    const cv::Mat& img = cur.frames[cam].image;
    const int x = static_cast<int>(std::lround(v.mouse_px.x)), y = static_cast<int>(std::lround(v.mouse_px.y));
    if (x >= 0 && y >= 0 && x < img.cols && y < img.rows && img.type() == CV_8UC3) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      ImGui::Text("(%.1f, %.1f)  B %d G %d R %d  zoom %.2fx", v.mouse_px.x, v.mouse_px.y, p[0], p[1], p[2],
                  app.view_states[cam].zoom);
    }
  } else {
    ImGui::TextDisabled("%dx%d  wheel: zoom  right-drag: pan", tex.width(), tex.height());
  }
  ImGui::End();
}

}  // namespace mt::gui
