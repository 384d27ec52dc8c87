#include "app/gui/panels.h"

namespace mt::gui {

void DrawUi(AppState& app, ImVec2 ds, Layout layout, int camera) {
  const float bar = 62;
  DrawStatusPanel(app, ImVec2(0, 0), ImVec2(ds.x, bar));
  const ImVec2 body(ds.x, ds.y - bar);
  switch (layout) {
    case Layout::kCamera:
      DrawCameraPanel(app, camera, ImVec2(0, bar), body);
      return;
    case Layout::kDisplayMap:
      DrawDisplayMapPanel(app, ImVec2(0, bar), body);
      return;
    case Layout::kOverview:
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
