#pragma once
// The GUI's windows, one file each; each draws from AppState and changes only
// view settings and playback.

#include <imgui.h>

#include "app/gui/app_state.h"

namespace mt::gui {

// Top bar: playback, frame slider, frame rates, source.
void DrawStatusPanel(AppState& app, ImVec2 pos, ImVec2 size);
// One camera's image with zoom, pan, pixel read-out and overlays.
void DrawCameraPanel(AppState& app, int cam, ImVec2 pos, ImVec2 size);
// The display seen from above: cameras, their fields of view, fingertips.
void DrawDisplayMapPanel(AppState& app, ImVec2 pos, ImVec2 size);

// Which arrangement of panels to draw.
enum class Layout {
  kOverview,    // status bar, every camera, the display map
  kCamera,      // status bar and one camera filling the rest
  kDisplayMap,  // status bar and the display map filling the rest
};

// Lays the panels out over the whole display.
void DrawUi(AppState& app, ImVec2 display_size, Layout layout = Layout::kOverview, int camera = 0);

}  // namespace mt::gui
