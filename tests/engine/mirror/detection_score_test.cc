// Scoring 2D detections against the ground truth, and naming the stage where
// each missed tip was lost, on constructed detector stages.
#include <gtest/gtest.h>

#include "engine/mirror/detection_score.h"

namespace mt::mirror {
namespace {

TEST(ScoreDetections, MatchesOneToOneNearestFirstAndListsTheTruthsLeft) {
  // Two detections near the first truth: only one may take it; the second
  // truth is too far from both (6 px).
  const std::vector<cv::Point2d> found = {{100, 100}, {103, 100}};
  const std::vector<cv::Point2d> truth = {{102, 100}, {120, 100}};
  std::vector<int> unmatched;
  const DetectionScore s = ScoreDetections(found, truth, 6.0, &unmatched);
  EXPECT_EQ(s.matched, 1);
  EXPECT_DOUBLE_EQ(s.errors_px.at(0), 1.0) << "the nearer detection took it";
  EXPECT_EQ(unmatched, std::vector<int>{1});
  EXPECT_DOUBLE_EQ(s.Recall(), 0.5);
  EXPECT_DOUBLE_EQ(s.Precision(), 0.5);
}

// One window with its outcome and its area's lowest point.
void AddWindow(DetectorStages& st, cv::Rect roi, WindowOutcome outcome, cv::Point2d bottom = {-1, -1}) {
  st.rois.push_back(roi);
  st.roi_outcome.push_back(outcome);
  st.roi_bottom.push_back(bottom);
}

TEST(WhyMissed, NamesTheStageWhereATipWasLost) {
  DetectorStages st;
  const cv::Point2d tip(200, 150);
  EXPECT_EQ(WhyMissed(st, tip).cause, MissCause::kNoWindow);
  EXPECT_EQ(WhyMissed(st, tip).Name(), "no window");

  // Windows over it that failed: the furthest test any got to is named.
  AddWindow(st, {150, 80, 100, 100}, WindowOutcome::kSmallArea);
  AddWindow(st, {160, 90, 90, 90}, WindowOutcome::kWideEnd);
  AddWindow(st, {400, 80, 100, 100}, WindowOutcome::kTip, {450, 170});  // elsewhere: not over it
  Miss m = WhyMissed(st, tip);
  EXPECT_EQ(m.cause, MissCause::kWindow);
  EXPECT_EQ(m.outcome, WindowOutcome::kWideEnd);
  EXPECT_EQ(m.Name(), "window: wide end");

  // Another finger's tip in a window over it (further than 15 px) does not count ...
  AddWindow(st, {150, 60, 120, 120}, WindowOutcome::kTip, {240, 170});
  EXPECT_EQ(WhyMissed(st, tip).Name(), "window: wide end");
  // ... its own window's tip, 10 px off, does.
  AddWindow(st, {170, 70, 60, 90}, WindowOutcome::kTip, {210, 150});
  EXPECT_EQ(WhyMissed(st, tip).cause, MissCause::kOffTarget);
  EXPECT_EQ(WhyMissed(st, tip).Name(), "tip off target");

  // A tip candidate within 6 px that the detector did not report was dropped.
  Detection d;
  d.tip_px = {203, 151};
  st.tip_candidates.push_back(d);
  EXPECT_EQ(WhyMissed(st, tip).cause, MissCause::kDropped);
  EXPECT_EQ(WhyMissed(st, tip).Name(), "dropped");
  EXPECT_EQ(WhyMissed(st, {500, 400}).cause, MissCause::kNoWindow) << "far from every window";
}

}  // namespace
}  // namespace mt::mirror
