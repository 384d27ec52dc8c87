#include <cstdio>

#include <opencv2/imgproc.hpp>

#include "app/gui/panels.h"

namespace mt::gui {

namespace {

ImVec2 I(const cv::Point2d& p) { return ImVec2(static_cast<float>(p.x), static_cast<float>(p.y)); }

// The 2D detector's stages over one pane (image pixel coordinates).
void DrawStages(const AppState& app, int cam, const widgets::ImageView& v, ImDrawList* dl) {
  const mirror::DetectorStages& st = app.stages(cam);
  const StageOverlays& o = app.overlays;
  const float f = static_cast<float>(st.factor);
  auto low = [&](double x, double y) {  // low-resolution pixel centre to full resolution
    return v.ToScreen(ImVec2(static_cast<float>(x) * f + (f - 1) * 0.5f, static_cast<float>(y) * f + (f - 1) * 0.5f));
  };
  if (o.interest && !st.interest.empty()) {
    // Shade what is NOT of interest.
    for (int y = 0; y < st.interest.rows; ++y)
      for (int x = 0; x < st.interest.cols; ++x)
        if (!st.interest.at<uint8_t>(y, x)) {
          const ImVec2 a = v.ToScreen(ImVec2(x * f - 0.5f, y * f - 0.5f));
          dl->AddRectFilled(a, ImVec2(a.x + f * v.scale, a.y + f * v.scale), IM_COL32(0, 0, 0, 110));
        }
  }
  if (o.edges && !st.low_edges.empty())
    for (int y = 0; y < st.low_edges.rows; ++y)
      for (int x = 0; x < st.low_edges.cols; ++x)
        if (st.low_edges.at<int8_t>(y, x)) {
          const ImVec2 p = low(x, y);
          dl->AddRectFilled(ImVec2(p.x - 1, p.y - 1), ImVec2(p.x + 1, p.y + 1), IM_COL32(255, 255, 0, 200));
        }
  if (o.regions)
    for (size_t r = 0; r < st.low_regions.size(); ++r) {
      const auto& c = st.low_regions[r];
      const ImU32 col = IM_COL32(80 + (r * 53) % 176, 80 + (r * 97) % 176, 80 + (r * 151) % 176, 230);
      for (size_t i = 0; i + 1 < c.xs.size(); ++i) dl->AddLine(low(c.xs[i], c.y0 + i), low(c.xs[i + 1], c.y0 + i + 1), col, 1.5f);
    }
  if (o.lines)
    for (const auto& l : st.low_lines) dl->AddLine(low(l.Top().x, l.Top().y), low(l.Bottom().x, l.Bottom().y), IM_COL32(0, 200, 255, 220), 1.5f);
  if (o.joins)
    for (const auto& l : st.low_joined) dl->AddLine(low(l.Top().x, l.Top().y), low(l.Bottom().x, l.Bottom().y), IM_COL32(60, 255, 90, 230), 2.0f);
  if (o.pairs)
    for (const auto& p : st.low_pairs) {
      dl->AddLine(v.ToScreen(I(p.finger_end_px)), v.ToScreen(I(p.reflection_end_px)), IM_COL32(255, 60, 60, 255), 2.0f);
    }
  if (o.windows)
    for (const auto& r : st.rois)
      dl->AddRect(v.ToScreen(ImVec2(r.x - 0.5f, r.y - 0.5f)), v.ToScreen(ImVec2(r.x + r.width - 0.5f, r.y + r.height - 0.5f)),
                  IM_COL32(0, 255, 255, 160));
  if (o.canny)
    for (size_t k = 0; k < st.rois.size() && k < st.roi_canny.size(); ++k) {
      const cv::Mat& e = st.roi_canny[k];
      for (int y = 0; y < e.rows; ++y)
        for (int x = 0; x < e.cols; ++x)
          if (e.at<uint8_t>(y, x)) {
            const ImVec2 p = v.ToScreen(ImVec2(static_cast<float>(x + st.rois[k].x), static_cast<float>(y + st.rois[k].y)));
            dl->AddRectFilled(ImVec2(p.x - 0.5f, p.y - 0.5f), ImVec2(p.x + 0.5f + v.scale * 0.5f, p.y + 0.5f + v.scale * 0.5f),
                              IM_COL32(255, 255, 255, 200));
          }
    }
  if (o.fills)  // the outline of the finger's own area each window grew
    for (size_t k = 0; k < st.rois.size() && k < st.roi_fill.size(); ++k) {
      if (st.roi_fill[k].empty()) continue;
      std::vector<std::vector<cv::Point>> contours;
      cv::findContours(st.roi_fill[k], contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
      const bool tip = k < st.roi_outcome.size() && st.roi_outcome[k] == mirror::WindowOutcome::kTip;
      for (const auto& c : contours) {
        std::vector<ImVec2> pts;
        for (const auto& q : c)
          pts.push_back(v.ToScreen(ImVec2(static_cast<float>(q.x + st.rois[k].x), static_cast<float>(q.y + st.rois[k].y))));
        dl->AddPolyline(pts.data(), static_cast<int>(pts.size()), tip ? IM_COL32(255, 150, 0, 255) : IM_COL32(255, 150, 0, 110),
                        ImDrawFlags_Closed, tip ? 2.0f : 1.0f);
      }
    }
  if (o.tips)
    for (const auto& d : st.detections) {
      const ImVec2 p = v.ToScreen(I(d.tip_px));
      const double a = d.yaw_deg * CV_PI / 180;
      dl->AddCircle(p, 6, IM_COL32(255, 0, 200, 255), 16, 2.0f);
      dl->AddLine(ImVec2(p.x - 25 * static_cast<float>(std::cos(a)), p.y - 25 * static_cast<float>(std::sin(a))), p,
                  IM_COL32(255, 0, 200, 255), 2.0f);
    }
}

}  // namespace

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
  app.last_views[cam] = v;
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->PushClipRect(v.view_min, v.view_max, true);
  if (!failed && !app.calibrating) DrawStages(app, cam, v, dl);
  if (app.show_groundtruth && !failed && !app.calibrating) {
    for (const TipMark& m : app.marks(cam)) {
      const ImVec2 p = v.ToScreen(ImVec2(static_cast<float>(m.u), static_cast<float>(m.v)));
      const ImU32 col = m.hidden ? IM_COL32(160, 160, 160, 200) : m.touching ? IM_COL32(255, 80, 60, 255) : IM_COL32(80, 230, 120, 255);
      if (m.hidden) {
        dl->AddLine(ImVec2(p.x - 5, p.y - 5), ImVec2(p.x + 5, p.y + 5), col, 1.5f);
        dl->AddLine(ImVec2(p.x - 5, p.y + 5), ImVec2(p.x + 5, p.y - 5), col, 1.5f);
      } else {
        dl->AddCircle(p, 9, col, 16, 1.5f);
      }
      char label[16];
      std::snprintf(label, sizeof label, "%d", m.id);
      dl->AddText(ImVec2(p.x + 8, p.y - 16), col, label);
    }
  }
  if (app.calibrating && !failed) DrawCalibrationOverlay(app, cam, v, dl);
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
  } else if (!failed && !app.calibrating) {
    const auto& st = app.stages(cam);
    ImGui::TextDisabled("%dx%d  edges->lines %zu  joined %zu  pairs %zu  windows %zu  tips %zu", tex.width(), tex.height(),
                        st.low_lines.size(), st.low_joined.size(), st.low_pairs.size(), st.rois.size(), st.detections.size());
  } else {
    ImGui::TextDisabled("%dx%d  wheel: zoom  right-drag: pan", tex.width(), tex.height());
  }
  ImGui::End();
}

}  // namespace mt::gui
