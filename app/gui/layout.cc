#include <algorithm>

#include "app/gui/panels.h"

namespace mt::gui {

void DrawUi(AppState& app, ImVec2 ds, Layout layout, int camera) {
  const float bar = 62;
  DrawStatusPanel(app, ImVec2(0, 0), ImVec2(ds.x, bar));
  const ImVec2 body(ds.x, ds.y - bar);
  app.calibrating = layout == Layout::kCalibrate;
  if (layout == Layout::kTuning || layout == Layout::kCalibrate) {
    // Cameras stacked on the left, the side panel on the right.
    const float side = std::max(360.f, ds.x * 0.3f);
    const int n = static_cast<int>(app.camera_names().size());
    const int cols = n <= 1 ? 1 : 2, rows = (n + cols - 1) / cols;
    const ImVec2 cell((ds.x - side) / cols, body.y / rows);
    for (int i = 0; i < n; ++i) DrawCameraPanel(app, i, ImVec2(cell.x * (i % cols), bar + cell.y * (i / cols)), cell);
    if (layout == Layout::kTuning)
      DrawTuningPanel(app, ImVec2(ds.x - side, bar), ImVec2(side, body.y));
    else
      DrawCalibrationPanel(app, ImVec2(ds.x - side, bar), ImVec2(side, body.y));
    return;
  }
  switch (layout) {
    case Layout::kCamera:
      DrawCameraPanel(app, camera, ImVec2(0, bar), body);
      return;
    case Layout::kDisplayMap:
      DrawDisplayMapPanel(app, ImVec2(0, bar), body);
      return;
    case Layout::k3d:
      Draw3dPanel(app, ImVec2(0, bar), body);
      return;
    case Layout::kOverview:
    case Layout::kTuning:
    case Layout::kCalibrate:
      break;
  }
  // a grid of cameras with the display map in the last cell
  const int cells = static_cast<int>(app.camera_names().size()) + 1;
  const int cols = cells <= 2 ? cells : cells <= 4 ? 2 : 3;
  const int rows = (cells + cols - 1) / cols;
  const ImVec2 cell(body.x / cols, body.y / rows);
  for (int i = 0; i < cells; ++i) {
    const ImVec2 p(cell.x * (i % cols), bar + cell.y * (i / cols));
    if (i + 1 < cells)
      DrawCameraPanel(app, i, p, cell);
    else
      DrawDisplayMapPanel(app, p, cell);
  }
}

}  // namespace mt::gui
