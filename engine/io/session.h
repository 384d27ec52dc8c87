#pragma once
// Session directories (shared/spec "Session directory"): a multi-camera
// mirror session or a depth-camera session, with optional calibration and
// ground truth. Frames are loaded on demand; a missing or unreadable frame
// comes back as a Frame with an error, never as an exception.

#include <optional>
#include <string>
#include <vector>

#include "engine/core/display.h"
#include "engine/core/frame.h"
#include "engine/io/calibration_file.h"
#include "engine/io/csv.h"

namespace mt {

enum class SessionKind { kMirror, kDepth };

struct DepthIntrinsics {
  double fx = 0, fy = 0, cx = 0, cy = 0;  // pixels
  bool operator==(const DepthIntrinsics&) const = default;
};

struct SessionInfo {
  SessionKind kind = SessionKind::kMirror;
  std::vector<std::string> cameras;  // mirror: camera folder names
  double fps = 30;
  int frames = 0;
  DisplayGeometry display;           // mirror
  DepthIntrinsics intrinsics;        // depth
  double depth_units_mm = 1.0;       // depth: mm per depth-image unit
};

struct DepthFrame {
  cv::Mat color;  // 8-bit BGR (may be empty: missing)
  cv::Mat depth;  // 16-bit, registered to colour, 0 = no data
  std::string error;
  bool ok() const { return !depth.empty(); }
};

SessionInfo ReadSessionInfo(const std::string& dir);
std::string SessionInfoToJson(const SessionInfo& info);
void WriteSessionInfo(const std::string& dir, const SessionInfo& info);

// dir/camera/000042.png
std::string FramePath(const std::string& dir, const std::string& camera, int index);

Frame LoadMirrorFrame(const std::string& dir, const std::string& camera, int index, double fps);
DepthFrame LoadDepthFrame(const std::string& dir, int index);

// Everything in a session directory. Throws InputError on a broken
// session.json, calibration.yaml or ground-truth file.
struct Session {
  std::string dir;
  SessionInfo info;
  std::optional<Calibration> calibration;                  // calibration.yaml
  std::vector<GroundTruthTipRow> groundtruth;              // mirror groundtruth.csv
  std::vector<GroundTruthViewRow> groundtruth_views;       // groundtruth_cameras.csv
  std::vector<DepthGroundTruthRow> depth_groundtruth;      // depth groundtruth.csv
  bool has_groundtruth = false;
};

Session OpenSession(const std::string& dir);

}  // namespace mt
