#include "engine/mirror/edge_lines.h"

#include <algorithm>
#include <cmath>
#include <vector>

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

// An unsigned edge map (a Canny map) grows the regions the same map as +1
// signs grows: on random sparse maps of every width (the row scan's SIMD
// tail), and on a view of a larger map.
TEST(GrowVerticalRegions, AnUnsignedMapGrowsAsItsPlusOneSigns) {
  cv::RNG rng(5);
  int chains_seen = 0;
  for (int t = 0; t < 40; ++t) {
    cv::Mat big(90, 120, CV_8U), r(90, 120, CV_8U), strength(90, 120, CV_16S);
    rng.fill(r, cv::RNG::UNIFORM, 0, 100);
    big = (r < 4 + t % 10) & 255;  // 4-13% edge pixels
    rng.fill(strength, cv::RNG::UNIFORM, -300, 300);
    const cv::Rect view(t % 7, t % 5, 17 + 2 * t, 60 + t % 20);
    const cv::Mat edges = big(view), g = strength(view);
    cv::Mat sign(edges.size(), CV_8S, cv::Scalar(0));
    sign.setTo(1, edges);
    const auto a = GrowVerticalRegions(sign, g, 3), b = GrowVerticalRegionsUnsigned(edges, g, 3);
    ASSERT_EQ(a.size(), b.size()) << "case " << t;
    for (size_t k = 0; k < a.size(); ++k) {
      EXPECT_EQ(a[k].sign, b[k].sign);
      EXPECT_EQ(a[k].y0, b[k].y0);
      EXPECT_EQ(a[k].xs, b[k].xs);
      EXPECT_EQ(a[k].strengths, b[k].strengths);
    }
    chains_seen += static_cast<int>(a.size());
  }
  EXPECT_GT(chains_seen, 100);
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

// The definition JoinBrokenLines follows, written the slow way: join the
// first joinable (upper, lower) pair in index order, then look again from
// the start, until no pair joins.
std::vector<EdgeLine> JoinFromTheStart(std::vector<EdgeLine> lines, const JoinOptions& o) {
  std::sort(lines.begin(), lines.end(), [](const EdgeLine& a, const EdgeLine& b) { return a.y0 < b.y0; });
  for (bool joined = true; joined;) {
    joined = false;
    for (size_t i = 0; i < lines.size() && !joined; ++i)
      for (size_t j = 0; j < lines.size() && !joined; ++j) {
        EdgeLine& a = lines[i];
        const EdgeLine& b = lines[j];
        const double gap = b.y0 - a.y1;
        if (i == j || a.sign != b.sign || gap < 0 || gap > o.gap_px) continue;
        if (std::abs(a.AngleDeg() - b.AngleDeg()) > o.angle_deg) continue;
        if (std::abs(a.X(b.y0) - b.X(b.y0)) > o.distance_px || std::abs(b.X(a.y1) - a.X(a.y1)) > o.distance_px) continue;
        if (std::max(a.strength, b.strength) / std::max(1e-9, std::min(a.strength, b.strength)) > o.strength_ratio) continue;
        const double total = a.n + b.n;
        a.strength = (a.strength * a.n + b.strength * b.n) / total;
        a.n += b.n, a.sy += b.sy, a.syy += b.syy, a.sx += b.sx, a.sxy += b.sxy, a.sxx += b.sxx;
        a.y1 = b.y1;
        a.Refit();
        lines.erase(lines.begin() + static_cast<long>(j));
        joined = true;
      }
  }
  return lines;
}

// Many short pieces of a few edges (chains of joins, pieces that could join
// two ways, single-row pieces sharing a row): the fast search joins exactly
// what looking again from the start joins.
TEST(JoinBrokenLines, JoinsWhatLookingAgainFromTheStartJoins) {
  cv::RNG rng(7);
  const JoinOptions o{8, 2.0, 6, 1.8};
  int joins = 0;
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<EdgeLine> pieces;
    const int edges = 1 + trial % 5;
    for (int e = 0; e < edges; ++e) {
      const double m = rng.uniform(-0.3, 0.3), b = rng.uniform(0.0, 40.0);
      for (int y = rng.uniform(0, 10); y < 120;) {
        const int len = rng.uniform(1, 12);
        // A piece's pixels: the edge's columns, rounded, with its sums.
        const double mp = m + rng.uniform(-0.05, 0.05), bp = b + rng.uniform(-1.5, 1.5);
        EdgeLine l;
        for (int r = y; r < y + len; ++r) {
          const double x = std::round(mp * r + bp);
          l.n += 1, l.sy += r, l.syy += double(r) * r, l.sx += x, l.sxy += x * r, l.sxx += x * x;
        }
        l.y0 = y, l.y1 = y + len - 1;
        l.strength = rng.uniform(60.0, 120.0);
        l.sign = rng.uniform(0, 4) == 0 ? -1 : 1;
        l.Refit();
        pieces.push_back(l);
        y += len + rng.uniform(0, 8);
      }
    }
    const auto fast = JoinBrokenLines(pieces, o);
    const auto slow = JoinFromTheStart(pieces, o);
    ASSERT_EQ(fast.size(), slow.size()) << "trial " << trial;
    for (size_t k = 0; k < fast.size(); ++k) {
      EXPECT_EQ(fast[k].y0, slow[k].y0);
      EXPECT_EQ(fast[k].y1, slow[k].y1);
      EXPECT_EQ(fast[k].m, slow[k].m);
      EXPECT_EQ(fast[k].b, slow[k].b);
      EXPECT_EQ(fast[k].strength, slow[k].strength);
    }
    joins += static_cast<int>(pieces.size() - fast.size());
  }
  EXPECT_GT(joins, 500);  // the pieces did join, many times
}

}  // namespace
}  // namespace mt::mirror
