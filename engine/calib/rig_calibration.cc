#include "engine/calib/rig_calibration.h"

#include <cmath>
#include <stdexcept>

#include <opencv2/calib3d.hpp>

#include "engine/calib/opencv_export.h"

namespace mt::calib {

void RigCalibrationOptions::Check() const {
  tsai.Check();
  if (!(click_sigma_px > 0)) throw std::invalid_argument("calibration: click sigma must be positive");
  if (focal_prior_fraction < 0 || center_prior_fraction < 0)
    throw std::invalid_argument("calibration: prior fractions must be >= 0");
}

namespace {

const char* kCornerLabels[4] = {"BL", "BR", "TR", "TL"};

struct Source {
  int placement = 0;
  std::string group;
  int index = 0;
};

struct Gathered {
  std::vector<TsaiPoint> points;
  std::vector<Source> source;  // placement, group and index of each point
};

// Appends one placement's clicks of one camera to *g.
void Gather(const CalibrationBox& box, const CameraClicks& cc, const DisplayGeometry& d, const RigCalibrationOptions& o,
            const std::string& cam, int placement, Gathered* gp, CameraReport* rep) {
  Gathered& g = *gp;
  // labels name the placement from the second one on: "S3@2"
  const std::string at = placement > 0 ? "@" + std::to_string(placement + 1) : "";
  auto label_of = [&](size_t i) { return (i < box.labels.size() ? box.labels[i] : std::to_string(i)) + at; };
  for (size_t i = 0; i < cc.points.size() && i < box.points_in_display.size(); ++i) {
    if (!cc.points[i]) continue;
    g.points.push_back({box.points_in_display[i], *cc.points[i], o.click_sigma_px, cam + " point " + label_of(i)});
    g.source.push_back({placement, "points", static_cast<int>(i)});
    ++rep->points;
  }
  if (o.use_reflections)
    for (size_t i = 0; i < cc.reflections.size() && i < box.points_in_display.size(); ++i) {
      if (!cc.reflections[i]) continue;
      const cv::Point3d& p = box.points_in_display[i];
      g.points.push_back({cv::Point3d(p.x, p.y, -p.z), *cc.reflections[i], o.click_sigma_px,
                          cam + " reflection " + label_of(i)});
      g.source.push_back({placement, "reflections", static_cast<int>(i)});
      ++rep->reflections;
    }
  if (o.use_display_corners) {
    const cv::Point3d corners[4] = {{0, 0, 0}, {d.width_mm, 0, 0}, {d.width_mm, d.height_mm, 0}, {0, d.height_mm, 0}};
    for (size_t i = 0; i < cc.display_corners.size() && i < 4; ++i) {
      if (!cc.display_corners[i]) continue;
      g.points.push_back({corners[i], *cc.display_corners[i], o.click_sigma_px,
                          cam + " display corner " + kCornerLabels[i] + at});
      g.source.push_back({placement, "display_corners", static_cast<int>(i)});
      ++rep->display_corners;
    }
  }
}

StereoPairReport Pair(const CameraModel& a, const CameraModel& b, const std::vector<BoxPlacement>& placements) {
  StereoPairReport p;
  p.first = a.name;
  p.second = b.name;
  p.second_from_first_R = b.cam_from_display_R * a.cam_from_display_R.t();
  p.second_from_first_t = b.cam_from_display_t - p.second_from_first_R * a.cam_from_display_t;
  p.baseline_mm = cv::norm(p.second_from_first_t);
  cv::Vec3d rvec;
  cv::Rodrigues(cv::Mat(p.second_from_first_R), rvec);
  p.rotation_deg = cv::norm(rvec) * 180 / CV_PI;
  // essential matrix E = [t]x R; lines in normalised coordinates, distances in pixels
  const cv::Vec3d& t = p.second_from_first_t;
  const cv::Matx33d tx(0, -t[2], t[1], t[2], 0, -t[0], -t[1], t[0], 0);
  const cv::Matx33d E = tx * p.second_from_first_R;
  double sum2 = 0;
  for (const BoxPlacement& pl : placements) {
    const auto ia = pl.clicks.cameras.find(a.name), ib = pl.clicks.cameras.find(b.name);
    if (ia == pl.clicks.cameras.end() || ib == pl.clicks.cameras.end()) continue;
    const CameraClicks &ca = ia->second, &cb = ib->second;
    for (size_t i = 0; i < ca.points.size() && i < cb.points.size(); ++i) {
      if (!ca.points[i] || !cb.points[i]) continue;
      std::vector<cv::Point2d> na, nb;
      cv::undistortPoints(std::vector<cv::Point2d>{*ca.points[i]}, na, a.camera_matrix, a.distortion);
      cv::undistortPoints(std::vector<cv::Point2d>{*cb.points[i]}, nb, b.camera_matrix, b.distortion);
      const cv::Vec3d l = E * cv::Vec3d(na[0].x, na[0].y, 1);
      const double d_norm = std::abs(l.dot(cv::Vec3d(nb[0].x, nb[0].y, 1))) / std::hypot(l[0], l[1]);
      const double d_px = d_norm * 0.5 * (b.camera_matrix(0, 0) + b.camera_matrix(1, 1));
      sum2 += d_px * d_px;
      ++p.common_points;
    }
  }
  p.epipolar_rms_px = p.common_points ? std::sqrt(sum2 / p.common_points) : 0;
  return p;
}

double RelativeFocalSd(const TsaiResult& r) {
  for (size_t i = 0; i < r.param_names.size(); ++i)
    if (r.param_names[i] == "f" && i < r.stddev.size() && r.params[i] > 0) return r.stddev[i] / r.params[i];
  return 0;
}

// f in pixels over the image width: comparable between cameras of any
// resolution and with or without a data sheet.
double FocalOverWidth(const TsaiCamera& c, cv::Size image_size) { return c.f / c.dpy() / image_size.width; }

// Every click of later placements moves with its placement's pose (display
// corners stay); the first placement defines the frame.
std::vector<int> MovesWith(const Gathered& g) {
  std::vector<int> m;
  for (const Source& s : g.source) m.push_back(s.placement > 0 && s.group != "display_corners" ? s.placement - 1 : -1);
  return m;
}

std::vector<PlacementPose> PosesAtMarks(const std::vector<BoxPlacement>& placements) {
  std::vector<PlacementPose> poses;
  for (size_t k = 1; k < placements.size(); ++k) {
    PlacementPose p;
    for (const auto& q : placements[k].box.points_in_display) p.pivot += cv::Point2d(q.x, q.y);
    if (!placements[k].box.points_in_display.empty()) p.pivot /= static_cast<double>(placements[k].box.points_in_display.size());
    poses.push_back(p);
  }
  return poses;
}

RigCalibrationResult CalibrateRigAt(const std::vector<BoxPlacement>& placements, const DisplayGeometry& display,
                                    const RigCalibrationOptions& o, std::vector<PlacementPose>* poses) {
  RigCalibrationResult res;
  res.calibration.display = display;
  struct Pending {
    const std::string* name;
    const CameraClicks* clicks;
    Gathered gathered;
    TsaiCamera constants;
    TsaiOptions options;
    CameraReport report;
  };
  std::vector<Pending> cams;
  auto solve = [&](Pending& c) {
    const auto& g = c.gathered;
    switch (o.method) {
      case TsaiMethod::kAuto: return CalibrateTsai(g.points, c.constants, c.options);
      case TsaiMethod::kNonCoplanar: return CalibrateTsaiNonCoplanar(g.points, c.constants, c.options);
      case TsaiMethod::kCoplanar: return CalibrateTsaiCoplanar(g.points, c.constants, c.options);
    }
    return TsaiResult{};
  };
  // every camera of any placement, in the order they first appear
  std::vector<std::pair<const std::string*, const CameraClicks*>> order;
  for (const BoxPlacement& pl : placements)
    for (const auto& [name, cc] : pl.clicks.cameras) {
      bool seen = false;
      for (const auto& [n, first] : order) {
        if (*n != name) continue;
        seen = true;
        if (first->image_size != cc.image_size) {
          res.reason = name + ": image size differs between placements";
          res.failed_camera = name;
          return res;
        }
      }
      if (!seen) order.emplace_back(&name, &cc);
    }
  for (const auto& [name_ptr, first] : order) {
    const std::string& name = *name_ptr;
    const CameraClicks& cc = *first;
    Pending c{&name, &cc, {}, TsaiCamera::FromSensor(cc.sensor, cc.image_size), o.tsai, {}};
    c.report.name = name;
    for (size_t k = 0; k < placements.size(); ++k) {
      const auto it = placements[k].clicks.cameras.find(name);
      if (it != placements[k].clicks.cameras.end())
        Gather(placements[k].box, it->second, display, o, name, static_cast<int>(k), &c.gathered, &c.report);
    }
    if (!cc.sensor) {
      const double f0 = (cc.image_size.width / 2.0) / std::tan(30 * CV_PI / 180);
      if (o.focal_prior_fraction > 0) {
        c.options.focal_prior_px = f0;
        c.options.focal_prior_sigma = o.focal_prior_fraction * f0;
      }
      if (o.center_prior_fraction > 0) c.options.center_prior_sigma_px = o.center_prior_fraction * cc.image_size.width;
    }
    c.report.tsai = solve(c);
    if (!c.report.tsai.ok) {
      res.reason = name + ": " + c.report.tsai.reason;
      res.failed_camera = name;
      res.cameras.push_back(std::move(c.report));
      return res;
    }
    cams.push_back(std::move(c));
  }
  // The rig's cameras share what one camera's clicks leave open: a camera
  // that sees a single face of the box cannot separate its focal length
  // from its distance, so it borrows a prior from the cameras that can
  // (pooled f over image width, weighted by their precision).
  if (o.shared_focal_fraction > 0) {
    double wsum = 0, fsum = 0;
    for (const auto& c : cams) {
      const double rel = RelativeFocalSd(c.report.tsai);
      if (rel <= 0 || rel > o.well_determined_focal_sd) continue;
      const double w = 1 / (rel * rel);
      wsum += w;
      fsum += w * FocalOverWidth(c.report.tsai.camera, c.clicks->image_size);
    }
    if (wsum > 0)
      for (auto& c : cams) {
        if (RelativeFocalSd(c.report.tsai) <= o.well_determined_focal_sd) continue;
        const double mean = fsum / wsum * c.clicks->image_size.width * c.constants.dpy();
        c.options.focal_prior_px = mean;
        c.options.focal_prior_sigma = o.shared_focal_fraction * mean;
        TsaiResult again = solve(c);
        if (again.ok) {
          c.report.tsai = std::move(again);
          c.report.focal_from_rig = true;
        }
      }
  }
  std::vector<OpenCvExport> exported;
  std::vector<RefineCamera> to_refine;
  for (auto& c : cams) {
    exported.push_back(ToOpenCvModel(c.report.tsai.camera, c.clicks->image_size, *c.name));
    RefineCamera rc{exported.back().model, c.gathered.points, o.refine, poses ? MovesWith(c.gathered) : std::vector<int>{}};
    rc.start.distortion[4] = 0;  // k3 is not refined
    if (!c.clicks->sensor) {
      rc.options.focal_prior_px = c.options.focal_prior_px;
      rc.options.focal_prior_sigma = c.options.focal_prior_sigma;
      rc.options.center_prior_sigma_px = c.options.center_prior_sigma_px;
      rc.options.nominal_center = {c.constants.cx_px, c.constants.cy_px};
    }
    to_refine.push_back(std::move(rc));
  }
  std::vector<OpenCvRefineResult> refined;
  if (o.refine_jointly) refined = RefineOpenCvModels(to_refine, poses);
  for (size_t i = 0; i < cams.size(); ++i) {
    Pending& c = cams[i];
    const std::string& name = *c.name;
    const Gathered& g = c.gathered;
    CameraReport& rep = c.report;
    for (int s : rep.tsai.suspects) {
      const Source& src = g.source[s];
      const std::string& label = g.points[s].label;
      rep.suspects.push_back({name, src.group, src.index, label.substr(label.rfind(' ') + 1),
                              cv::norm(rep.tsai.residuals_px[s]), src.placement});
    }
    const OpenCvExport& ex = exported[i];
    rep.opencv_model_difference_px = ex.max_model_difference_px;
    std::vector<cv::Point3d> w;
    for (const auto& p : g.points) w.push_back(p.world);
    const std::vector<cv::Point2d> px = ex.model.Project(w);
    double s2 = 0;
    for (size_t k = 0; k < px.size(); ++k) s2 += (px[k] - g.points[k].pixel).dot(px[k] - g.points[k].pixel);
    rep.opencv_rms_px = std::sqrt(s2 / px.size());
    CameraCalibration cal;
    cal.model = ex.model;
    TsaiCamera t = rep.tsai.camera;
    // the refinement is kept unless it fits the clicks clearly worse (it
    // cannot, short of a failed solve; this guards the file)
    if (!refined.empty() && std::isfinite(refined[i].rms_px) && refined[i].rms_px <= 1.5 * rep.opencv_rms_px + 0.05) {
      rep.refined = true;
      rep.refinement = refined[i];
      rep.opencv_rms_px = refined[i].rms_px;
      cal.model = refined[i].model;
      t = ToTsaiModel(cal.model, c.constants);
    }
    cal.reprojection_rms_px = rep.opencv_rms_px;
    const std::vector<cv::Point2d> final_px = cal.model.Project(w);
    for (size_t k = 0; k < final_px.size(); ++k) {
      const std::string& label = g.points[k].label;
      rep.residuals.push_back({g.source[k].placement, g.source[k].group, g.source[k].index,
                               label.substr(label.rfind(' ') + 1), final_px[k] - g.points[k].pixel});
    }
    cal.tsai = TsaiSection{t.f, t.kappa1, t.sx, t.cx_px, t.cy_px, t.dx_mm, t.dy_mm};
    res.calibration.cameras.push_back(cal);
    res.cameras.push_back(std::move(rep));
  }
  const auto& models = res.calibration.cameras;
  for (size_t i = 0; i < models.size(); ++i)
    for (size_t j = i + 1; j < models.size(); ++j)
      res.pairs.push_back(Pair(models[i].model, models[j].model, placements));
  res.ok = true;
  return res;
}

BoxPlacement Moved(const BoxPlacement& pl, const PlacementPose& p) {
  BoxPlacement out = pl;
  const double c = std::cos(p.yaw_rad), s = std::sin(p.yaw_rad);
  for (auto& q : out.box.points_in_display) {
    const double x = q.x - p.pivot.x, y = q.y - p.pivot.y;
    q.x = p.pivot.x + c * x - s * y + p.dx_mm;
    q.y = p.pivot.y + s * x + c * y + p.dy_mm;
  }
  return out;
}

}  // namespace

RigCalibrationResult CalibrateRig(const std::vector<BoxPlacement>& placements, const DisplayGeometry& display,
                                  const RigCalibrationOptions& o) {
  o.Check();
  if (placements.size() < 2 || !o.estimate_placements) return CalibrateRigAt(placements, display, o, nullptr);
  // the cameras from the first placement alone, then where the others stood
  const RigCalibrationResult first = CalibrateRigAt({placements[0]}, display, o, nullptr);
  if (!first.ok) return CalibrateRigAt(placements, display, o, nullptr);
  std::vector<PlacementPose> poses = PosesAtMarks(placements);
  std::vector<RefineCamera> held;
  for (const auto& cal : first.calibration.cameras) {
    RefineCamera rc{cal.model, {}, o.refine, {}};
    rc.options.hold_camera = true;
    rc.options.shared_focal_fraction = 0;  // nothing to share: the cameras stay
    CameraReport scratch;
    Gathered g;
    for (size_t k = 1; k < placements.size(); ++k) {
      const auto it = placements[k].clicks.cameras.find(cal.model.name);
      if (it != placements[k].clicks.cameras.end())
        Gather(placements[k].box, it->second, display, o, cal.model.name, static_cast<int>(k), &g, &scratch);
    }
    rc.points = g.points;
    rc.moves_with = MovesWith(g);
    held.push_back(std::move(rc));
  }
  RefineOpenCvModels(held, &poses);
  // every placement where it stood, then all cameras and placements together
  std::vector<BoxPlacement> moved = {placements[0]};
  for (size_t k = 1; k < placements.size(); ++k) moved.push_back(Moved(placements[k], poses[k - 1]));
  std::vector<PlacementPose> more = PosesAtMarks(moved);
  RigCalibrationResult res = CalibrateRigAt(moved, display, o, &more);
  for (size_t k = 0; k < poses.size(); ++k) {
    // first poses[k], then more[k]: both turn about the box's centroid (the
    // second pivot is the first one moved), so the shifts and turns add
    const PlacementPose& a = poses[k];
    const PlacementPose& b = more[k];
    PlacementReport r;
    r.placement = static_cast<int>(k) + 1;
    r.dx_mm = a.dx_mm + b.dx_mm;
    r.dy_mm = a.dy_mm + b.dy_mm;
    r.yaw_deg = (a.yaw_rad + b.yaw_rad) * 180 / CV_PI;
    r.sd_dx_mm = b.sd_dx_mm;
    r.sd_dy_mm = b.sd_dy_mm;
    r.sd_yaw_deg = b.sd_yaw_rad * 180 / CV_PI;
    res.placements.push_back(r);
  }
  return res;
}

RigCalibrationResult CalibrateRig(const CalibrationBox& box, const Clicks& clicks, const DisplayGeometry& display,
                                  const RigCalibrationOptions& o) {
  return CalibrateRig(std::vector<BoxPlacement>{{box, clicks}}, display, o);
}

}  // namespace mt::calib
