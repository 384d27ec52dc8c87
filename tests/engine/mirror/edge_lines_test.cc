#include "engine/mirror/edge_lines.h"

#include <gtest/gtest.h>

namespace mt::mirror {
namespace {

struct EdgeImage {
  cv::Mat sign{60, 60, CV_8S, cv::Scalar(0)};
  cv::Mat strength{60, 60, CV_16S, cv::Scalar(0)};
  void Set(int x, int y, int s = 100) {
    sign.at<int8_t>(y, x) = 1;
    strength.at<int16_t>(y, x) = static_cast<int16_t>(s);
  }
};

TEST(GrowVerticalRegions, EndTouchingAnotherEdgeStaysTwoRegions) {
  EdgeImage e;
  for (int y = 0; y <= 30; ++y) e.Set(10, y);          // A: straight down column 10
  for (int y = 0; y <= 12; ++y) e.Set(13 - y / 6, y);   // B: leans towards A, ends beside its middle
  auto chains = GrowVerticalRegions(e.sign, e.strength, 3);
  ASSERT_EQ(chains.size(), 2u);
  // A keeps all its rows; B stops where it meets A.
  EXPECT_EQ(chains[0].xs.size(), 31u);
  EXPECT_EQ(chains[1].xs.size(), 13u);
}

TEST(GrowVerticalRegions, HorizontalRunsDoNotCarryAnEdge) {
  EdgeImage e;
  for (int y = 0; y <= 20; ++y) e.Set(30, y);
  for (int x = 20; x <= 40; ++x) e.Set(x, 21);  // a horizontal edge crossing below
  for (int y = 22; y <= 40; ++y) e.Set(30, y);
  auto chains = GrowVerticalRegions(e.sign, e.strength, 3);
  ASSERT_EQ(chains.size(), 2u);  // broken at the crossing, joined later
  EXPECT_EQ(chains[0].y1(), 20);
  EXPECT_EQ(chains[1].y0, 22);
}

TEST(FitLines, StraightRegionIsOneExactLine) {
  EdgeChain c;
  c.y0 = 5;
  for (int i = 0; i < 40; ++i) {
    c.xs.push_back(static_cast<int>(std::lround(0.25 * (c.y0 + i) + 7)));
    c.strengths.push_back(80);
  }
  auto lines = FitLines({c}, LineFitOptions{5, 1.0, 1.8});
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_NEAR(lines[0].m, 0.25, 0.01);
  EXPECT_NEAR(lines[0].b, 7.0, 0.3);
  EXPECT_DOUBLE_EQ(lines[0].y0, 5);
  EXPECT_DOUBLE_EQ(lines[0].y1, 44);
}

TEST(FitLines, KinkAndStrengthStepSplit) {
  // A finger edge leaning right meeting its reflection leaning left ("<").
  EdgeChain v;
  for (int i = 0; i < 30; ++i) v.xs.push_back(20 + (i < 15 ? i / 2 : (29 - i) / 2)), v.strengths.push_back(90);
  auto lines = FitLines({v}, LineFitOptions{5, 1.0, 1.8});
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_GT(lines[0].AngleDeg(), 20);
  EXPECT_LT(lines[1].AngleDeg(), -20);
  // A straight edge whose strength halves: the finger above its dimmer reflection.
  EdgeChain s;
  for (int i = 0; i < 30; ++i) s.xs.push_back(20), s.strengths.push_back(i < 18 ? 120 : 50);
  lines = FitLines({s}, LineFitOptions{5, 1.0, 1.8});
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_DOUBLE_EQ(lines[0].y1, 17);
  EXPECT_DOUBLE_EQ(lines[1].y0, 18);
}

EdgeLine Segment(double m, double b, int y0, int y1, double strength = 80) {
  EdgeChain c;
  c.y0 = y0;
  for (int y = y0; y <= y1; ++y) c.xs.push_back(static_cast<int>(std::lround(m * y + b))), c.strengths.push_back(static_cast<int>(strength));
  return FitLines({c}, LineFitOptions{3, 5.0, 100})[0];
}

TEST(JoinBrokenLines, BrokenEdgeJoinsAndAParallelOneDoesNot) {
  JoinOptions o{8, 1.5, 6, 1.8};
  // One edge broken for four rows.
  auto joined = JoinBrokenLines({Segment(0.2, 10, 0, 20), Segment(0.2, 10, 25, 50)}, o);
  ASSERT_EQ(joined.size(), 1u);
  EXPECT_DOUBLE_EQ(joined[0].y0, 0);
  EXPECT_DOUBLE_EQ(joined[0].y1, 50);
  EXPECT_NEAR(joined[0].m, 0.2, 0.02);
  // The same gap but 6 px to the side: two fingers, not one edge.
  EXPECT_EQ(JoinBrokenLines({Segment(0.2, 10, 0, 20), Segment(0.2, 16, 25, 50)}, o).size(), 2u);
  // Too far apart along the edge.
  EXPECT_EQ(JoinBrokenLines({Segment(0.2, 10, 0, 20), Segment(0.2, 10, 30, 50)}, o).size(), 2u);
  // Directions disagree.
  EXPECT_EQ(JoinBrokenLines({Segment(0.0, 10, 0, 20), Segment(0.5, -2, 25, 50)}, o).size(), 2u);
}

}  // namespace
}  // namespace mt::mirror
