#pragma once
// The GUI's windows, one file each; each draws from AppState and changes only
// view settings and playback.

#include <imgui.h>

#include "app/gui/app_state.h"

namespace mt::gui {

// A window pinned at pos with size (the layouts compute both): no moving,
// resizing or collapsing; `extra` adds flags (e.g. no scrollbar).
inline bool BeginFixedPanel(const char* name, ImVec2 pos, ImVec2 size, ImGuiWindowFlags extra = 0) {
  ImGui::SetNextWindowPos(pos);
  ImGui::SetNextWindowSize(size);
  return ImGui::Begin(name, nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse | extra);
}

// Top bar: playback, frame slider, frame rates, source.
void DrawStatusPanel(AppState& app, ImVec2 pos, ImVec2 size);
// One camera's image with zoom, pan, pixel read-out and overlays.
void DrawCameraPanel(AppState& app, int cam, ImVec2 pos, ImVec2 size);
// The display seen from above: cameras, their fields of view, fingertips.
void DrawDisplayMapPanel(AppState& app, ImVec2 pos, ImVec2 size);

// Clicks, predictions, residuals, magnifier and click input over one pane.
void DrawCalibrationOverlay(AppState& app, int cam, const widgets::ImageView& view, ImDrawList* dl);
// The calibration workflow's side panel: the box, what to click next, undo/redo, Solve, results.
void DrawCalibrationPanel(AppState& app, ImVec2 pos, ImVec2 size);
// A slider for every detector threshold (from its option table), overlays, counts, live recall/precision.
void DrawTuningPanel(AppState& app, ImVec2 pos, ImVec2 size);
// The display, cameras as frusta, the box and fingertips in 3D, with an orbit camera.
void Draw3dPanel(AppState& app, ImVec2 pos, ImVec2 size);

// Which arrangement of panels to draw.
enum class Layout {
  kOverview,    // status bar, every camera, the display map
  kCamera,      // status bar and one camera filling the rest
  kDisplayMap,  // status bar and the display map filling the rest
  kTuning,      // cameras and the tuning panel
  kCalibrate,   // cameras (taking clicks) and the calibration panel
  k3d,          // the 3D view
};

// Lays the panels out over the whole display.
void DrawUi(AppState& app, ImVec2 display_size, Layout layout = Layout::kOverview, int camera = 0);

}  // namespace mt::gui
