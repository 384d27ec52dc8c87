#include "app/cli_calibrate.h"

#include <cstdio>
#include <iostream>
#include <memory>

#include "app/cli_common.h"
#include "engine/calib/rig_calibration.h"
#include "engine/core/error.h"

namespace mt::cli {

namespace {

struct CalibrateArgs {
  std::vector<std::string> boxes, clicks;  // one pair per placement of the box
  std::string out;
  std::string method = "auto";
  double click_sigma_px = 0.25;
  bool box_only = false;
  bool no_priors = false;
  std::vector<double> display;  // W H
};

nlohmann::json Finite(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

int RunCalibrate(const CalibrateArgs& a) {
  if (a.boxes.size() != a.clicks.size())
    throw InputError(a.clicks.empty() ? "--clicks" : a.clicks.back(), "",
                     "give one --box per --clicks (one pair per placement of the box), got " +
                         std::to_string(a.boxes.size()) + " and " + std::to_string(a.clicks.size()));
  std::vector<calib::BoxPlacement> placements;
  for (size_t k = 0; k < a.boxes.size(); ++k) {
    calib::BoxPlacement pl;
    pl.box = ReadBoxFile(a.boxes[k]);
    pl.clicks = ReadClicksFile(a.clicks[k], static_cast<int>(pl.box.points_in_display.size()));
    placements.push_back(std::move(pl));
  }
  DisplayGeometry display;
  bool have_display = false;
  if (a.display.size() == 2) {
    display = {a.display[0], a.display[1]};
    have_display = true;
  } else {
    for (const auto& pl : placements)
      if (pl.box.display && !have_display) {
        display = *pl.box.display;
        have_display = true;
      }
  }
  for (size_t k = 0; k < placements.size(); ++k)
    for (const auto& [name, cc] : placements[k].clicks.cameras) {
      bool corners = false;
      for (const auto& c : cc.display_corners) corners = corners || c.has_value();
      if (corners && !have_display && !a.box_only)
        throw InputError(a.clicks[k], "cameras." + name + ".display_corners",
                         "display corners need the display size: add \"display\" to the box file or pass --display W H");
      if (cc.image_size.width <= 0) throw InputError(a.clicks[k], "cameras." + name + ".image_size", "must be positive");
    }
  calib::RigCalibrationOptions o;
  o.click_sigma_px = a.click_sigma_px;
  o.use_reflections = o.use_display_corners = !a.box_only;
  if (a.no_priors) o.focal_prior_fraction = o.center_prior_fraction = 0;
  o.method = a.method == "non-coplanar" ? calib::TsaiMethod::kNonCoplanar
             : a.method == "coplanar"   ? calib::TsaiMethod::kCoplanar
                                        : calib::TsaiMethod::kAuto;
  const calib::RigCalibrationResult r = calib::CalibrateRig(placements, display, o);
  if (!r.ok) {
    const std::string detail = r.reason.substr(r.reason.find(": ") == std::string::npos ? 0 : r.reason.find(": ") + 2);
    // the clicks file of the failed camera's first placement
    std::string file = a.clicks[0];
    for (size_t k = placements.size(); k-- > 0;)
      if (placements[k].clicks.cameras.count(r.failed_camera)) file = a.clicks[k];
    throw InputError(file, "cameras." + r.failed_camera, detail);
  }
  WriteCalibrationFile(a.out, r.calibration);

  nlohmann::json cams = nlohmann::json::array();
  for (const auto& c : r.cameras) {
    nlohmann::json params = nlohmann::json::object();
    for (size_t k = 0; k < c.tsai.param_names.size(); ++k)
      params[c.tsai.param_names[k]] = {{"value", c.tsai.params[k]}, {"sd", Finite(c.tsai.stddev[k])}};
    nlohmann::json suspects = nlohmann::json::array();
    for (const auto& s : c.suspects) {
      suspects.push_back({{"group", s.group},
                          {"index", s.index},
                          {"label", s.label},
                          {"error_px", s.error_px},
                          {"clicks", a.clicks[s.placement]}});
      std::fprintf(stderr, "mirrortrack: warning: %s: %s: %s[%d] (%s) is %.1f px off the fit: check that click\n",
                   a.clicks[s.placement].c_str(), s.camera.c_str(), s.group.c_str(), s.index, s.label.c_str(),
                   s.error_px);
    }
    if (c.focal_from_rig)
      std::fprintf(stderr,
                   "mirrortrack: warning: %s: its clicks leave the focal length open (one face of the box, no display "
                   "corner); it was taken from the other cameras. Click the box at a second place (another --box and "
                   "--clicks) to calibrate it fully\n",
                   c.name.c_str());
    nlohmann::json refined = nlohmann::json::object();
    if (c.refined) {
      static const char* kNames[8] = {"fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2"};
      const auto& m = c.refinement.model;
      const double v[8] = {m.camera_matrix(0, 0), m.camera_matrix(1, 1), m.camera_matrix(0, 2), m.camera_matrix(1, 2),
                           m.distortion[0],       m.distortion[1],       m.distortion[2],       m.distortion[3]};
      for (int k = 0; k < 8; ++k)
        refined[kNames[k]] = {{"value", v[k]},
                              {"sd", k < static_cast<int>(c.refinement.stddev.size()) ? Finite(c.refinement.stddev[k])
                                                                                      : nlohmann::json(nullptr)}};
    }
    nlohmann::json residuals = nlohmann::json::array();
    for (const auto& e : c.residuals)
      residuals.push_back({{"clicks", a.clicks[e.placement]},
                           {"group", e.group},
                           {"index", e.index},
                           {"label", e.label},
                           {"dx_px", e.error_px.x},
                           {"dy_px", e.error_px.y}});
    cams.push_back({{"name", c.name},
                    {"method", c.tsai.coplanar ? "coplanar" : "non-coplanar"},
                    {"points", c.points},
                    {"reflections", c.reflections},
                    {"display_corners", c.display_corners},
                    {"rms_px", c.tsai.rms_px},
                    {"max_px", c.tsai.max_px},
                    {"opencv_rms_px", c.opencv_rms_px},
                    {"converged", c.tsai.converged},
                    {"params", params},
                    {"focal_from_rig", c.focal_from_rig},
                    {"refined", refined},
                    {"suspects", suspects},
                    {"residuals", residuals}});
  }
  nlohmann::json pairs = nlohmann::json::array();
  for (const auto& p : r.pairs)
    pairs.push_back({{"first", p.first},
                     {"second", p.second},
                     {"baseline_mm", p.baseline_mm},
                     {"rotation_deg", p.rotation_deg},
                     {"common_points", p.common_points},
                     {"epipolar_rms_px", p.epipolar_rms_px}});
  nlohmann::json stood = nlohmann::json::array();
  for (const auto& p : r.placements)
    stood.push_back({{"clicks", a.clicks[p.placement]},
                     {"dx_mm", p.dx_mm},
                     {"dy_mm", p.dy_mm},
                     {"yaw_deg", p.yaw_deg},
                     {"sd_dx_mm", p.sd_dx_mm},
                     {"sd_dy_mm", p.sd_dy_mm},
                     {"sd_yaw_deg", p.sd_yaw_deg}});
  PrintSummary({{"command", "calibrate"}, {"out", a.out}, {"cameras", cams}, {"pairs", pairs}, {"placements", stood}});
  return 0;
}

}  // namespace

void AddCalibrateCommand(CLI::App& app, int& exit_code) {
  auto a = std::make_shared<CalibrateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "calibrate",
      "Tsai calibration of every camera in one or more clicks files (one per placement of the box): box points, their "
      "mirror images in the glass and the display corners, then the rig refined as one; writes the calibration "
      "(OpenCV model + Tsai section) and prints residuals, parameter standard deviations, suspect clicks and the "
      "stereo pairs");
  cmd->add_option("--box", a->boxes,
                  "Calibration box file (JSON, shared/spec); repeat with --clicks for each placement of the box "
                  "(a second placement, e.g. turned and moved to another marked place, fixes cameras that saw one face)")
      ->required()
      ->take_all();
  cmd->add_option("--clicks", a->clicks, "Clicks file (JSON, shared/spec) of the placement given by the --box in the same position")
      ->required()
      ->take_all();
  cmd->add_option("--out", a->out, "Calibration file to write (OpenCV FileStorage YAML)")->required();
  cmd->add_option("--method", a->method, "auto (by the points' geometry), non-coplanar (>= 11 points) or coplanar (>= 5)")
      ->check(CLI::IsMember({"auto", "non-coplanar", "coplanar"}))
      ->capture_default_str();
  cmd->add_option("--click-sigma", a->click_sigma_px, "Uncertainty of one click, pixels (1 sd per axis)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--display", a->display, "Display size W H in mm, when the box file has none")->expected(2);
  cmd->add_flag("--box-only", a->box_only, "Ignore reflections and display corners (for comparison)");
  cmd->add_flag("--no-priors", a->no_priors, "No webcam priors on focal length and principal point");
  cmd->callback([a, &exit_code] { exit_code = Guarded([&] { return RunCalibrate(*a); }); });
}

}  // namespace mt::cli
