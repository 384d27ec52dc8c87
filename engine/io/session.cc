#include "engine/io/session.h"

#include <cstdio>
#include <filesystem>

#include <opencv2/imgcodecs.hpp>

#include "engine/core/error.h"
#include "engine/io/atomic_file.h"
#include "engine/io/json_cursor.h"

namespace fs = std::filesystem;

namespace mt {

SessionInfo ReadSessionInfo(const std::string& dir) {
  const std::string path = (fs::path(dir) / "session.json").string();
  if (!fs::exists(path)) throw InputError(path, "", "missing: not a session directory");
  const nlohmann::json j = JsonCursor::ParseFile(path);
  JsonCursor root(j, path);
  SessionInfo info;
  const std::string kind = root.Get("kind").String();
  if (kind == "mirror") {
    info.kind = SessionKind::kMirror;
  } else if (kind == "depth") {
    info.kind = SessionKind::kDepth;
  } else {
    root.Get("kind").Fail("expected \"mirror\" or \"depth\", got \"" + kind + "\"");
  }
  info.frames = root.Get("frames").Int();
  if (info.frames < 0) root.Get("frames").Fail("must not be negative");
  if (root.Has("fps")) {
    info.fps = root.Get("fps").Number();
    if (info.fps <= 0) root.Get("fps").Fail("must be positive");
  }
  if (info.kind == SessionKind::kMirror) {
    JsonCursor cams = root.Get("cameras");
    for (size_t i = 0; i < cams.Size(); ++i) {
      std::string c = cams.At(i).String();
      if (c.empty() || c.find('/') != std::string::npos || c == "." || c == "..")
        cams.At(i).Fail("not a valid camera folder name");
      info.cameras.push_back(std::move(c));
    }
    if (info.cameras.empty()) cams.Fail("no cameras");
    if (root.Has("display")) {
      JsonCursor d = root.Get("display");
      info.display = {d.Get("width_mm").Number(), d.Get("height_mm").Number()};
      if (info.display.width_mm <= 0) d.Get("width_mm").Fail("must be positive");
      if (info.display.height_mm <= 0) d.Get("height_mm").Fail("must be positive");
    }
  } else {
    JsonCursor in = root.Get("intrinsics");
    info.intrinsics = {in.Get("fx").Number(), in.Get("fy").Number(), in.Get("cx").Number(), in.Get("cy").Number()};
    if (info.intrinsics.fx <= 0) in.Get("fx").Fail("must be positive");
    if (info.intrinsics.fy <= 0) in.Get("fy").Fail("must be positive");
    info.depth_units_mm = root.Has("depth_units_mm") ? root.Get("depth_units_mm").Number() : 1.0;
    if (info.depth_units_mm <= 0) root.Get("depth_units_mm").Fail("must be positive");
  }
  return info;
}

std::string SessionInfoToJson(const SessionInfo& info) {
  nlohmann::json j;
  j["frames"] = info.frames;
  j["fps"] = info.fps;
  if (info.kind == SessionKind::kMirror) {
    j["kind"] = "mirror";
    j["cameras"] = info.cameras;
    j["display"] = {{"width_mm", info.display.width_mm}, {"height_mm", info.display.height_mm}};
  } else {
    j["kind"] = "depth";
    j["intrinsics"] = {{"fx", info.intrinsics.fx}, {"fy", info.intrinsics.fy},
                       {"cx", info.intrinsics.cx}, {"cy", info.intrinsics.cy}};
    j["depth_units_mm"] = info.depth_units_mm;
  }
  return j.dump(2) + "\n";
}

void WriteSessionInfo(const std::string& dir, const SessionInfo& info) {
  fs::create_directories(dir);
  WriteFileAtomic((fs::path(dir) / "session.json").string(), SessionInfoToJson(info));
}

std::string FramePath(const std::string& dir, const std::string& camera, int index) {
  char name[32];
  std::snprintf(name, sizeof name, "%06d.png", index);
  return (fs::path(dir) / camera / name).string();
}

namespace {
// Reads one image; on failure returns empty and says why in `error`.
cv::Mat LoadImage(const std::string& path, int flags, std::string& error) {
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    error = "missing: " + path;
    return {};
  }
  cv::Mat img;
  try {
    img = cv::imread(path, flags);
  } catch (const cv::Exception&) {
    img.release();
  }
  if (img.empty()) error = "unreadable: " + path;
  return img;
}
}  // namespace

Frame LoadMirrorFrame(const std::string& dir, const std::string& camera, int index, double fps) {
  Frame f;
  f.time_s = index / fps;
  f.image = LoadImage(FramePath(dir, camera, index), cv::IMREAD_COLOR, f.error);
  return f;
}

DepthFrame LoadDepthFrame(const std::string& dir, int index) {
  DepthFrame f;
  std::string err_c, err_d;
  f.color = LoadImage(FramePath(dir, "color", index), cv::IMREAD_COLOR, err_c);
  f.depth = LoadImage(FramePath(dir, "depth", index), cv::IMREAD_ANYDEPTH, err_d);
  if (!f.depth.empty() && f.depth.type() != CV_16UC1) {
    f.depth.release();
    err_d = "not a 16-bit single-channel depth image: " + FramePath(dir, "depth", index);
  }
  f.error = !err_d.empty() ? err_d : err_c;
  return f;
}

Session OpenSession(const std::string& dir) {
  Session s;
  s.dir = dir;
  s.info = ReadSessionInfo(dir);
  const fs::path root(dir);
  if (fs::exists(root / "calibration.yaml")) s.calibration = ReadCalibrationFile((root / "calibration.yaml").string());
  if (fs::exists(root / "groundtruth.csv")) {
    s.has_groundtruth = true;
    if (s.info.kind == SessionKind::kMirror)
      s.groundtruth = ReadCsvRows<GroundTruthTipRow>((root / "groundtruth.csv").string());
    else
      s.depth_groundtruth = ReadCsvRows<DepthGroundTruthRow>((root / "groundtruth.csv").string());
  }
  if (fs::exists(root / "groundtruth_cameras.csv"))
    s.groundtruth_views = ReadCsvRows<GroundTruthViewRow>((root / "groundtruth_cameras.csv").string());
  return s;
}

}  // namespace mt
