#include "engine/mirror/detection_score.h"

#include <algorithm>
#include <tuple>

namespace mt::mirror {

void DetectionScore::Add(const DetectionScore& o) {
  truths += o.truths;
  detections += o.detections;
  matched += o.matched;
  errors_px.insert(errors_px.end(), o.errors_px.begin(), o.errors_px.end());
}

double DetectionScore::MedianErrorPx() const {
  if (errors_px.empty()) return 0.0;
  std::vector<double> e = errors_px;
  std::nth_element(e.begin(), e.begin() + static_cast<long>(e.size() / 2), e.end());
  return e[e.size() / 2];
}

DetectionScore ScoreDetections(const std::vector<cv::Point2d>& detected, const std::vector<cv::Point2d>& truth,
                               double match_px) {
  DetectionScore s;
  s.truths = static_cast<int>(truth.size());
  s.detections = static_cast<int>(detected.size());
  std::vector<std::tuple<double, int, int>> pairs;
  for (int i = 0; i < s.detections; ++i)
    for (int j = 0; j < s.truths; ++j) {
      double d = cv::norm(detected[i] - truth[j]);
      if (d <= match_px) pairs.emplace_back(d, i, j);
    }
  std::sort(pairs.begin(), pairs.end());
  std::vector<char> used_d(s.detections, 0), used_t(s.truths, 0);
  for (const auto& [d, i, j] : pairs) {
    if (used_d[i] || used_t[j]) continue;
    used_d[i] = used_t[j] = 1;
    ++s.matched;
    s.errors_px.push_back(d);
  }
  return s;
}

}  // namespace mt::mirror
