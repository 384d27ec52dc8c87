#pragma once
// Calibration quality as the tracker feels it: triangulate a grid over the
// display volume (z 0..40 mm) from noise-free projections through the true
// cameras, using the estimated cameras, and report the RMS 3D error.
// Also OpenCV's calibrateCamera on the same clicks, the baseline.

#include <opencv2/calib3d.hpp>

#include "engine/calib/rig_calibration.h"
#include "engine/sim/box_clicks.h"
#include "engine/stereo/triangulate.h"

namespace mt::testing {

inline double TriangulationRms(const std::vector<CameraModel>& truth, const std::vector<CameraModel>& estimate,
                               const DisplayGeometry& d, int* n_points = nullptr) {
  double s2 = 0;
  int n = 0;
  for (double z : {0.0, 10.0, 20.0, 30.0, 40.0})
    for (double x = 20; x <= d.width_mm - 20; x += 40)
      for (double y = 20; y <= d.height_mm - 20; y += 35) {
        const cv::Point3d p(x, y, z);
        std::vector<stereo::Observation> obs;
        for (size_t c = 0; c < truth.size(); ++c) {
          if (truth[c].ToCamera(p)[2] < 1) continue;
          const cv::Point2d px = truth[c].Project(p);
          if (truth[c].InImage(px)) obs.push_back({&estimate[c], px});
        }
        if (obs.size() < 2) continue;
        const auto t = stereo::Triangulate(obs);
        if (!t) continue;
        const cv::Point3d e = t->point_in_display - p;
        s2 += e.dot(e);
        ++n;
      }
  if (n_points) *n_points = n;
  return n ? std::sqrt(s2 / n) : 1e9;
}

// OpenCV's calibrateCamera, one view of known 3D points per camera (which
// needs an intrinsic guess: a typical webcam's 60 deg field of view, the
// image centre), default 5-coefficient distortion unless flags say
// otherwise (e.g. cv::CALIB_FIX_K3).
inline std::vector<CameraModel> OpenCvBaseline(const CalibrationBox& box, const Clicks& clicks, const DisplayGeometry& d,
                                               bool all_groups, int flags = 0) {
  std::vector<CameraModel> out;
  for (const auto& [name, cc] : clicks.cameras) {
    std::vector<cv::Point3f> obj;
    std::vector<cv::Point2f> img;
    for (size_t i = 0; i < cc.points.size(); ++i)
      if (cc.points[i]) {
        obj.emplace_back(box.points_in_display[i]);
        img.emplace_back(*cc.points[i]);
      }
    if (all_groups) {
      for (size_t i = 0; i < cc.reflections.size(); ++i)
        if (cc.reflections[i]) {
          const auto& p = box.points_in_display[i];
          obj.emplace_back(static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(-p.z));
          img.emplace_back(*cc.reflections[i]);
        }
      const cv::Point3f corners[4] = {{0, 0, 0}, {static_cast<float>(d.width_mm), 0, 0},
                                      {static_cast<float>(d.width_mm), static_cast<float>(d.height_mm), 0},
                                      {0, static_cast<float>(d.height_mm), 0}};
      for (size_t i = 0; i < cc.display_corners.size(); ++i)
        if (cc.display_corners[i]) {
          obj.push_back(corners[i]);
          img.emplace_back(*cc.display_corners[i]);
        }
    }
    const double f0 = 0.866 * cc.image_size.width;  // (w/2) / tan(30 deg)
    cv::Mat K = (cv::Mat_<double>(3, 3) << f0, 0, (cc.image_size.width - 1) / 2.0, 0, f0,
                 (cc.image_size.height - 1) / 2.0, 0, 0, 1);
    cv::Mat D = cv::Mat::zeros(1, 5, CV_64F);
    std::vector<cv::Mat> rv, tv;
    cv::calibrateCamera(std::vector<std::vector<cv::Point3f>>{obj}, std::vector<std::vector<cv::Point2f>>{img},
                        cc.image_size, K, D, rv, tv, cv::CALIB_USE_INTRINSIC_GUESS | flags);
    CameraModel m;
    m.name = name;
    m.image_size = cc.image_size;
    m.camera_matrix = cv::Matx33d(K);
    m.distortion = cv::Vec<double, 5>(D.ptr<double>());
    cv::Mat R;
    cv::Rodrigues(rv[0], R);
    m.cam_from_display_R = cv::Matx33d(R);
    m.cam_from_display_t = cv::Vec3d(tv[0].ptr<double>());
    out.push_back(m);
  }
  return out;
}

// Several placements of the box as one: their points in one box, each
// camera's clicks appended in the same order (for OpenCV, which takes known
// points of one view).
inline std::pair<CalibrationBox, Clicks> MergePlacements(const std::vector<calib::BoxPlacement>& placements) {
  CalibrationBox box = placements.at(0).box;
  Clicks clicks = placements[0].clicks;
  for (auto& [name, cc] : clicks.cameras) {
    cc.points.resize(box.points_in_display.size());
    cc.reflections.resize(box.points_in_display.size());
  }
  for (size_t k = 1; k < placements.size(); ++k) {
    const size_t n0 = box.points_in_display.size(), n = placements[k].box.points_in_display.size();
    for (const auto& p : placements[k].box.points_in_display) box.points_in_display.push_back(p);
    for (auto& [name, cc] : clicks.cameras) {
      cc.points.resize(n0 + n);
      cc.reflections.resize(n0 + n);
      const auto it = placements[k].clicks.cameras.find(name);
      if (it == placements[k].clicks.cameras.end()) continue;
      for (size_t i = 0; i < n; ++i) {
        if (i < it->second.points.size()) cc.points[n0 + i] = it->second.points[i];
        if (i < it->second.reflections.size()) cc.reflections[n0 + i] = it->second.reflections[i];
      }
      for (size_t i = 0; i < cc.display_corners.size() && i < it->second.display_corners.size(); ++i)
        if (!cc.display_corners[i]) cc.display_corners[i] = it->second.display_corners[i];
    }
  }
  box.labels.clear();
  return {box, clicks};
}

// The best OpenCV does on these clicks over three usual choices of its
// flags (picked per rig with the truth, which no user could): default,
// k3 fixed, and k3 fixed with no tangential terms and a fixed aspect ratio.
// default_flags_rms, when given, receives the default flags' figure.
inline double BestOpenCvTriangulationRms(const std::vector<CameraModel>& truth, const CalibrationBox& box,
                                         const Clicks& clicks, const DisplayGeometry& d, bool all_groups,
                                         double* default_flags_rms = nullptr) {
  double best = 1e300;
  const int choices[3] = {0, cv::CALIB_FIX_K3, cv::CALIB_FIX_K3 | cv::CALIB_ZERO_TANGENT_DIST | cv::CALIB_FIX_ASPECT_RATIO};
  for (const int flags : choices) {
    const double rms = TriangulationRms(truth, OpenCvBaseline(box, clicks, d, all_groups, flags), d);
    if (flags == 0 && default_flags_rms) *default_flags_rms = rms;
    best = std::min(best, rms);
  }
  return best;
}

}  // namespace mt::testing
