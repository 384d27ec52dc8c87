#pragma once
// Named fingertips scored against the truth of one frame: each true tip is
// found by the nearest unused tip within match_px (any name), named right
// when that tip has its name; tips found for no truth are false.

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "engine/hand/hand_tracker.h"

namespace mt::hand {

struct TrueTip {
  int finger = -1;  // index into kFingers
  cv::Point2d px;
};

struct TipScore {
  int truths = 0, found = 0, named_right = 0, false_tips = 0, frames = 0;
  double error_sum_px = 0;
  void Add(const TipScore& o);
  double Found() const { return truths ? static_cast<double>(found) / truths : 0; }
  double Named() const { return found ? static_cast<double>(named_right) / found : 0; }
  double MeanErrorPx() const { return found ? error_sum_px / found : 0; }
  double FalsePerFrame() const { return frames ? static_cast<double>(false_tips) / frames : 0; }
};

TipScore ScoreTips(const std::vector<NamedTip>& tips, const std::vector<TrueTip>& truth, double match_px = 10.0);

// Index of a finger name in kFingers, or -1.
int FingerIndex(const std::string& name);

}  // namespace mt::hand
