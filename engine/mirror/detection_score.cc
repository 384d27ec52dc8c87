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
                               double match_px, std::vector<int>* unmatched) {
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
  if (unmatched) {
    unmatched->clear();
    for (int j = 0; j < s.truths; ++j)
      if (!used_t[j]) unmatched->push_back(j);
  }
  return s;
}

std::string Miss::Name() const {
  switch (cause) {
    case MissCause::kNoWindow: return "no window";
    case MissCause::kWindow: return std::string("window: ") + kWindowOutcomeNames[static_cast<int>(outcome)];
    case MissCause::kDropped: return "dropped";
    case MissCause::kOffTarget: return "tip off target";
  }
  return "?";
}

Miss WhyMissed(const DetectorStages& st, const cv::Point2d& p, double match_px, double off_target_px) {
  Miss m;
  for (const Detection& d : st.tip_candidates)
    if (cv::norm(d.tip_px - p) <= match_px) return {MissCause::kDropped, WindowOutcome::kTip};
  int furthest = -1;
  bool tip_near = false;
  const size_t n = std::min({st.rois.size(), st.roi_outcome.size(), st.roi_bottom.size()});
  for (size_t i = 0; i < n; ++i) {
    // The window, and the few pixels around it its tip may be moved by (the
    // tip is placed round the finger's rounded end from the area's lowest rows).
    const cv::Rect r(st.rois[i].x - 3, st.rois[i].y - 3, st.rois[i].width + 6, st.rois[i].height + 6);
    if (!r.contains(cv::Point(cvRound(p.x), cvRound(p.y)))) continue;
    const WindowOutcome o = st.roi_outcome[i];
    if (o == WindowOutcome::kTip) {
      if (cv::norm(st.roi_bottom[i] - p) > off_target_px) continue;  // another finger's
      tip_near = true;
    }
    furthest = std::max(furthest, static_cast<int>(o));
  }
  if (tip_near) return {MissCause::kOffTarget, WindowOutcome::kTip};
  if (furthest < 0) return m;
  return {MissCause::kWindow, static_cast<WindowOutcome>(furthest)};
}

DetectionScore ScoreFrame(const DetectorStages& stages, const std::vector<cv::Point2d>& truth,
                          std::map<std::string, int>* missed, double match_px) {
  std::vector<cv::Point2d> found;
  for (const Detection& d : stages.detections) found.push_back(d.tip_px);
  std::vector<int> unmatched;
  const DetectionScore s = ScoreDetections(found, truth, match_px, &unmatched);
  if (missed)
    for (int k : unmatched) ++(*missed)[WhyMissed(stages, truth[static_cast<size_t>(k)], match_px).Name()];
  return s;
}

}  // namespace mt::mirror
