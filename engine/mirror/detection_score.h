#pragma once
// Scores one camera's detections against where the ground truth says the
// camera sees each fingertip: recall over the visible tips, precision over
// the detections, pixel errors of the matches. Matching is one-to-one,
// nearest first, within match_px. WhyMissed says where in the detector's
// stages a tip it did not find was lost.

#include <map>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "engine/mirror/detector.h"

namespace mt::mirror {

struct DetectionScore {
  int truths = 0;        // visible ground-truth tips
  int detections = 0;
  int matched = 0;
  std::vector<double> errors_px;  // of the matches
  void Add(const DetectionScore& other);
  double Recall() const { return truths ? static_cast<double>(matched) / truths : 1.0; }
  double Precision() const { return detections ? static_cast<double>(matched) / detections : 1.0; }
  double MedianErrorPx() const;
};

// unmatched (optional): set to the indices of the truths no detection matched.
DetectionScore ScoreDetections(const std::vector<cv::Point2d>& detected_px, const std::vector<cv::Point2d>& truth_px,
                               double match_px = 6.0, std::vector<int>* unmatched = nullptr);

// Where a visible tip that no detection matched was lost, in the order of
// the detector's stages:
//   kNoWindow   - no high-resolution window covers it (the low-resolution
//                 stages found no finger there);
//   kWindow     - the windows over it all failed; `outcome` is the test the
//                 furthest of them got to (WindowOutcome, in pipeline order);
//   kDropped    - a window found it (a tip candidate within match_px), but
//                 one per fingertip or the reflection-end rule removed it;
//   kOffTarget  - a window over it gave a tip, but further than match_px
//                 (and within off_target_px) from it.
// A window over it whose tip lies further than off_target_px is another
// finger's and does not count.
enum class MissCause { kNoWindow, kWindow, kDropped, kOffTarget };
struct Miss {
  MissCause cause = MissCause::kNoWindow;
  WindowOutcome outcome = WindowOutcome::kTip;  // kWindow: the furthest outcome
  std::string Name() const;                     // e.g. "no window", "window: flat end", "dropped", "tip off target"
};
Miss WhyMissed(const DetectorStages& stages, const cv::Point2d& truth_px, double match_px = 6.0,
               double off_target_px = 15.0);

// One camera's frame: its detector's detections (stages.detections) against
// the tips it sees, and (missed, optional) each tip no detection matched
// added to the count of its WhyMissed name.
DetectionScore ScoreFrame(const DetectorStages& stages, const std::vector<cv::Point2d>& truth_px,
                          std::map<std::string, int>* missed = nullptr, double match_px = 6.0);

}  // namespace mt::mirror
