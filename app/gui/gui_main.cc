#include "app/gui/gui_main.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <iostream>

#include <imgui.h>

#include "app/gui/app_state.h"
#include "app/gui/backend.h"
#include "app/gui/hand_panel.h"
#include "engine/sim/box_clicks.h"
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

// Top-right switch between the two systems: the mirror rig and the depth
// hand tracker (the simulated depth hand when no depth session is open).
void DrawModeSwitch(ImVec2 ds, bool mirror_available, bool* hand_mode) {
  const ImVec2 size(250, 34);
  ImGui::SetNextWindowPos(ImVec2(ds.x - size.x, 0));
  ImGui::SetNextWindowSize(size);
  ImGui::Begin("##mode", nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings);
  if (mirror_available) {
    if (ImGui::RadioButton("mirror rig", !*hand_mode)) *hand_mode = false;
    ImGui::SameLine();
  }
  if (ImGui::RadioButton("hand tracker", *hand_mode)) *hand_mode = true;
  ImGui::End();
}

}  // namespace

int RunGui(const std::string& session_dir, double max_seconds, const std::vector<int>& devices) {
  ImGuiContextScope imgui;
  // the session first: a broken one is bad input (exit 2) with or without a display
  const bool depth_session = !session_dir.empty() && ReadSessionInfo(session_dir).kind == SessionKind::kDepth;
  std::unique_ptr<AppState> app, calib_app;  // calib_app: the simulated rig with the box, for calibrating
  std::unique_ptr<HandState> hand;
  if (depth_session) {
    hand = std::make_unique<HandState>(session_dir, 1);
  } else {
    AppOptions o;
    o.session_dir = session_dir;
    o.devices = devices;
    o.defer_textures = true;
    app = std::make_unique<AppState>(o);
  }
  bool hand_mode = depth_session;
  std::unique_ptr<Backend> backend = MakeWindowBackend(1440, 900, "mirrortrack");
  if (app) app->Seek(0);
  if (hand) hand->Seek(0);
  const double t0 = Now();
  std::vector<double> frame_ms;
  double last = t0;
  while (backend->NewFrame()) {
    if (hand_mode) {
      if (!hand) hand = std::make_unique<HandState>("", 1), hand->Seek(0);
      hand->Update(Now());
      DrawHandPanel(*hand, ImVec2(0, 0), backend->Size());
    } else {
      // Calibrating the simulated rig shows it with the box on the display.
      AppState* active = app.get();
      if (static_cast<Layout>(app->layout) == Layout::kCalibrate && session_dir.empty()) {
        if (!calib_app) {
          AppOptions co;
          co.calibration_scene = true;
          calib_app = std::make_unique<AppState>(co);
        }
        active = calib_app.get();
        active->layout = app->layout;
      }
      active->Update(Now());
      DrawUi(*active, backend->Size(), static_cast<Layout>(active->layout), active->layout_camera);
      if (active != app.get()) app->layout = active->layout, app->layout_camera = active->layout_camera;
    }
    DrawModeSwitch(backend->Size(), app != nullptr, &hand_mode);
    backend->EndFrame();
    const double now = Now();
    frame_ms.push_back(1000 * (now - last));
    last = now;
    if (max_seconds > 0 && now - t0 > max_seconds) break;
  }
  if (app && app->recording()) app->StopRecording();
  // The UI's frame time (the first frames build fonts and textures: skipped).
  std::vector<double> steady(frame_ms.begin() + std::min<size_t>(frame_ms.size(), 10), frame_ms.end());
  std::sort(steady.begin(), steady.end());
  double mean = 0;
  for (double v : steady) mean += v / std::max<size_t>(1, steady.size());
  std::printf("{\"command\":\"gui\",\"ui_frames\":%zu,\"ui_frame_ms_mean\":%.2f,\"ui_frame_ms_p95\":%.2f,\"seconds\":%.1f}\n",
              frame_ms.size(), mean, steady.empty() ? 0.0 : steady[steady.size() * 95 / 100], Now() - t0);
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
  auto capture = [&](const std::string& name, const std::function<void()>& draw) {
    // two frames: ImGui settles window sizes on the first
    for (int i = 0; i < 2; ++i) {
      backend.NewFrame();
      draw();
      backend.EndFrame();
    }
    views.push_back({name, backend.ReadPixels()});
  };
  auto render = [&](const std::string& name, Layout layout, int cam) {
    capture(name, [&] { DrawUi(app, backend.Size(), layout, cam); });
  };
  render("overview", Layout::kOverview, 0);
  for (int c = 0; c < static_cast<int>(app.camera_names().size()); ++c)
    render("camera_" + app.camera_names()[c], Layout::kCamera, c);
  render("display_map", Layout::kDisplayMap, 0);
  render("tuning", Layout::kTuning, 0);
  {
    // The 3D view of tracks needs their history: frames 30..45 in order.
    AppState v3(o);
    for (int f = 30; f <= 45; ++f) v3.Seek(f);
    capture("view_3d", [&] { DrawUi(v3, backend.Size(), Layout::k3d, 0); });
  }
  {
    // The calibration workflow on the rig with the box: the box points of
    // every camera clicked where the simulator says they are, the first
    // mirror images too, then the prediction of the next one.
    AppOptions co = o;
    co.calibration_scene = true;
    co.clicks_path.clear();  // a snapshot saves nothing
    AppState cal(co);
    cal.Seek(0);
    CalibrationSession& s = cal.calibration_session();
    sim::ClickOptions click_options;
    click_options.noise_px = 0;
    const Clicks truth = sim::SimulateClicks(cal.sim_rig(), sim::MakeSimBox48(cal.display()), click_options);
    for (int c = 0; c < static_cast<int>(cal.camera_names().size()); ++c) {
      const CameraClicks& t = truth.cameras.at(cal.camera_names()[c]);
      for (int i = 0; i < s.GroupSize(ClickGroup::kPoints); ++i) s.Set(c, {ClickGroup::kPoints, i}, t.points[i]);
      for (int i = 0; i < 6; ++i) s.Set(c, {ClickGroup::kReflections, i}, t.reflections[i]);
    }
    capture("calibrate", [&] { DrawUi(cal, backend.Size(), Layout::kCalibrate, 0); });
  }
  // The hand tracker on the simulated depth hand, tracked over frames 30..45
  // at a fixed 30 frames/s so its smoothing and the water's ripples repeat.
  HandState hand("", 1, /*playing=*/false);
  hand.surface_depth_mm = 460;
  for (int f = 30; f <= 45; ++f) {
    hand.Seek(f);
    hand.Update(f / 30.0);
  }
  capture("hand", [&] { DrawHandPanel(hand, ImVec2(0, 0), backend.Size()); });
  return views;
}

}  // namespace mt::gui
