// The GUI driven offscreen with synthetic mouse and keyboard input: the
// 48-point calibration clicked in every pane and solved; a threshold slider
// moved on the paused frame.
#include <algorithm>
#include <filesystem>
#include <map>

#include <gtest/gtest.h>
#include <imgui.h>

#include "app/gui/app_state.h"
#include "app/gui/backend.h"
#include "app/gui/panels.h"
#include "engine/io/calibration_file.h"
#include "engine/io/clicks_file.h"
#include "engine/sim/box_clicks.h"
#include "engine/stereo/triangulate.h"
#include "tests/support/rig_eval.h"
#include "tests/support/temp_dir.h"

namespace mt::gui {
namespace {

struct Gui {
  Gui() {
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;
    io.KeyMap[ImGuiKey_Delete] = 1;  // the offscreen backend maps no keys: give the ones we press
    io.KeyMap[ImGuiKey_Enter] = 2;
    backend = std::make_unique<OffscreenBackend>(1280, 800);
  }
  ~Gui() {
    backend.reset();
    ImGui::DestroyContext();
  }
  // One UI frame with the mouse at `mouse`, the left button `down`, and
  // optionally a key held.
  void Frame(AppState& app, Layout layout, ImVec2 mouse, bool down, int key = -1) {
    ImGuiIO& io = ImGui::GetIO();
    io.MousePos = mouse;
    io.MouseDown[0] = down;
    for (int k = 0; k < 4; ++k) io.KeysDown[k] = k == key;
    backend->NewFrame();
    DrawUi(app, backend->Size(), layout, 0);
    backend->EndFrame();
  }
  void Click(AppState& app, Layout layout, ImVec2 at) {
    Frame(app, layout, at, false);
    Frame(app, layout, at, true);
    Frame(app, layout, at, false);
  }
  // Two frames without input: ImGui settles window sizes on the first.
  void Settle(AppState& app, Layout layout) {
    Frame(app, layout, ImVec2(-1, -1), false);
    Frame(app, layout, ImVec2(-1, -1), false);
  }
  std::unique_ptr<OffscreenBackend> backend;
};

// A paused, synchronous app whose screen repeats.
AppOptions Offscreen() {
  AppOptions o;
  o.playing = false;
  o.background_fetch = false;
  o.show_timings = false;
  return o;
}

// The calibration scene of the simulated rig, its files in dir.
AppOptions CalibrationScene(const std::filesystem::path& dir) {
  AppOptions o = Offscreen();
  o.calibration_scene = true;
  o.clicks_path = (dir / "clicks.json").string();
  o.calibration_path = (dir / "calibration.yaml").string();
  return o;
}

// The triangulation RMS of a calibration over the display volume (z 0..40 mm).
double VolumeRms(const sim::Rig& rig, const Calibration& cal) {
  std::vector<CameraModel> est;
  for (const CameraModel& tm : rig.cameras) est.push_back(cal.Find(tm.name)->model);
  return mt::testing::TriangulationRms(rig.cameras, est, rig.display);
}

TEST(GuiCalibration, ClickEveryPointInEveryPaneThenSolve) {
  const auto dir = testing::TempDir();
  const AppOptions o = CalibrationScene(dir);
  Gui gui;
  AppState app(o);
  app.Seek(0);
  const Layout L = Layout::kCalibrate;
  gui.Settle(app, L);
  // Where the simulator says each point is (what a careful user sees).
  sim::ClickOptions co;
  co.noise_px = 0;
  const sim::SimBox box = sim::MakeSimBox48(app.display());
  Clicks truth = sim::SimulateClicks(app.sim_rig(), box, co);
  // A careful user leaves out marks on a face seen nearly edge-on (more than
  // 70 deg off its normal): their dots smear into slivers a pixel or two apart.
  for (size_t c = 0; c < app.sim_rig().cameras.size(); ++c) {
    const CameraModel& cm = app.sim_rig().cameras[c];
    CameraClicks& t = truth.cameras.at(cm.name);
    for (size_t i = 0; i < box.box.points_in_display.size(); ++i) {
      const cv::Point3d& p = box.box.points_in_display[i];
      cv::Vec3d view = cm.CenterInDisplay() - cv::Vec3d(p.x, p.y, p.z);
      view /= cv::norm(view);
      if (view.dot(box.normals[i]) < std::cos(70 * CV_PI / 180)) t.points[i].reset(), t.reflections[i].reset();
    }
  }
  CalibrationSession& s = app.calibration_session();
  for (int c = 0; c < static_cast<int>(app.camera_names().size()); ++c) {
    const CameraClicks& t = truth.cameras.at(app.camera_names()[c]);
    while (auto next = s.Next(c)) {
      const std::vector<std::optional<cv::Point2d>>& list =
          next->group == ClickGroup::kPoints ? t.points : next->group == ClickGroup::kReflections ? t.reflections : t.display_corners;
      const auto& p = list[next->index];
      const widgets::ImageView& v = app.last_views[c];
      if (p) {
        gui.Click(app, L, v.ToScreen(ImVec2(static_cast<float>(p->x), static_cast<float>(p->y))));

      } else {
        // Not visible in this camera: the Delete key over its pane.
        const ImVec2 inside((v.view_min.x + v.view_max.x) / 2, (v.view_min.y + v.view_max.y) / 2);
        gui.Frame(app, L, inside, false, 1);
        gui.Frame(app, L, inside, false);
      }
      ASSERT_NE(s.Next(c).has_value() && s.Next(c)->group == next->group && s.Next(c)->index == next->index, true)
          << "the click did not take: " << s.LabelOf(next->group, next->index) << " in " << app.camera_names()[c];
    }
  }
  // Solve with the button.
  const ImVec2 solve((app.solve_button_min.x + app.solve_button_max.x) / 2, (app.solve_button_min.y + app.solve_button_max.y) / 2);
  gui.Click(app, L, solve);
  ASSERT_TRUE(s.result().has_value());
  ASSERT_TRUE(s.result()->ok) << s.result()->reason;

  // The autosaved clicks: every visible point clicked within 0.5 px of the
  // truth (the click snapped to the dot's centre), the invisible ones null.
  const Clicks saved = ReadClicksFile(o.clicks_path, 48);
  std::vector<double> point_err, refl_err;
  for (const auto& [name, t] : truth.cameras) {
    const CameraClicks& got = saved.cameras.at(name);
    for (int i = 0; i < 48; ++i) {
      ASSERT_EQ(got.points[i].has_value(), t.points[i].has_value()) << name << " point " << i;
      ASSERT_EQ(got.reflections[i].has_value(), t.reflections[i].has_value()) << name << " reflection " << i;
      if (t.points[i]) point_err.push_back(cv::norm(*got.points[i] - *t.points[i]));
      if (t.reflections[i]) refl_err.push_back(cv::norm(*got.reflections[i] - *t.reflections[i]));
    }
  }
  auto quantile = [](std::vector<double> v, double q) {
    std::sort(v.begin(), v.end());
    return v[static_cast<size_t>(q * (v.size() - 1))];
  };
  std::printf("clicked %zu points (median %.2f px, 95%% %.2f px from the truth) and %zu reflections (median %.2f, 95%% %.2f px)\n",
              point_err.size(), quantile(point_err, 0.5), quantile(point_err, 0.95), refl_err.size(), quantile(refl_err, 0.5),
              quantile(refl_err, 0.95));
  EXPECT_GE(point_err.size(), 30u);  // about one face per camera once edge-on ones are left out
  EXPECT_GE(refl_err.size(), 30u);
  // Clicks snap to the dot's centre: the mouse position alone is off by the
  // screen's 1.5 image pixels per screen pixel.
  EXPECT_LT(quantile(point_err, 0.5), 0.3);
  EXPECT_LT(quantile(point_err, 0.95), 1.0);
  EXPECT_LT(quantile(refl_err, 0.5), 0.5);
  // The calibration file: it triangulates the display volume to a few mm.
  const Calibration cal = ReadCalibrationFile(o.calibration_path);
  ASSERT_EQ(cal.cameras.size(), 3u);
  const double rms = VolumeRms(app.sim_rig(), cal);
  std::printf("GUI-clicked calibration: triangulation RMS %.2f mm over the display volume\n", rms);
  EXPECT_LT(rms, 4.0);  // most cameras see one face once the edge-on ones are left out
}

// The box at its second mark: the simulated rig shows it there, its clicks
// go to clicks_b.json, the first placement's resume from clicks.json, and
// Solve uses both.
TEST(GuiCalibration, ASecondPlacementOfTheBox) {
  const auto dir = testing::TempDir();
  const AppOptions o = CalibrationScene(dir);
  Gui gui;
  AppState app(o);
  app.Seek(0);
  const Layout L = Layout::kCalibrate;
  gui.Settle(app, L);
  ASSERT_TRUE(app.HasPlacement(1));
  EXPECT_EQ(app.PlacementClicksPath(1), (dir / "clicks_b.json").string());
  sim::ClickOptions co;
  const sim::SimBox boxes[2] = {sim::MakeSimBox48(app.display()), sim::MakeSimBox48Second(app.display())};
  auto click_all = [&](int k) {
    co.seed = 11 + k;
    const Clicks truth = sim::SimulateClicks(app.sim_rig(), boxes[k], co);
    CalibrationSession& s = app.calibration_session();
    for (int c = 0; c < static_cast<int>(app.camera_names().size()); ++c) {
      const CameraClicks& t = truth.cameras.at(app.camera_names()[c]);
      while (auto next = s.Next(c)) {
        const auto& list = next->group == ClickGroup::kPoints        ? t.points
                           : next->group == ClickGroup::kReflections ? t.reflections
                                                                     : t.display_corners;
        s.Set(c, *next, list[next->index]);
      }
    }
  };
  click_all(0);
  const int clicked_first = app.calibration_session().ClickCount(0);
  std::map<std::string, int> one_points;
  const Calibration one = [&] {
    const calib::RigCalibrationResult& r1 = app.SolveCalibration();
    EXPECT_TRUE(r1.ok);
    for (const auto& c : r1.cameras) one_points[c.name] = c.points;
    return ReadCalibrationFile(o.calibration_path);
  }();
  const cv::Mat first_image = app.image(2).clone();
  app.SetCalibrationPlacement(1);
  app.Seek(0);
  gui.Settle(app, L);
  EXPECT_EQ(app.calibration_placement(), 1);
  EXPECT_EQ(app.calibration_session().box().points_in_display[0], boxes[1].box.points_in_display[0]);
  EXPECT_GT(cv::norm(first_image, app.image(2), cv::NORM_L1), 0) << "the box did not move in the picture";
  click_all(1);
  EXPECT_TRUE(std::filesystem::exists(dir / "clicks_b.json"));
  const calib::RigCalibrationResult& r = app.SolveCalibration();
  ASSERT_TRUE(r.ok) << r.reason;
  EXPECT_EQ(r.placements.size(), 1u);
  for (const auto& c : r.cameras) EXPECT_GT(c.points, one_points[c.name]) << c.name << ": both placements' points";
  const Calibration two = ReadCalibrationFile(o.calibration_path);
  // (what a second placement buys is measured over random rigs in
  // rig_calib_test; on this one rig and draw of clicks it is about even)
  std::printf("GUI calibration: one placement %.3f mm, two %.3f mm\n", VolumeRms(app.sim_rig(), one),
              VolumeRms(app.sim_rig(), two));
  // back at the first mark its clicks are still there, and what was marked
  // not visible before the last click stays so
  app.SetCalibrationPlacement(0);
  EXPECT_EQ(app.calibration_session().ClickCount(0), clicked_first);
  const auto next = app.calibration_session().Next(0);
  if (next) {
    EXPECT_EQ(next->group, ClickGroup::kCorners) << "only targets after the last click are asked again";
  }
}

TEST(GuiTuning, MovingASliderChangesTheDetectionsOnThePausedFrame) {
  Gui gui;
  AppState app(Offscreen());
  app.Seek(45);
  const Layout L = Layout::kTuning;
  gui.Settle(app, L);
  auto count = [&] {
    size_t n = 0;
    for (int c = 0; c < 3; ++c) n += app.stages(c).low_joined.size() * 1000 + app.stages(c).detections.size();
    return n;
  };
  const size_t before = count();
  const double edge_before = app.detector_options().edge_min_grey_per_px;
  ASSERT_TRUE(app.slider_rects.count("edge_min_grey_per_px"));
  const auto [a, b] = app.slider_rects["edge_min_grey_per_px"];
  // Drag the slider from its knob towards the right end.
  const float y = (a.y + b.y) / 2;
  const float knob = a.x + static_cast<float>((edge_before - 1) / (255 - 1)) * (b.x - a.x);
  gui.Frame(app, L, ImVec2(knob, y), false);
  gui.Frame(app, L, ImVec2(knob, y), true);
  gui.Frame(app, L, ImVec2(a.x + 0.3f * (b.x - a.x), y), true);
  gui.Frame(app, L, ImVec2(a.x + 0.3f * (b.x - a.x), y), false);
  EXPECT_GT(app.detector_options().edge_min_grey_per_px, edge_before + 20);
  EXPECT_EQ(app.frame_index(), 45);  // still the paused frame
  EXPECT_NE(count(), before);        // and what it shows changed
  EXPECT_LT(count(), before);        // fewer edges at a higher threshold
}

TEST(GuiTuning, TheFramesScoreSaysWhereEachMissedTipWasLost) {
  Gui gui;  // the GL context the panes' textures need
  AppState app(Offscreen());
  int truths = 0, missed_total = 0;
  for (int f = 40; f < 60; ++f) {
    app.Seek(f);
    std::map<std::string, int> missed;
    const mirror::DetectionScore s = app.FrameScore(&missed);
    truths += s.truths;
    int n = 0;
    for (const auto& [stage, k] : missed) n += k;
    EXPECT_EQ(n, s.truths - s.matched) << "frame " << f;
    missed_total += n;
  }
  ASSERT_GT(truths, 0);
  EXPECT_GT(missed_total, 0) << "some tips are missed on these frames (a test that could not see a miss would pass anyway)";
}

TEST(GuiTuning, TheTrackersTouchThresholdIsATuningOption) {
  Gui gui;  // the GL context the panes' textures need
  AppState app(Offscreen());
  auto touching = [&](int from, int to) {
    int touch = 0, all = 0;
    for (int f = from; f < to; ++f) {
      app.Seek(f);
      for (const auto& t : app.tracks()) touch += t.touching, ++all;
    }
    return std::make_pair(touch, all);
  };
  const auto [touch_before, all_before] = touching(30, 60);
  ASSERT_GT(all_before, 0);
  ASSERT_LT(touch_before, all_before);  // some tips hover at the spec's 3 mm
  track::TrackerOptions t = app.tracker_options();
  t.touch_mm = 50;
  app.SetTrackingOptions(app.correspondence_options(), t);
  EXPECT_TRUE(app.tracks().empty());  // the tracks start afresh
  const auto [touch_after, all_after] = touching(60, 90);
  ASSERT_GT(all_after, 0);
  EXPECT_EQ(touch_after, all_after);
  t.touch_mm = -1;
  EXPECT_THROW(app.SetTrackingOptions(app.correspondence_options(), t), std::invalid_argument);
  EXPECT_EQ(app.tracker_options().touch_mm, 50);
}

}  // namespace
}  // namespace mt::gui
