#include "app/gui/gui_main.h"

#include <chrono>
#include <iostream>

#include <imgui.h>

#include "app/gui/app_state.h"
#include "app/gui/backend.h"
#include "app/gui/panels.h"

namespace mt::gui {
namespace {

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// One ImGui context for the lifetime of a scope.
struct ImGuiContextScope {
  ImGuiContextScope() {
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // layouts are computed, not saved
    ImGui::StyleColorsDark();
  }
  ~ImGuiContextScope() { ImGui::DestroyContext(); }
};

}  // namespace

int RunGui(const std::string& session_dir, double max_seconds) {
  ImGuiContextScope imgui;
  // the session first: a broken one is bad input (exit 2) with or without a display
  AppOptions o;
  o.session_dir = session_dir;
  o.defer_textures = true;
  AppState app(o);
  std::unique_ptr<Backend> backend = MakeWindowBackend(1440, 900, "mirrortrack");
  app.Seek(0);
  const double t0 = Now();
  while (backend->NewFrame()) {
    app.Update(Now());
    DrawUi(app, backend->Size());
    backend->EndFrame();
    if (max_seconds > 0 && Now() - t0 > max_seconds) break;
  }
  return 0;
}

std::vector<SnapshotView> RenderSnapshots(int width, int height) {
  ImGuiContextScope imgui;
  OffscreenBackend backend(width, height);
  AppOptions o;
  o.playing = false;
  o.background_fetch = false;
  o.show_timings = false;
  AppState app(o);
  app.Seek(45);
  std::vector<SnapshotView> views;
  auto render = [&](const std::string& name, Layout layout, int cam) {
    // two frames: ImGui settles window sizes on the first
    for (int i = 0; i < 2; ++i) {
      backend.NewFrame();
      DrawUi(app, backend.Size(), layout, cam);
      backend.EndFrame();
    }
    views.push_back({name, backend.ReadPixels()});
  };
  render("overview", Layout::kOverview, 0);
  for (int c = 0; c < static_cast<int>(app.camera_names().size()); ++c)
    render("camera_" + app.camera_names()[c], Layout::kCamera, c);
  render("display_map", Layout::kDisplayMap, 0);
  return views;
}

}  // namespace mt::gui
