#pragma once
// Scores one camera's detections against where the ground truth says the
// camera sees each fingertip: recall over the visible tips, precision over
// the detections, pixel errors of the matches. Matching is one-to-one,
// nearest first, within match_px.

#include <vector>

#include <opencv2/core.hpp>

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

DetectionScore ScoreDetections(const std::vector<cv::Point2d>& detected_px, const std::vector<cv::Point2d>& truth_px,
                               double match_px = 6.0);

}  // namespace mt::mirror
