#include "engine/mirror/reflection_pairs.h"

#include <gtest/gtest.h>

namespace mt::mirror {
namespace {

EdgeLine Line(double m, double b, double y0, double y1) {
  EdgeLine l;
  l.m = m, l.b = b, l.y0 = y0, l.y1 = y1, l.sign = 1, l.strength = 80;
  return l;
}

TEST(PairReflections, EdgeAndItsMirrorImagePair) {
  // Finger edge leaning +15 deg ending at (100, 200); its reflection leaning
  // -15 deg starting 6 rows lower at the same column.
  double t = std::tan(15 * CV_PI / 180);
  EdgeLine finger = Line(t, 100 - t * 200, 150, 200);
  EdgeLine reflection = Line(-t, 100 + t * 206, 206, 240);
  auto pairs = PairReflections({finger, reflection}, nullptr, LineFrame{}, PairOptions{});
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0].finger, 0);
  EXPECT_EQ(pairs[0].reflection, 1);
  EXPECT_NEAR(pairs[0].angle_error_deg, 0, 1e-9);
}

TEST(PairReflections, EdgeWithoutReflectionIsDropped) {
  double t = std::tan(15 * CV_PI / 180);
  EdgeLine finger = Line(t, 100 - t * 200, 150, 200);
  // Below it only a line leaning the same way (a continuation, not a mirror image)...
  EdgeLine same = Line(t, 100 - t * 206, 206, 240);
  // ... and a mirror-leaning one 40 px to the side.
  EdgeLine aside = Line(-t, 140 + t * 206, 206, 240);
  EXPECT_TRUE(PairReflections({finger, same, aside}, nullptr, LineFrame{}, PairOptions{}).empty());
}

TEST(PairReflections, AnEndCutByTheWindowIsNotAnEnd) {
  double t = std::tan(15 * CV_PI / 180);
  EdgeLine finger = Line(t, 100 - t * 200, 150, 200);
  finger.open_bottom = true;
  EdgeLine reflection = Line(-t, 100 + t * 206, 206, 240);
  EXPECT_TRUE(PairReflections({finger, reflection}, nullptr, LineFrame{}, PairOptions{}).empty());
}

TEST(PairReflections, EachLineInOnePairTheCheapestWins) {
  double t = std::tan(10 * CV_PI / 180);
  EdgeLine finger = Line(t, 100 - t * 200, 150, 200);
  EdgeLine good = Line(-t, 100 + t * 204, 204, 240);
  EdgeLine worse = Line(-t * 0.4, 105 + t * 0.4 * 204, 204, 240);
  auto pairs = PairReflections({finger, good, worse}, nullptr, LineFrame{}, PairOptions{});
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0].reflection, 1);
}

}  // namespace
}  // namespace mt::mirror
