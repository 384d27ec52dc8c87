#pragma once
// The mirror tracker wired together: a frame set's cameras run the 2D
// detector in parallel, correspondence and triangulation turn the detections
// into 3D fingertips, the tracker gives them ids and touch/hover. Every
// stage is timed; so is the whole frame set (its latency).

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/frame.h"
#include "engine/io/calibration_file.h"
#include "engine/mirror/detector.h"
#include "engine/stereo/correspondence.h"
#include "engine/track/tracker.h"

namespace mt::pipeline {

struct MirrorPipelineOptions {
  mirror::DetectorOptions detector;
  stereo::CorrespondenceOptions correspondence;
  track::TrackerOptions tracker;
  int low_res_factor = 4;   // 1: the same pipeline at full resolution (bench baseline)
  bool parallel = true;     // cameras on their own threads
};

struct MirrorFrameResult {
  int frame = 0;
  double time_s = 0;
  std::vector<std::vector<mirror::Detection>> detections;  // per camera
  std::vector<std::string> camera_errors;                  // per camera, "" when fine
  std::vector<stereo::Fingertip3d> fingertips;
  // The sight lines of the tips no 3D fingertip used, camera by camera,
  // each with its knuckle side and run of frames (the tracker's input).
  std::vector<track::SightLine> lone_tips;
  std::vector<track::TrackedTip> tracks;
  double detect_ms = 0, correspond_ms = 0, track_ms = 0, total_ms = 0;
};

class MirrorPipeline {
 public:
  // cameras: names in frame-set order; each must be in the calibration.
  MirrorPipeline(const Calibration& calibration, std::vector<std::string> cameras, MirrorPipelineOptions options);
  ~MirrorPipeline();
  const MirrorFrameResult& Process(const FrameSet& set);
  // The 3D stages alone, on detections from elsewhere (per camera).
  const MirrorFrameResult& ProcessDetections(int frame, double time_s, std::vector<std::vector<mirror::Detection>> detections);
  const std::vector<std::string>& cameras() const { return cameras_; }
  // Camera c's detector stages of the last Process (valid until the next;
  // stale for a camera whose frame failed, see camera_errors, and after
  // ProcessDetections).
  const mirror::DetectorStages& stages(size_t c) const;

 private:
  // set: the frames the detections came from (their pixels are evidence too); nullptr: none.
  void Finish(MirrorFrameResult& r, std::chrono::steady_clock::time_point t0, std::chrono::steady_clock::time_point t1,
              const FrameSet* set);
  std::vector<std::string> cameras_;
  std::vector<CameraModel> models_;
  DisplayGeometry display_;
  MirrorPipelineOptions options_;
  std::vector<std::unique_ptr<mirror::CameraDetector>> detectors_;
  // Per camera: last frame's lone tips (no 3D fingertip used them), each with
  // the frames in a row its camera has shown one there.
  std::vector<std::vector<std::pair<cv::Point2d, int>>> lone_;
  track::FingertipTracker tracker_;
  MirrorFrameResult result_;
};

}  // namespace mt::pipeline
