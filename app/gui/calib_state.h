#pragma once
// The 48-point calibration workflow's state: where the user has clicked each
// box point, its mirror image and the display corners in every camera, what
// to click next, undo/redo, predictions of the points not yet clicked, and
// the solved calibration with its residuals. Every change autosaves the
// clicks file (atomically), so a crash loses nothing; an existing file is
// resumed.

#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "engine/calib/rig_calibration.h"
#include "engine/io/box_file.h"
#include "engine/io/clicks_file.h"

namespace mt::gui {

enum class ClickGroup { kPoints = 0, kReflections = 1, kCorners = 2 };
const char* GroupName(ClickGroup g);  // as in the clicks file: points, reflections, display_corners

struct ClickTarget {
  ClickGroup group = ClickGroup::kPoints;
  int index = 0;
};

class CalibrationSession {
 public:
  CalibrationSession(CalibrationBox box, DisplayGeometry display, std::vector<std::string> cameras,
                     std::vector<cv::Size> image_sizes, std::string clicks_path);

  const CalibrationBox& box() const { return box_; }
  const Clicks& clicks() const { return clicks_; }
  const std::string& clicks_path() const { return clicks_path_; }
  int GroupSize(ClickGroup g) const { return g == ClickGroup::kCorners ? 4 : static_cast<int>(box_.points_in_display.size()); }
  // The known 3D point (display frame, mm) behind a target.
  cv::Point3d PointOf(ClickGroup g, int i) const;
  std::string LabelOf(ClickGroup g, int i) const;
  std::optional<cv::Point2d> Get(int cam, ClickGroup g, int i) const;
  bool Decided(int cam, ClickGroup g, int i) const;  // clicked, or marked not visible

  // The next target in this camera: the first undecided one (points, then
  // reflections, then corners); nullopt when all are decided.
  std::optional<ClickTarget> Next(int cam) const;
  // Sets the target (px) or marks it not visible (nullopt), autosaves.
  void Set(int cam, ClickTarget t, std::optional<cv::Point2d> px);
  // The clicked target nearest px within max_px, for dragging.
  std::optional<ClickTarget> Nearest(int cam, const cv::Point2d& px, double max_px) const;
  void Undo();
  void Redo();
  bool CanUndo() const { return !undo_.empty(); }
  bool CanRedo() const { return !redo_.empty(); }

  // Where a target should be, once this camera has 6 or more clicks: a pose
  // from them (solvePnP, a webcam-like focal length) projecting its point.
  std::optional<cv::Point2d> Predict(int cam, ClickTarget t) const;

  // Solves every camera (Tsai, all click groups); writes the calibration file
  // when it succeeds. Returns the result (also kept). With placements, from
  // all of them (this one among them, in their order).
  const calib::RigCalibrationResult& Solve(const std::string& calibration_path,
                                           const std::vector<calib::BoxPlacement>& placements = {});
  calib::BoxPlacement AsPlacement() const { return {box_, clicks_}; }
  const std::optional<calib::RigCalibrationResult>& result() const { return result_; }
  const std::vector<std::string>& cameras() const { return cameras_; }
  int ClickCount(int cam) const;

 private:
  std::vector<std::optional<cv::Point2d>>& List(int cam, ClickGroup g);
  const std::vector<std::optional<cv::Point2d>>& List(int cam, ClickGroup g) const;
  void Save() const;

  CalibrationBox box_;
  DisplayGeometry display_;
  std::vector<std::string> cameras_;
  std::string clicks_path_;
  Clicks clicks_;
  // Per camera, per group: which entries were decided "not visible" (null in
  // the file but no longer to be clicked).
  std::vector<std::array<std::vector<char>, 3>> decided_;
  struct Edit {
    int cam;
    ClickTarget t;
    std::optional<cv::Point2d> before, after;
    bool decided_before, decided_after;
  };
  std::vector<Edit> undo_, redo_;
  void Apply(const Edit& e, bool forward);
  std::optional<calib::RigCalibrationResult> result_;
};

// Sub-pixel refinement of a click on a dark dot (a box mark or its mirror
// image): the darkness-weighted centroid of the dot around the click. For a
// display corner, cv::cornerSubPix. Unchanged when there is too little contrast.
cv::Point2d RefineClick(const cv::Mat& image, const cv::Point2d& px, ClickGroup group, int radius_px = 7);

}  // namespace mt::gui
