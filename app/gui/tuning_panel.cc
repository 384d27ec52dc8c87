#include <cstdio>
#include <span>
#include <map>
#include <string>
#include <iterator>
#include <utility>

#include "app/gui/panels.h"
#include "engine/core/error.h"
#include "engine/pipeline/settings.h"

namespace mt::gui {

namespace {
// One slider per row of an option table, its meaning as the tooltip; true
// when one moved. section: "" for the detector's (their rectangles keyed by
// name), else the settings section, which also keeps apart names that two
// tables share (display_margin_mm).
template <class Options>
bool Sliders(Options& opts, std::span<const OptionInfo<Options>> table, const std::string& section, AppState& app) {
  bool changed = false;
  ImGui::PushID(section.c_str());
  for (const auto& info : table) {
    float v = static_cast<float>(opts.*info.field);
    if (ImGui::SliderFloat(info.name, &v, static_cast<float>(info.min), static_cast<float>(info.max), "%.3g")) {
      opts.*info.field = v;
      changed = true;
    }
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s (%s)", info.meaning, info.unit);
    app.slider_rects[section.empty() ? std::string(info.name) : section + "." + info.name] = {ImGui::GetItemRectMin(),
                                                                                            ImGui::GetItemRectMax()};
  }
  ImGui::PopID();
  return changed;
}
}  // namespace

void DrawTuningPanel(AppState& app, ImVec2 pos, ImVec2 size) {
  BeginFixedPanel("Tuning", pos, size);
  if (app.has_groundtruth()) {
    std::map<std::string, int> missed;
    const mirror::DetectionScore s = app.FrameScore(&missed);
    ImGui::Text("this frame: recall %.2f  precision %.2f  (%d of %d tips, %d detections)", s.Recall(), s.Precision(), s.matched,
                s.truths, s.detections);
    // Where the missed tips were lost (the "areas" overlay shows each window's outcome).
    if (!missed.empty()) {
      std::string lost = "missed:";
      for (const auto& [stage, n] : missed) lost += " " + stage + " " + std::to_string(n) + ",";
      lost.pop_back();
      ImGui::TextDisabled("%s", lost.c_str());
    }
  }
  // Overlays of every stage.
  StageOverlays& o = app.overlays;
  const std::pair<const char*, bool*> toggles[] = {{"interest", &o.interest}, {"edges", &o.edges},   {"regions", &o.regions},
                                                   {"lines", &o.lines},       {"joins", &o.joins},   {"pairs", &o.pairs},
                                                   {"windows", &o.windows},   {"canny", &o.canny},   {"areas", &o.fills},
                                                   {"tips", &o.tips}};
  for (size_t i = 0; i < std::size(toggles); ++i) {
    if (i != 0 && i != 5) ImGui::SameLine();  // two rows
    ImGui::Checkbox(toggles[i].first, toggles[i].second);
  }
  // Per camera: stage counts and times.
  for (size_t c = 0; c < app.camera_names().size(); ++c) {
    const auto& st = app.stages(static_cast<int>(c));
    ImGui::TextDisabled("%s: regions %zu lines %zu pairs %zu fingers %zu tips %zu", app.camera_names()[c].c_str(),
                        st.low_regions.size(), st.low_joined.size(), st.low_pairs.size(), st.low_fingers.size(), st.detections.size());
    if (app.show_timings()) {
      ImGui::SameLine();
      ImGui::TextDisabled(" %.2f ms", st.total_ms);
    }
  }
  ImGui::Separator();
  // A slider per threshold, from the engine's option tables.
  mirror::DetectorOptions opts = app.detector_options();
  ImGui::PushItemWidth(size.x * 0.42f);
  const bool changed = Sliders(opts, mirror::DetectorOptionTable(), "", app);
  ImGui::PopItemWidth();
  if (changed) {
    try {
      app.SetDetectorOptions(opts);
      app.tuning_message.clear();
    } catch (const std::invalid_argument& e) {
      app.tuning_message = e.what();
    }
  }
  // The 3D stages: correspondence and the tracker (touch threshold).
  if (ImGui::CollapsingHeader("3D: correspondence and tracker")) {
    stereo::CorrespondenceOptions c = app.correspondence_options();
    track::TrackerOptions t = app.tracker_options();
    ImGui::PushItemWidth(size.x * 0.42f);
    const bool c_changed = Sliders(c, stereo::CorrespondenceOptionTable(), "correspondence", app);
    const bool t_changed = Sliders(t, track::TrackerOptionTable(), "tracker", app);
    ImGui::PopItemWidth();
    if (c_changed || t_changed) {
      try {
        app.SetTrackingOptions(c, t);
        app.tuning_message = "3D options changed: tracks start afresh";
      } catch (const std::invalid_argument& e) {
        app.tuning_message = e.what();
      }
    }
  }
  if (ImGui::Button("Reset to defaults")) {
    app.SetDetectorOptions(mirror::DetectorOptions{});
    app.SetTrackingOptions(stereo::CorrespondenceOptions{}, track::TrackerOptions{});
  }
  ImGui::InputText("##settings", app.settings_path, sizeof app.settings_path);
  ImGui::SameLine();
  if (ImGui::Button("Save")) {
    try {
      pipeline::Settings s = app.settings;
      s.detector = app.detector_options();
      s.correspondence = app.correspondence_options();
      s.tracker = app.tracker_options();
      pipeline::WriteSettings(app.settings_path, s);
      app.settings = s;
      app.tuning_message = std::string("saved ") + app.settings_path;
    } catch (const std::exception& e) {
      app.tuning_message = e.what();
    }
  }
  ImGui::SameLine();
  if (ImGui::Button("Load")) {
    try {
      app.settings = pipeline::ReadSettings(app.settings_path);
      app.SetDetectorOptions(app.settings.detector);
      app.SetTrackingOptions(app.settings.correspondence, app.settings.tracker);
      app.tuning_message = std::string("loaded ") + app.settings_path;
    } catch (const std::exception& e) {
      app.tuning_message = e.what();
    }
  }
  if (!app.tuning_message.empty()) ImGui::TextWrapped("%s", app.tuning_message.c_str());
  ImGui::End();
}

}  // namespace mt::gui
