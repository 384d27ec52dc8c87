// The fingertip tracker on constructed measurements.
#include "engine/track/tracker.h"
#include "engine/track/track_score.h"

#include <set>

#include <gtest/gtest.h>

namespace mt::track {
namespace {

stereo::Fingertip3d Tip(double x, double y, double z, std::optional<double> yaw_deg = std::nullopt) {
  stereo::Fingertip3d t;
  t.point_in_display = {x, y, z};
  t.views = 2;
  t.cost = 1.4;  // a two-view tip that a third camera is silent about (correspondence's cost), as ghosts are
  if (yaw_deg) t.direction = DirectionFromAngles(*yaw_deg, 45);
  return t;
}

// One fingertip offered twice by correspondence in most frames, `apart` mm
// apart (along x), the second with a wrong direction; returns the ids
// reported per frame.
std::vector<std::vector<int>> TwoHypotheses(TrackerOptions options, double apart = 2.5) {
  FingertipTracker tracker(options);
  std::vector<std::vector<int>> ids;
  for (int f = 0; f < 20; ++f) {
    const double x = 100 + f;
    std::vector<stereo::Fingertip3d> m = {Tip(x, 50, 10, 80)};
    if (f % 3 != 0) m.push_back(Tip(x + apart, 50, 10, -50));
    ids.emplace_back();
    for (const auto& t : tracker.Update(f / 30.0, m)) ids.back().push_back(t.id);
  }
  return ids;
}

TEST(FingertipTracker, TwoHypothesesOfOneTipAreOneTrack) {
  // 2.5 mm, and 12 mm (where end to end the id switches were: two tracks on
  // one tip, 11-12 mm apart, trading it) apart.
  for (double apart : {2.5, 12.0}) {
    std::set<int> seen;
    const auto ids = TwoHypotheses({}, apart);
    for (size_t f = 2; f < ids.size(); ++f) {
      ASSERT_EQ(ids[f].size(), 1u) << "frame " << f << ", " << apart << " mm apart";
      seen.insert(ids[f][0]);
    }
    EXPECT_EQ(seen.size(), 1u) << apart << " mm apart";
  }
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

// A finger moving at 300 mm/s stops while hidden for ten frames and shows
// again where it stopped: the prediction slows down while it is not seen,
// so it is the same track (without the slowing down the prediction would
// have flown on 100 mm and the finger come back as a new id).
std::set<int> StopWhileHidden(TrackerOptions options) {
  FingertipTracker tracker(options);
  std::set<int> ids;
  double x = 100;
  for (int f = 0; f < 40; ++f) {
    if (f < 15) x += 10;  // 10 mm a frame at 30 frames/s
    std::vector<stereo::Fingertip3d> m;
    if (f < 15 || f >= 25) m.push_back(Tip(x, 80, 5, 0));
    for (const auto& t : tracker.Update(f / 30.0, m)) ids.insert(t.id);
  }
  return ids;
}

// Two wrong measurements in a row (a two-view hypothesis up the finger,
// 10-20 mm off) swing a track's velocity so that its prediction runs off
// from the finger by more than the gate: the right measurement that comes
// next is still near where the track is, and stays its.
TEST(FingertipTracker, AWrongMeasurementDoesNotThrowTheTrackOffItsFinger) {
  FingertipTracker tracker;
  std::set<int> ids;
  for (int f = 0; f < 40; ++f) {
    const double x = 100 + f;
    const double off = f == 20 ? 10 : f == 21 ? 20 : 0;
    std::vector<stereo::Fingertip3d> m = {Tip(x + 0.5 * off, 50 - off, 20, 90)};
    m[0].views = 3;  // reported at once (a new track too)
    for (const auto& t : tracker.Update(f / 30.0, m)) {
      ids.insert(t.id);
      if (f == 23) {
        EXPECT_NEAR(t.position.y, 50, 6);  // back on the finger
      }
    }
  }
  EXPECT_EQ(ids.size(), 1u);
}

// A finger moving along x at 180 mm/s, seen in 3D for 40 frames; then for
// six frames two cameras see only a still ghost (a knuckle) 9 mm from
// where the finger was (within the gate) while a third camera still sees the
// finger (its sight line); then the finger is seen in 3D again. Returns the
// ids reported within 10 mm of the finger.
std::set<int> GhostBehindAMovingFinger(TrackerOptions options) {
  FingertipTracker tracker(options);
  std::set<int> ids;
  for (int f = 0; f < 60; ++f) {
    const cv::Point3d tip(100 + 6 * f, 80, 25);
    std::vector<stereo::Fingertip3d> m;
    std::vector<SightLine> rays;
    if (f < 40 || f >= 46) {
      m.push_back(Tip(tip.x, tip.y, tip.z, 0));
    } else {
      m.push_back(Tip(336, 88, 22, 0));
      const cv::Vec3d origin(tip.x, -300, 40), to(tip.x, tip.y, tip.z);
      rays.push_back({origin, (to - origin) / cv::norm(to - origin)});
    }
    for (const auto& t : tracker.Update(f / 30.0, m, rays))
      if (cv::norm(cv::Vec3d(t.position - tip)) < 10) ids.insert(t.id);
  }
  return ids;
}

TEST(FingertipTracker, AStillGhostDoesNotStopATrackWhoseFingerOneCameraStillSees) {
  EXPECT_EQ(GhostBehindAMovingFinger({}).size(), 1u);
  TrackerOptions off;
  off.single_view_over_mm = 0;
  EXPECT_EQ(GhostBehindAMovingFinger(off).size(), 2u) << "the track stops on the ghost; the finger gets a new id";
  TrackerOptions nervous;
  nervous.single_view_steady = 0;  // never steady enough: the sight line never beats the 3D match
  EXPECT_EQ(GhostBehindAMovingFinger(nervous).size(), 2u);
}

// A finger moving at 150 mm/s straight along one camera's line of sight,
// seen in 3D for 30 frames; then for ten frames only that camera sees it.
// Its sight line is then the same every frame: it does not show the motion.
// Returns how many frames report the finger more than 10 mm from where it is.
int FarReportsAlongASightLine(TrackerOptions options) {
  FingertipTracker tracker(options);
  int far = 0;
  const cv::Vec3d origin(300, -300, 40), start(300, 20, 25);
  const cv::Vec3d dir = (start - origin) / cv::norm(start - origin);
  for (int f = 0; f < 40; ++f) {
    const cv::Vec3d at = start + 5.0 * f * dir;
    const cv::Point3d tip(at[0], at[1], at[2]);
    std::vector<stereo::Fingertip3d> m;
    std::vector<SightLine> rays;
    if (f < 30)
      m.push_back(Tip(tip.x, tip.y, tip.z, 90));
    else
      rays.push_back({origin, dir});
    for (const auto& t : tracker.Update(f / 30.0, m, rays))
      if (cv::norm(cv::Vec3d(t.position - tip)) > 10) ++far;
  }
  return far;
}

TEST(FingertipTracker, ATrackDoesNotFollowASightLineAlongWhichItsFingerMoves) {
  const int with_limit = FarReportsAlongASightLine({});
  TrackerOptions unlimited;
  unlimited.single_view_drift_mm = 0;
  const int without = FarReportsAlongASightLine(unlimited);
  EXPECT_LE(with_limit, 2) << "the line is followed while the finger can have moved along it by 8 mm at most";
  EXPECT_GE(without, 6) << "followed to the end of single_view_max_frames, falling ever further behind";
  EXPECT_LT(with_limit, without);
}

TEST(FingertipTracker, AFingerThatStopsWhileHiddenKeepsItsId) {
  EXPECT_EQ(StopWhileHidden({}).size(), 1u);
  TrackerOptions flying;
  flying.coast_decay = 1;
  flying.revive_max_s = 0;  // (the id would come back by revival: AFingerFoundAgain...)
  EXPECT_EQ(StopWhileHidden(flying).size(), 2u);
}

// A finger seen for `seen` frames at (200, 80, 5), hidden for `hidden`
// frames, then seen again `moved` mm further along x: the ids reported
// before and after the gap. Another finger far away stays in view.
std::pair<std::set<int>, std::set<int>> LostAndFound(TrackerOptions options, int seen, int hidden, double moved) {
  FingertipTracker tracker(options);
  std::set<int> before, after;
  for (int f = 0; f < seen + hidden + 20; ++f) {
    std::vector<stereo::Fingertip3d> m = {Tip(400, 200, 0, 90)};
    if (f < seen) m.push_back(Tip(200, 80, 5, 90));
    if (f >= seen + hidden) m.push_back(Tip(200 + moved, 80, 5, 90));
    for (const auto& t : tracker.Update(f / 30.0, m))
      if (t.position.x < 300 && (f < seen || f >= seen + hidden)) (f < seen ? before : after).insert(t.id);
  }
  return {before, after};
}

TEST(FingertipTracker, AFingerFoundAgainNearWhereItWasLostKeepsItsId) {
  // Hidden 1.5 s (past max_missed_frames: its track ended), back 30 mm on.
  const auto [before, after] = LostAndFound({}, 30, 45, 30);
  ASSERT_EQ(before.size(), 1u);
  EXPECT_EQ(after, before);
  // Each limit of the revival, past it: a new id.
  TrackerOptions off;
  off.revive_max_s = 0;
  auto [b0, a0] = LostAndFound(off, 30, 45, 30);
  ASSERT_EQ(a0.size(), 1u);
  EXPECT_NE(*a0.begin(), *b0.begin()) << "revival off";
  auto [b1, a1] = LostAndFound({}, 30, 45, 150);  // 20 + 100 x 1.5 = 170, capped at 110 mm
  EXPECT_NE(*a1.begin(), *b1.begin()) << "further than revive_max_mm";
  auto [b2, a2] = LostAndFound({}, 30, 400, 10);  // 13.3 s
  EXPECT_NE(*a2.begin(), *b2.begin()) << "gone longer than revive_max_s";
  // Hidden 6 frames, reported again 7 frames (0.23 s) after it was last
  // seen: the revival gate is 43 mm there, the gate of the track itself 20.
  auto [b3, a3] = LostAndFound({}, 30, 6, 38);
  EXPECT_EQ(a3, b3) << "a live track no longer reported, met outside its gate";
  auto [b4, a4] = LostAndFound({}, 30, 6, 48);
  EXPECT_NE(*a4.begin(), *b4.begin()) << "outside the revival gate at 0.1 s";
  // A flash (seen 5 frames, under revive_min_hits) does not hand on its id.
  auto [b5, a5] = LostAndFound({}, 5, 45, 10);
  ASSERT_EQ(b5.size(), 1u);
  EXPECT_NE(*a5.begin(), *b5.begin()) << "a ghost's id";
  // A finger tracked only 7 frames before it was lost (found late, at a
  // high hover) is not a flash: its id is handed on.
  auto [b7, a7] = LostAndFound({}, 7, 45, 10);
  ASSERT_EQ(b7.size(), 1u);
  EXPECT_EQ(a7, b7) << "seen revive_min_hits frames or more";
}

// A finger at (200, 80, 5) seen from frame `from` for 30 frames, then lost
// for 45 (its track ends): its id.
int SeenThenLost(FingertipTracker& tracker, int from) {
  int id = -1;
  for (int f = from; f < from + 30; ++f)
    for (const auto& t : tracker.Update(f / 30.0, {Tip(200, 80, 5, 90)})) id = t.id;
  for (int f = from + 30; f < from + 75; ++f) tracker.Update(f / 30.0, {});
  return id;
}

TEST(FingertipTracker, ALostIdGoesToTheNearestNewTrackOnly) {
  // One finger lost; two appear, 10 and 25 mm from where it was: the nearer
  // takes its id, the other a new one.
  FingertipTracker tracker;
  const int lost_id = SeenThenLost(tracker, 0);
  std::vector<TrackedTip> out;
  for (int f = 75; f < 80; ++f) out = tracker.Update(f / 30.0, {Tip(225, 80, 5, 90), Tip(190, 80, 5, 90)});
  ASSERT_EQ(out.size(), 2u);
  for (const auto& t : out) {
    if (t.position.x < 200) EXPECT_EQ(t.id, lost_id);
    else EXPECT_NE(t.id, lost_id);
  }
}

// Played back from the start again (a seek): a track lost "later" is no
// candidate for the tips of earlier frames.
TEST(FingertipTracker, ALostIdIsForgottenWhenTimeGoesBack) {
  FingertipTracker tracker;
  const int lost_id = SeenThenLost(tracker, 100);
  std::vector<TrackedTip> out;
  for (int f = 0; f < 3; ++f) out = tracker.Update(f / 30.0, {Tip(205, 80, 5, 90)});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NE(out[0].id, lost_id);
  // ... nor once the playback has come round to just after it again.
  for (int f = 3; f < 40; ++f) tracker.Update(f / 30.0, {});
  for (int f = 131; f < 134; ++f) out = tracker.Update(f / 30.0, {Tip(205, 80, 5, 90)});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NE(out[0].id, lost_id);
}

// The scorer names each id switch: the frame, the ground-truth tip, and the
// track ids before and after (also across frames where it was not matched).
// A scorer of one ground-truth tip (id 7, on the glass at x 100, y 50,
// pitch 45) over `frames` frames, seen by two cameras.
TrackScorer OneTipScorer(int frames, double yaw_deg) {
  std::vector<GroundTruthTipRow> truth;
  std::vector<GroundTruthViewRow> views;
  for (int f = 0; f < frames; ++f) {
    truth.push_back({f, 7, 100, 50, 0, yaw_deg, 45, true});
    for (const char* c : {"cam0", "cam1"}) views.push_back({f, c, 7, 10, 10, false});
  }
  return TrackScorer(truth, views);
}

TEST(TrackScorer, NamesEachIdSwitch) {
  TrackScorer scorer = OneTipScorer(6, 90);
  auto at = [](int id, double x) {
    TrackedTip t;
    t.id = id;
    t.position = {x, 50, 0};
    return t;
  };
  scorer.Add(0, 1 / 30.0, {at(1, 100)});
  scorer.Add(1, 1 / 30.0, {at(1, 101)});
  scorer.Add(2, 1 / 30.0, {});             // missed: no switch yet
  scorer.Add(3, 1 / 30.0, {at(4, 100)});   // 1 -> 4
  scorer.Add(4, 1 / 30.0, {at(4, 100), at(5, 130)});
  scorer.Add(5, 1 / 30.0, {at(5, 102)});   // 4 -> 5
  const TrackScore& s = scorer.score();
  EXPECT_EQ(s.id_switches, 2);
  ASSERT_EQ(s.switches.size(), 2u);
  EXPECT_EQ(s.switches[0].frame, 3);
  EXPECT_EQ(s.switches[0].truth_id, 7);
  EXPECT_EQ(s.switches[0].from, 1);
  EXPECT_EQ(s.switches[0].to, 4);
  EXPECT_EQ(s.switches[1].frame, 5);
  EXPECT_EQ(s.switches[1].from, 4);
  EXPECT_EQ(s.switches[1].to, 5);
}

// eval reports how far the tracks' yaw and pitch are from the truth's: yaw
// on the circle (170 against -170 is 20 deg off), tracks without a
// direction not counted.
TEST(TrackScorer, ScoresTheTracksDirection) {
  TrackScorer scorer = OneTipScorer(3, 170);
  auto at = [](double yaw, double pitch, bool has_direction) {
    TrackedTip t;
    t.position = {100, 50, 0};
    t.yaw_deg = yaw, t.pitch_deg = pitch, t.has_direction = has_direction;
    return t;
  };
  scorer.Add(0, 1 / 30.0, {at(-170, 40, true)});
  scorer.Add(1, 1 / 30.0, {at(0, 0, false)});
  scorer.Add(2, 1 / 30.0, {at(160, 51, true)});
  const TrackScore& s = scorer.score();
  ASSERT_EQ(s.yaw_errors_deg.size(), 2u);
  EXPECT_NEAR(s.yaw_errors_deg[0], 20, 1e-9);
  EXPECT_NEAR(s.yaw_errors_deg[1], 10, 1e-9);
  EXPECT_NEAR(s.PitchErrorDeg(0), 5, 1e-9);
  EXPECT_NEAR(s.PitchErrorDeg(1), 6, 1e-9);
  EXPECT_NEAR(s.YawErrorDeg(1), 20, 1e-9);
}

// eval breaks recall and RMS down by the truth's height: [0, 3], (3, 10],
// (10, 20] and above 20 mm.
TEST(TrackScorer, ScoresEachHeightBand) {
  std::vector<GroundTruthTipRow> truth;
  std::vector<GroundTruthViewRow> views;
  const double heights[] = {0, 3, 3.5, 30};  // ids 0..3
  for (int id = 0; id < 4; ++id) {
    truth.push_back({0, id, 100.0 + 100 * id, 50, heights[id], 90, 45, heights[id] <= 3});
    for (const char* c : {"cam0", "cam1"}) views.push_back({0, c, id, 10, 10, false});
  }
  TrackScorer scorer(truth, views);
  auto at = [](double x, double z) {
    TrackedTip t;
    t.position = {x, 50, z};
    return t;
  };
  // The two lowest found (2 mm and 0 off), the one just above 3 mm 4 mm off,
  // the high one missed.
  scorer.Add(0, 1 / 30.0, {at(102, 0), at(200, 3), at(300, 7.5)});
  const TrackScore& s = scorer.score();
  EXPECT_EQ(TrackScore::HeightBandOf(3), 0);
  EXPECT_EQ(TrackScore::HeightBandOf(20.5), 3);
  EXPECT_EQ(s.by_height[0].truths, 2);
  EXPECT_EQ(s.by_height[0].matched, 2);
  EXPECT_NEAR(s.by_height[0].RmsMm(), std::sqrt(2.0), 1e-9);
  EXPECT_EQ(s.by_height[1].truths, 1);
  EXPECT_NEAR(s.by_height[1].RmsMm(), 4, 1e-9);
  EXPECT_EQ(s.by_height[2].truths, 0);
  EXPECT_EQ(s.by_height[3].truths, 1);
  EXPECT_EQ(s.by_height[3].Recall(), 0);
  EXPECT_NEAR(s.Recall(), 0.75, 1e-9);
}

// The direction the cameras read can flip (a finger seen end on): it ranks
// candidates but does not veto the only one.
TEST(FingertipTracker, AFlippedDirectionDoesNotBreakTheTrack) {
  FingertipTracker tracker;
  std::set<int> ids;
  for (int f = 0; f < 30; ++f) {
    const double yaw = (f / 5) % 2 ? 170 : -10;  // flips every five frames
    for (const auto& t : tracker.Update(f / 30.0, {Tip(100 + 2 * f, 80, 5, yaw)})) ids.insert(t.id);
  }
  EXPECT_EQ(ids.size(), 1u);
}

// A steep finger's yaw is ill-defined: tilting it by a few degrees swings
// the yaw by tens. Direction disagreement is the angle between the 3D
// directions, so a ghost 17 mm above the tip (correspondence of two cameras'
// detections up the shaft) whose yaw happens to match the track's does not
// take the track from the tip whose yaw swung (on the default session it
// did, and the finger got a new id).
TEST(FingertipTracker, ASteepFingersSwingingYawDoesNotHandItsTrackToAGhost) {
  auto tip = [](double z, double yaw, double pitch) {
    stereo::Fingertip3d t;
    t.point_in_display = {300, 80, z};
    t.views = 3;
    t.direction = DirectionFromAngles(yaw, pitch);
    return t;
  };
  FingertipTracker tracker;
  int id = -1;
  for (int f = 0; f < 20; ++f) {
    const double z = 15 - 0.5 * f;  // coming down to the glass
    std::vector<stereo::Fingertip3d> m = {tip(z, f < 10 ? 80 : 10, 80)};
    if (f >= 10) m.push_back(tip(z + 17, 80, 45));
    const auto out = tracker.Update(f / 30.0, m);
    if (f == 5) {
      ASSERT_EQ(out.size(), 1u);
      id = out[0].id;
    }
    if (f < 10) continue;
    bool on_tip = false;
    for (const auto& t : out) on_tip |= t.id == id && std::abs(t.position.z - z) < 2;
    EXPECT_TRUE(on_tip) << "frame " << f << ": track " << id << " left the tip";
  }
}

// Two cameras' detections up a finger's shaft meet in a ghost 15-20 mm above
// its tip and a few mm aside (seen on the default session: a track of its
// own for twelve frames). The space right above a fingertip is its finger's:
// that is one tip, while tips side by side a finger apart stay two (above).
std::size_t MostTracksWithAGhostAbove(TrackerOptions options) {
  FingertipTracker tracker(options);
  std::size_t most = 0;
  for (int f = 0; f < 15; ++f) {
    std::vector<stereo::Fingertip3d> m = {Tip(300, 80, 2, 70)};
    if (f >= 3) m.push_back(Tip(304, 83.5, 19, 90));
    most = std::max(most, tracker.Update(f / 30.0, m).size());
  }
  return most;
}

TEST(FingertipTracker, AGhostRightAboveATipIsNoSecondTrack) {
  EXPECT_EQ(MostTracksWithAGhostAbove({}), 1u);
  TrackerOptions no_rule;
  no_rule.min_stack_mm = 0;
  EXPECT_EQ(MostTracksWithAGhostAbove(no_rule), 2u);
}

// Frames in which a tip seen in frames [0, seen) is reported, over ten
// frames; after `seen` it is missed.
int FramesReported(TrackerOptions options, int seen) {
  FingertipTracker tracker(options);
  int reported = 0;
  for (int f = 0; f < 10; ++f) {
    std::vector<stereo::Fingertip3d> m;
    if (f < seen) m.push_back(Tip(200, 80, 10, 90));
    reported += tracker.Update(f / 30.0, m).empty() ? 0 : 1;
  }
  return reported;
}

// Two detections that meet by chance make a ghost for two or three frames; it
// is not carried on by prediction. A finger seen longer is, for up to
// report_missed_frames, when it is missed.
TEST(FingertipTracker, AFlashOfAFewFramesIsNotCarriedOnByPrediction) {
  TrackerOptions o;
  EXPECT_EQ(FramesReported(o, 3), 2);  // frames 1 and 2 (confirmed at 2 hits)
  EXPECT_EQ(FramesReported(o, 5), 4 + 3);
  o.coast_min_hits = 0;
  EXPECT_EQ(FramesReported(o, 3), 2 + 3);
}

// A finger moving along x is seen in 3D for `history` frames, then by one
// camera only (its sight line from a camera at (x, -300, 40)) for ten
// frames, then in 3D again. Returns per frame whether a measured (not
// predicted) track was reported, and the ids reported.
struct OneCameraRun {
  std::vector<char> measured;
  std::set<int> ids;
  double worst_mm = 0;  // worst reported distance from the finger in the one-camera frames
};
OneCameraRun OneCameraGap(TrackerOptions options, int history) {
  FingertipTracker tracker(options);
  OneCameraRun run;
  for (int f = 0; f < history + 20; ++f) {
    const cv::Point3d tip(100 + 2 * f, 80, 2);
    std::vector<stereo::Fingertip3d> m;
    std::vector<SightLine> rays;
    if (f < history || f >= history + 10) {
      m.push_back(Tip(tip.x, tip.y, tip.z, 0));
    } else {
      const cv::Vec3d origin(tip.x, -300, 40), to(tip.x, tip.y, tip.z);
      rays.push_back({origin, (to - origin) / cv::norm(to - origin)});
    }
    bool measured = false;
    for (const auto& t : tracker.Update(f / 30.0, m, rays)) {
      run.ids.insert(t.id);
      measured |= !t.predicted;
      if (!m.empty()) continue;
      run.worst_mm = std::max(run.worst_mm, cv::norm(cv::Vec3d(t.position - tip)));
    }
    run.measured.push_back(measured);
  }
  return run;
}

// The other cameras miss a finger for a few frames while one still sees it:
// the track follows that camera's sight line (measured, within a few mm)
// instead of coasting for three frames and vanishing. A track with little
// history is not carried on that way.
TEST(FingertipTracker, OneCameraCarriesAnEstablishedTrackThroughAGap) {
  const OneCameraRun run = OneCameraGap({}, 40);
  for (int f = 40; f < 50; ++f) EXPECT_TRUE(run.measured[f]) << "frame " << f;
  EXPECT_EQ(run.ids.size(), 1u);
  EXPECT_LT(run.worst_mm, 3.0);
  TrackerOptions off;
  off.single_view_gate_mm = 0;
  const OneCameraRun coasting = OneCameraGap(off, 40);
  EXPECT_FALSE(coasting.measured[44]);
  const OneCameraRun young = OneCameraGap({}, 10);
  EXPECT_FALSE(young.measured[14]);
}

// Triangulation noise can put a touching tip under the glass; the report
// keeps it on the surface (a fingertip's lowest point never is below it).
TEST(FingertipTracker, ATipUnderTheGlassIsReportedOnIt) {
  FingertipTracker tracker;
  std::vector<TrackedTip> out;
  for (int f = 0; f < 5; ++f) out = tracker.Update(f / 30.0, {Tip(200, 80, -3, 90)});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].position.z, 0.0);
  EXPECT_TRUE(out[0].touching);
}

// A tip three cameras agree on is reported in its first frame; a two-view
// one (false tips are) waits for a second frame.
TEST(FingertipTracker, ATipThreeCamerasSeeIsReportedAtOnce) {
  for (int views : {2, 3}) {
    FingertipTracker tracker;
    stereo::Fingertip3d m = Tip(200, 80, 5, 90);
    m.views = views;
    EXPECT_EQ(tracker.Update(0, {m}).size(), views >= 3 ? 1u : 0u) << views << " views";
    EXPECT_EQ(tracker.Update(1 / 30.0, {m}).size(), 1u) << views << " views";
  }
  TrackerOptions off;
  off.confirm_views = 0;
  FingertipTracker tracker(off);
  stereo::Fingertip3d m = Tip(200, 80, 5, 90);
  m.views = 3;
  EXPECT_TRUE(tracker.Update(0, {m}).empty());
}

// A clean two-view tip (a low correspondence cost: no camera silent about
// it) is reported in its first frame, unless another track is near it.
TEST(FingertipTracker, ACleanTwoViewTipFarFromEveryTrackIsReportedAtOnce) {
  stereo::Fingertip3d clean = Tip(200, 80, 5, 90);
  clean.cost = 0.6;
  {
    FingertipTracker tracker;
    EXPECT_EQ(tracker.Update(0, {clean}).size(), 1u);
  }
  {
    FingertipTracker tracker;  // the same with a silent camera (Tip's cost): waits a frame
    EXPECT_TRUE(tracker.Update(0, {Tip(200, 80, 5, 90)}).empty());
  }
  {
    TrackerOptions off;
    off.confirm_cost = 0;
    FingertipTracker tracker(off);
    EXPECT_TRUE(tracker.Update(0, {clean}).empty());
  }
  {
    // Near a tracked finger (60 mm off, within confirm_clear_mm): waits.
    FingertipTracker tracker;
    stereo::Fingertip3d other = Tip(260, 80, 5, 90);
    other.views = 3;
    ASSERT_EQ(tracker.Update(0, {other}).size(), 1u);
    stereo::Fingertip3d moved = other;
    EXPECT_EQ(tracker.Update(1 / 30.0, {moved, clean}).size(), 1u);
    EXPECT_EQ(tracker.Update(2 / 30.0, {moved, clean}).size(), 2u);
  }
}

// "Seen this many frames in a row": a two-view ghost that flashes in frames
// 0, 3 and 6 is never reported; a tip seen in frames 0 and 1 is.
TEST(FingertipTracker, ConfirmationNeedsFramesInARow) {
  FingertipTracker flashing;
  for (int f = 0; f < 8; ++f) {
    std::vector<stereo::Fingertip3d> m;
    if (f % 3 == 0) m.push_back(Tip(200, 80, 20, 90));
    EXPECT_TRUE(flashing.Update(f / 30.0, m).empty()) << "frame " << f;
  }
  FingertipTracker steady;
  steady.Update(0, {Tip(200, 80, 20, 90)});
  EXPECT_EQ(steady.Update(1 / 30.0, {Tip(200, 80, 20, 90)}).size(), 1u);
}

// A finger's hand (the fist or palm behind its knuckle) ends round too, and
// two cameras both see it: on seeds 7 and 63 it was a track of its own for
// 20-40 frames, 80-110 mm behind a tracked finger's tip and 10-30 mm higher.
// No track starts there, nor lives on there young; a tip as far ahead of the
// finger, or beside it, is another finger's.
std::size_t MostTracksWithATipAt(TrackerOptions options, double x, double y, double z, double pitch_deg = 45) {
  FingertipTracker tracker(options);
  std::size_t most = 0;
  for (int f = 0; f < 30; ++f) {
    std::vector<stereo::Fingertip3d> m = {Tip(300, 150, 0, 90)};  // pointing along +y
    m[0].direction = DirectionFromAngles(90, pitch_deg);
    if (f >= 15) m.push_back(Tip(x, y, z, -60));
    most = std::max(most, tracker.Update(f / 30.0, m).size());
  }
  return most;
}

TEST(FingertipTracker, NoTrackStartsInATrackedFingersHand) {
  EXPECT_EQ(MostTracksWithATipAt({}, 310, 60, 25), 1u);   // 90 mm behind, 10 mm aside, 25 mm up: its hand
  EXPECT_EQ(MostTracksWithATipAt({}, 310, 240, 25), 2u);  // as far ahead: another finger
  EXPECT_EQ(MostTracksWithATipAt({}, 390, 150, 25), 2u);  // beside it
  EXPECT_EQ(MostTracksWithATipAt({}, 310, 60, 2), 2u);    // behind, but on the glass: no hand there
  EXPECT_EQ(MostTracksWithATipAt({}, 310, 60, 25, 80), 2u);  // the finger points nearly straight down: its hand is above it
  TrackerOptions off;
  off.hand_behind_max_mm = 0;
  EXPECT_EQ(MostTracksWithATipAt(off, 310, 60, 25), 2u);
  TrackerOptions any_pitch;
  any_pitch.hand_max_pitch_deg = 90;
  EXPECT_EQ(MostTracksWithATipAt(any_pitch, 310, 60, 25, 80), 1u);
}

TEST(FingertipTracker, AYoungTrackInAFingersHandEnds) {
  // The hand's ghost appears first, while the finger's track is too young
  // to speak for its hand; once that track is established the ghost ends.
  auto counts = [](TrackerOptions options) {
    FingertipTracker tracker(options);
    std::vector<std::size_t> n;
    for (int f = 0; f < 30; ++f) {
      std::vector<stereo::Fingertip3d> m = {Tip(300, 150, 0, 90)};
      if (f >= 2) m.push_back(Tip(310, 60, 25, -60));
      n.push_back(tracker.Update(f / 30.0, m).size());
    }
    return n;
  };
  const auto n = counts({});
  EXPECT_EQ(n[5], 2u);   // both reported while the finger's track is young
  EXPECT_EQ(n[20], 1u);  // then the ghost is gone
  EXPECT_EQ(n[29], 1u);
  TrackerOptions off;
  off.hand_behind_max_mm = 0;
  EXPECT_EQ(counts(off)[29], 2u);
}

// A fingertip only one camera sees makes no track, but its hand does: the
// curled fingers behind it end round, and two other cameras see them (seeds
// 61, 93 and 102: 40-50 false tracks each, 30 mm up, 65-100 mm behind a tip
// one camera saw). The lone tip is on its sight line, its finger in the
// plane of that line and its image direction; the hand on the knuckle side.
// Here a camera at (-100, 150, 35) sees a touching tip at (300, 150, 0) whose
// finger runs back along -y to its hand at (300, 60, 25).
SightLine LoneTip(int frames) {
  const cv::Vec3d centre(-100, 150, 35), tip(300, 150, 0), knuckle(300, 100, 12);
  SightLine l;
  l.origin = centre;
  l.dir = cv::normalize(tip - centre);
  const cv::Vec3d toward = knuckle - centre, side = toward - toward.dot(l.dir) * l.dir;
  l.knuckle = cv::normalize(side);
  l.frames = frames;
  return l;
}

// Tracks reported at most, with the lone tip in view from frame 0 and a
// two-view point at (x, y, z) from frame `from`.
std::size_t MostTracksBesideALoneTip(TrackerOptions options, double x, double y, double z, int from = 0,
                                     int lone_frames = 3) {
  FingertipTracker tracker(options);
  std::size_t most = 0;
  for (int f = 0; f < 30; ++f) {
    std::vector<stereo::Fingertip3d> m;
    if (f >= from) m.push_back(Tip(x, y, z, -60));
    std::vector<SightLine> rays;
    if (f >= 10 || from == 0) rays.push_back(LoneTip(lone_frames));
    most = std::max(most, tracker.Update(f / 30.0, m, rays).size());
  }
  return most;
}

TEST(FingertipTracker, NoTrackStartsInTheHandOfATipOnlyOneCameraSees) {
  EXPECT_EQ(MostTracksBesideALoneTip({}, 300, 60, 25), 0u);   // its hand
  EXPECT_EQ(MostTracksBesideALoneTip({}, 300, 240, 25), 1u);  // as far ahead, the other side of the line: another finger
  EXPECT_EQ(MostTracksBesideALoneTip({}, 300, 60, 90), 1u);   // far above the finger's plane
  EXPECT_EQ(MostTracksBesideALoneTip({}, 180, 150, 10.5), 1u);  // on the sight line: the lone tip itself, seen by two other cameras
  EXPECT_EQ(MostTracksBesideALoneTip({}, 300, 60, 5), 1u);    // no higher than the line's points that far from it
  // A lone tip its camera shows only now and then is as often no tip at all.
  EXPECT_EQ(MostTracksBesideALoneTip({}, 300, 60, 25, 0, 2), 1u);
  TrackerOptions off;
  off.lone_hand_side_mm = 0;
  EXPECT_EQ(MostTracksBesideALoneTip(off, 300, 60, 25), 1u);
}

TEST(FingertipTracker, OnlyAYoungTrackEndsInTheHandOfALoneTip) {
  // The lone tip comes into view at frame 10: a track begun 2 frames
  // before is young and ends, one seen in 3D 7 frames by then stays (the
  // ghosts the rule ends were seen 1-4 frames; tracks it ended wrongly on
  // the sessions, 9).
  auto reported_at_end = [](int from) {
    FingertipTracker tracker;
    std::size_t n = 0;
    for (int f = 0; f < 30; ++f) {
      std::vector<stereo::Fingertip3d> m;
      if (f >= from) m.push_back(Tip(300, 60, 25, -60));
      std::vector<SightLine> rays;
      if (f >= 10) rays.push_back(LoneTip(3));
      n = tracker.Update(f / 30.0, m, rays).size();
    }
    return n;
  };
  EXPECT_EQ(reported_at_end(8), 0u);
  EXPECT_EQ(reported_at_end(3), 1u);
}

// A young track that ends as a hand had its id out: a finger that comes
// back there takes it again, rather than a new one.
TEST(FingertipTracker, AYoungTrackEndedAsAHandGivesItsIdBack) {
  FingertipTracker tracker;
  int first = -1, later = -1;
  for (int f = 0; f < 40; ++f) {
    std::vector<stereo::Fingertip3d> m;
    if ((f >= 8 && f < 12) || f >= 20) m.push_back(Tip(300, 60, 25, -60));
    std::vector<SightLine> rays;
    if (f >= 10 && f < 14) rays.push_back(LoneTip(3));
    const auto out = tracker.Update(f / 30.0, m, rays);
    if (f == 9 && out.size() == 1) first = out[0].id;
    if (f == 11) {
      EXPECT_TRUE(out.empty());
    }
    if (f == 30 && out.size() == 1) later = out[0].id;
  }
  ASSERT_GE(first, 0);
  EXPECT_EQ(later, first);
}

// A view's image direction is sometimes far off (the window's edge another
// finger's or the scene's): a measured direction far from the track's moves
// it only a little, while a steady turn is followed.
TEST(FingertipTracker, AnOutlyingDirectionBarelyMovesTheTracksYaw) {
  auto yaw_after = [](TrackerOptions options, double outlier_yaw) {
    FingertipTracker tracker(options);
    double yaw = 0;
    for (int f = 0; f < 12; ++f) {
      const auto out = tracker.Update(f / 30.0, {Tip(300, 150, 0, f == 11 ? outlier_yaw : 90)});
      if (!out.empty()) yaw = out[0].yaw_deg;
    }
    return yaw;
  };
  EXPECT_NEAR(yaw_after({}, 150), 90, 4);
  TrackerOptions plain;
  plain.direction_outlier_weight = 1;
  EXPECT_NEAR(yaw_after(plain, 150), 126, 1);
  // Turning 2 degrees a frame, the track follows within a few degrees.
  FingertipTracker tracker;
  double yaw = 0;
  for (int f = 0; f < 30; ++f) {
    const auto out = tracker.Update(f / 30.0, {Tip(300, 150, 0, 60 + 2 * f)});
    if (!out.empty()) yaw = out[0].yaw_deg;
  }
  EXPECT_NEAR(yaw, 118, 3);
}

}  // namespace
}  // namespace mt::track
