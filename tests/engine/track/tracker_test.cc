// The fingertip tracker on constructed measurements.
#include "engine/track/tracker.h"

#include <set>

#include <gtest/gtest.h>

namespace mt::track {
namespace {

stereo::Fingertip3d Tip(double x, double y, double z, std::optional<double> yaw_deg = std::nullopt) {
  stereo::Fingertip3d t;
  t.point_in_display = {x, y, z};
  t.views = 2;
  if (yaw_deg) t.direction = DirectionFromAngles(*yaw_deg, 45);
  return t;
}

// One fingertip offered twice by correspondence in most frames, 2.5 mm apart,
// the second with a wrong direction; returns the ids reported per frame.
std::vector<std::vector<int>> TwoHypotheses(TrackerOptions options) {
  FingertipTracker tracker(options);
  std::vector<std::vector<int>> ids;
  for (int f = 0; f < 20; ++f) {
    const double x = 100 + f;
    std::vector<stereo::Fingertip3d> m = {Tip(x, 50, 10, 80)};
    if (f % 3 != 0) m.push_back(Tip(x + 2.5, 51, 8, -50));
    ids.emplace_back();
    for (const auto& t : tracker.Update(f / 30.0, m)) ids.back().push_back(t.id);
  }
  return ids;
}

TEST(FingertipTracker, TwoHypothesesOfOneTipAreOneTrack) {
  std::set<int> seen;
  const auto ids = TwoHypotheses({});
  for (size_t f = 2; f < ids.size(); ++f) {
    ASSERT_EQ(ids[f].size(), 1u) << "frame " << f;
    seen.insert(ids[f][0]);
  }
  EXPECT_EQ(seen.size(), 1u);
  // Without the separation rule the second hypothesis becomes a ghost track.
  TrackerOptions no_rule;
  no_rule.min_separation_mm = 0;
  size_t most = 0;
  for (const auto& f : TwoHypotheses(no_rule)) most = std::max(most, f.size());
  EXPECT_GE(most, 2u);
}

TEST(FingertipTracker, TipsAFingerApartStayTwo) {
  // Two fingertips side by side (16 mm apart, a finger's thickness) pointing
  // differently are two tracks with their own ids.
  FingertipTracker tracker;
  std::vector<TrackedTip> out;
  for (int f = 0; f < 10; ++f) out = tracker.Update(f / 30.0, {Tip(200, 80, 2, 60), Tip(216, 80, 2, 120)});
  ASSERT_EQ(out.size(), 2u);
  EXPECT_NE(out[0].id, out[1].id);
}

}  // namespace
}  // namespace mt::track
