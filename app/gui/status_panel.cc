#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "app/gui/panels.h"

namespace mt::gui {

void DrawStatusPanel(AppState& app, ImVec2 pos, ImVec2 size) {
  ImGui::SetNextWindowPos(pos);
  ImGui::SetNextWindowSize(size);
  ImGui::Begin("Status", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                                      ImGuiWindowFlags_NoTitleBar);
  if (ImGui::Button(app.playing() ? "Pause" : "Play ")) app.SetPlaying(!app.playing());
  ImGui::SameLine();
  if (ImGui::Button("<")) {
    app.SetPlaying(false);
    app.Step(-1);
  }
  ImGui::SameLine();
  if (ImGui::Button(">")) {
    app.SetPlaying(false);
    app.Step(1);
  }
  ImGui::SameLine();
  if (app.live()) {
    // Live cameras: record what is shown to a session directory.
    ImGui::SetNextItemWidth(180);
    ImGui::InputText("##recdir", app.record_dir, sizeof app.record_dir);
    ImGui::SameLine();
    if (!app.recording() ? ImGui::Button("Record") : ImGui::Button("Stop")) {
      if (app.recording())
        app.StopRecording();
      else
        app.StartRecording(app.record_dir);
    }
    if (app.recording()) {
      ImGui::SameLine();
      ImGui::TextColored(ImVec4(1, 0.3f, 0.3f, 1), "REC %d", app.recorded_frames());
    }
  } else {
    int frame = app.frame_index();
    ImGui::SetNextItemWidth(320);
    if (ImGui::SliderInt("frame", &frame, 0, std::max(0, app.frame_count() - 1))) {
      app.SetPlaying(false);
      app.Seek(frame);
    }
  }
  ImGui::SameLine();
  ImGui::Checkbox("ground truth", &app.show_groundtruth);
  ImGui::SameLine();
  // The view: overview, one camera, the display map, tuning, calibration, 3D.
  std::vector<std::string> names = {"overview"};
  for (const auto& c : app.camera_names()) names.push_back("camera " + c);
  for (const char* n : {"display map", "tuning", "calibrate", "3D view"}) names.push_back(n);
  const int ncam = static_cast<int>(app.camera_names().size());
  int current = app.layout == 0 ? 0 : app.layout == 1 ? 1 + app.layout_camera : ncam + app.layout - 1;
  ImGui::SetNextItemWidth(140);
  if (ImGui::BeginCombo("view", names[std::clamp(current, 0, static_cast<int>(names.size()) - 1)].c_str())) {
    for (int i = 0; i < static_cast<int>(names.size()); ++i)
      if (ImGui::Selectable(names[i].c_str(), i == current)) {
        if (i == 0) app.layout = 0;
        else if (i <= ncam) app.layout = 1, app.layout_camera = i - 1;
        else app.layout = i - ncam + 1;
      }
    ImGui::EndCombo();
  }
  ImGui::SameLine();
  ImGui::TextDisabled("|");
  ImGui::SameLine();
  ImGui::Text("%s", app.source_label().c_str());
  if (app.show_timings())
    ImGui::Text("source %.0f frames/s  shown %.1f frames/s  fetch %.1f ms  dropped %d  ui %.0f frames/s", app.fps(),
                app.display_fps(), app.fetch_ms(), app.dropped_frames(), ImGui::GetIO().Framerate);
  else
    ImGui::Text("source %.0f frames/s  frame %d of %d", app.fps(), app.frame_index(), app.frame_count());
  if (!app.record_message.empty()) {
    ImGui::SameLine();
    ImGui::TextDisabled("%s", app.record_message.c_str());
  }
  // cameras that failed on this frame
  const FrameSet& cur = app.current();
  for (size_t c = 0; c < cur.frames.size(); ++c) {
    if (cur.frames[c].ok()) continue;
    ImGui::SameLine();
    ImGui::TextColored(ImVec4(1, 0.4f, 0.3f, 1), "%s: %s", app.camera_names()[c].c_str(), cur.frames[c].error.c_str());
  }
  ImGui::End();
}

}  // namespace mt::gui
