#pragma once
// `train`: fits the tracker's thresholds to sessions with ground truth.
// Frames are loaded once; then a coordinate search over each option table
// re-runs the real detector (mirror sessions) or hand tracker (depth
// sessions) over every frame and keeps a change only when the score rises.
// The score is what the issues measure, folded into one number:
//   mirror: F1 of the per-camera detections (a detection within 6 px of a
//           visible true tip) minus 0.002 x the median error in px;
//   depth:  tips named right / (true tips + false tips).
// Coordinate search is greedy and local: it finds a better setting near the
// start, not the best one, and the gain holds only for scenes like those
// trained on (the report gives the before/after score of every session).

#include <functional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "engine/hand/tip_score.h"
#include "engine/io/session.h"
#include "engine/mirror/detection_score.h"
#include "engine/mirror/mirror_geometry.h"
#include "engine/pipeline/settings.h"

namespace mt::pipeline {

// One mirror session in memory: per camera its geometry, frames and the
// visible true tips of each frame.
struct MirrorTrainSet {
  std::string dir;
  struct Camera {
    std::string name;
    mirror::MirrorGeometry geometry;
    std::vector<cv::Mat> frames;                   // empty Mat: missing frame
    std::vector<std::vector<cv::Point2d>> truth;   // per frame
  };
  std::vector<Camera> cameras;
};

struct DepthTrainSet {
  std::string dir;
  DepthIntrinsics intrinsics;
  double depth_units_mm = 1;
  std::vector<DepthFrame> frames;
  std::vector<std::vector<hand::TrueTip>> truth;   // per frame
};

// Loads a session with ground truth (InputError when it has none, or no
// calibration for a mirror session). max_frames > 0 keeps the first ones.
MirrorTrainSet LoadMirrorTrainSet(const Session& session, int max_frames);
DepthTrainSet LoadDepthTrainSet(const Session& session, int max_frames);

mirror::DetectionScore ScoreDetector(const MirrorTrainSet& set, const mirror::DetectorOptions& options);
hand::TipScore ScoreHand(const DepthTrainSet& set, const hand::HandOptions& options);
double Objective(const mirror::DetectionScore& s);
double Objective(const hand::TipScore& s);

struct TrainOptions {
  int rounds = 2;            // passes over the option table
  int max_frames = 0;        // per session, 0 = all
};

struct TrainedSetting {
  std::string section, name;
  double from = 0, to = 0;
};

struct SessionResult {
  std::string dir;
  double before = 0, after = 0;   // objective
  double recall_before = 0, recall_after = 0, precision_before = 0, precision_after = 0;  // mirror
  double median_px_before = 0, median_px_after = 0;                                      // mirror
  double found_before = 0, found_after = 0, named_before = 0, named_after = 0;           // depth
};

struct TrainReport {
  Settings settings;
  std::vector<TrainedSetting> changed;
  std::vector<SessionResult> sessions;
  int evaluations = 0;
};

// progress(done, total) after each evaluation.
TrainReport Train(const std::vector<std::string>& session_dirs, const Settings& start, const TrainOptions& options,
                  const std::function<void(int, int)>& progress = {});

// The candidate values coordinate search tries for one option: steps of
// 0.6x..1.6x about the current value (additive steps of the range where the
// value is 0), clamped to [min, max], the current value left out.
std::vector<double> CandidateValues(double value, double min, double max);

}  // namespace mt::pipeline
