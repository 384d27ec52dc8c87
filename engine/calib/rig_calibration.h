#pragma once
// Calibration of every camera of a rig from one or more placements of the box on the
// display: each camera by Tsai's method from all the click groups it has —
// the box points, their mirror images in the glass (the known points
// (x, y, -z)) and the display corners — which together condition a low-angle
// camera far better than the box alone. Then the pairwise stereo geometry.

#include <string>
#include <vector>

#include "engine/calib/opencv_refine.h"
#include "engine/calib/tsai.h"
#include "engine/io/box_file.h"
#include "engine/io/calibration_file.h"
#include "engine/io/clicks_file.h"

namespace mt::calib {

enum class TsaiMethod { kAuto, kNonCoplanar, kCoplanar };

struct RigCalibrationOptions {
  TsaiOptions tsai;
  TsaiMethod method = TsaiMethod::kAuto;
  double click_sigma_px = 0.25;  // uncertainty of one click, pixels (1 sd per axis)
  bool use_reflections = true;   // use the clicked mirror images
  bool use_display_corners = true;
  // Weak webcam priors for cameras without a "sensor" entry (pixel units):
  // f about that of a 60 deg horizontal field of view, sd this fraction of it;
  // the principal point about the image centre, sd this fraction of the
  // width. They decide only what the clicks leave open. 0 = off.
  double focal_prior_fraction = 0.25;
  double center_prior_fraction = 0.05;
  // A camera whose focal length the clicks leave open (relative sd above
  // well_determined_focal_sd: one box face, no display corner) is solved
  // again with f ~ N(pooled f of the well-determined cameras, this fraction
  // of it): the rig's webcams are usually one model. 0 = off.
  double shared_focal_fraction = 0.05;
  double well_determined_focal_sd = 0.02;
  // Last, every camera refined in OpenCV's model (second radial term, aspect,
  // tangential terms under priors) and all cameras together, drawn about
  // rig-wide f and k1 (opencv_refine.h). The calibration file holds the
  // refined model; its tsai section is that model in Tsai's terms.
  bool refine_jointly = true;
  OpenCvRefineOptions refine;
  // With more than one placement: where each later placement really stood
  // (a box put down by hand is a millimetre or a degree off its mark, and
  // that alone would cost millimetres) is solved from all cameras, first
  // with the cameras of the first placement, then jointly with them.
  bool estimate_placements = true;
  void Check() const;
};

// A click whose residual is far beyond the rest: named, not averaged in.
struct SuspectClick {
  std::string camera;
  std::string group;   // "points", "reflections", "display_corners"
  int index = 0;       // into that list of the clicks file
  std::string label;   // e.g. "S3" or "BR"
  double error_px = 0;
  int placement = 0;   // which placement of the box (0 = the first clicks file)
};

// One click against the calibration written to the file.
struct PointResidual {
  int placement = 0;
  std::string group;   // "points", "reflections", "display_corners"
  int index = 0;
  std::string label;
  cv::Point2d error_px;  // projected - clicked
};

struct CameraReport {
  std::string name;
  int points = 0, reflections = 0, display_corners = 0;
  TsaiResult tsai;
  double opencv_rms_px = 0;            // cv::projectPoints of the exported model against the clicks
  double opencv_model_difference_px = 0;
  bool focal_from_rig = false;  // solved again with the focal prior pooled from the other cameras
  bool refined = false;         // the exported model is the joint refinement's
  OpenCvRefineResult refinement;
  std::vector<SuspectClick> suspects;
  std::vector<PointResidual> residuals;  // every click used, through the model in the file
};

struct StereoPairReport {
  std::string first, second;
  double baseline_mm = 0;
  double rotation_deg = 0;           // angle of the relative rotation
  cv::Matx33d second_from_first_R;   // x2 = R x1 + t
  cv::Vec3d second_from_first_t;
  int common_points = 0;
  double epipolar_rms_px = 0;        // distance of clicks in `second` from the epipolar lines of `first`
};

// Where a later placement stood against its box file (see opencv_refine.h).
struct PlacementReport {
  int placement = 0;  // 1 = the second clicks file
  double dx_mm = 0, dy_mm = 0, yaw_deg = 0;
  double sd_dx_mm = 0, sd_dy_mm = 0, sd_yaw_deg = 0;
};

struct RigCalibrationResult {
  bool ok = false;
  std::string reason;        // for the first camera that failed: "cam2: ..."
  std::string failed_camera;
  std::vector<CameraReport> cameras;
  std::vector<StereoPairReport> pairs;
  std::vector<PlacementReport> placements;  // placements after the first, when estimated
  Calibration calibration;   // as written to the calibration file
};

RigCalibrationResult CalibrateRig(const CalibrationBox& box, const Clicks& clicks, const DisplayGeometry& display,
                                  const RigCalibrationOptions& options);

// The box at more than one marked place, clicked in each: every camera is
// calibrated from all its clicks of all placements. A camera that sees one
// face of the box at one place usually sees two at another, and points
// spread over the display fix focal length and distortion far better (on
// simulated rigs a second placement halves the triangulation error). A
// camera may be missing from a placement; its image size must not change.
struct BoxPlacement {
  CalibrationBox box;  // points at this placement, display frame
  Clicks clicks;
};
RigCalibrationResult CalibrateRig(const std::vector<BoxPlacement>& placements, const DisplayGeometry& display,
                                  const RigCalibrationOptions& options);

}  // namespace mt::calib
