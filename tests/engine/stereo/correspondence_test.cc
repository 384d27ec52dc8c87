// Correspondence on a constructed three-camera rig: a tip seen by two
// cameras, the third camera's detector silent about it; what the third
// camera's pixels say decides.
#include "engine/stereo/correspondence.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace mt::stereo {
namespace {

CameraModel LowCamera(const cv::Vec3d& eye) {
  CameraModel c;
  c.image_size = {640, 480};
  c.camera_matrix = cv::Matx33d(520, 0, 319.5, 0, 520, 239.5, 0, 0, 1);
  c.cam_from_display_R = LookAtRotation(eye, {260, 160, 0}, {0, 0, 1});
  c.cam_from_display_t = -(c.cam_from_display_R * eye);
  return c;
}

struct Rig {
  std::vector<CameraModel> models = {LowCamera({-80, -60, 30}), LowCamera({600, -60, 30}), LowCamera({260, 520, 30})};
  std::vector<const CameraModel*> cams = {&models[0], &models[1], &models[2]};
  DisplayGeometry display;  // 520 x 325 mm
};

// A finger pointing down into the glass at 30 deg (knuckle to tip).
const cv::Vec3d kFingerDir = cv::normalize(cv::Vec3d(0.3, 0.8, -0.55));

// What the first `cameras` cameras detect of that finger with its tip at
// `tip` (the others: nothing).
std::vector<std::vector<ViewDetection>> Views(const Rig& rig, const cv::Point3d& tip, int cameras) {
  std::vector<std::vector<ViewDetection>> det(3);
  for (int c = 0; c < cameras; ++c) {
    const cv::Point2d at = rig.models[c].Project(tip);
    const cv::Point2d back = rig.models[c].Project(tip - cv::Point3d(kFingerDir * 20.0));
    det[c].push_back({at, std::atan2(at.y - back.y, at.x - back.x) * 180 / CV_PI, 1});
  }
  return det;
}

// ... seen by the first two cameras (the third: nothing).
std::vector<std::vector<ViewDetection>> TwoViews(const Rig& rig, const cv::Point3d& tip) { return Views(rig, tip, 2); }

TEST(Correspond, AThirdCameraShowingNoFingerWhereTheTipWouldBeRulesItOut) {
  Rig rig;
  const cv::Point3d tip(200, 150, 10);
  ASSERT_TRUE(rig.models[2].InImage(rig.models[2].Project(tip), 20));
  const auto det = TwoViews(rig, tip);
  const CorrespondenceOptions o;
  std::vector<int> asked;
  auto shows = [&](bool finger) {
    return FingerEvidence([&asked, finger, &rig](int c, const cv::Point2d& px) {
      asked.push_back(c);
      EXPECT_TRUE(rig.models[c].InImage(px)) << px;
      return finger;
    });
  };
  // No pixels to ask (detections from elsewhere): the two views make the tip.
  const auto without = Correspond(rig.cams, det, rig.display, {}, o);
  ASSERT_EQ(without.size(), 1u);
  EXPECT_LT(cv::norm(without[0].point_in_display - tip), 0.01);
  EXPECT_EQ(without[0].views, 2);
  // The third camera shows a finger there (its detector missed it): still a tip.
  const auto missed = Correspond(rig.cams, det, rig.display, {}, o, shows(true));
  ASSERT_EQ(missed.size(), 1u);
  EXPECT_LT(cv::norm(missed[0].point_in_display - tip), 0.01);
  // It shows the scene behind: no finger is there, whatever two rays say.
  asked.clear();
  EXPECT_TRUE(Correspond(rig.cams, det, rig.display, {}, o, shows(false)).empty());
  ASSERT_FALSE(asked.empty());
  for (int c : asked) EXPECT_EQ(c, 2) << "only the camera without a detection is asked";
  // ... unless the rule is off.
  CorrespondenceOptions off;
  off.no_finger_penalty = 0;
  EXPECT_EQ(Correspond(rig.cams, det, rig.display, {}, off, shows(false)).size(), 1u);
}

// Skin's colour on the scene behind (unchanged from the camera's
// background: a wooden bezel, a post) is weaker evidence of a finger than on
// something that moved: with the third camera silent, a new two-view tip
// there is not started, but a tracked one goes on.
TEST(Correspond, SkinColourThatIsTheSceneBehindCountsLessThanAFinger) {
  Rig rig;
  const cv::Point3d tip(200, 150, 10);
  const auto det = TwoViews(rig, tip);
  const CorrespondenceOptions o;  // silent 0.9, no finger 1.5
  auto shows = [](double finger) { return FingerEvidence([finger](int, const cv::Point2d&) { return finger; }); };
  // Exact rays, no track: 0.5 + 0.9 silent, under 1.5.
  EXPECT_EQ(Correspond(rig.cams, det, rig.display, {}, o, shows(1.0)).size(), 1u);
  // ... and a quarter of the no-finger penalty more: over it.
  EXPECT_TRUE(Correspond(rig.cams, det, rig.display, {}, o, shows(0.75)).empty());
  const auto tracked = Correspond(rig.cams, det, rig.display, {tip + cv::Point3d(1, 0, 0)}, o, shows(0.75));
  ASSERT_EQ(tracked.size(), 1u);
  EXPECT_LT(cv::norm(tracked[0].point_in_display - tip), 0.01);
  // No finger's colour at all: not even a tracked one.
  EXPECT_TRUE(Correspond(rig.cams, det, rig.display, {tip + cv::Point3d(1, 0, 0)}, o, shows(0.0)).empty());
}

// A silent camera that does show a finger still counts against a two-view
// tip: a new one (no track near) must triangulate well enough to outweigh
// it; one where a track expects a tip is taken.
TEST(Correspond, ASilentCameraWeighsAgainstANewTwoViewTipNotATrackedOne) {
  Rig rig;
  const cv::Point3d tip(200, 150, 10);
  const auto det = TwoViews(rig, tip);
  const FingerEvidence shows_finger = [](int, const cv::Point2d&) { return true; };
  CorrespondenceOptions o;
  EXPECT_EQ(Correspond(rig.cams, det, rig.display, {}, o, shows_finger).size(), 1u);
  o.silent_penalty = 1.0;  // exact rays, no track: cost 0.5 + 1.0, benefit 0
  EXPECT_TRUE(Correspond(rig.cams, det, rig.display, {}, o, shows_finger).empty());
  const auto tracked = Correspond(rig.cams, det, rig.display, {tip + cv::Point3d(2, 0, 0)}, o, shows_finger);
  ASSERT_EQ(tracked.size(), 1u);
  EXPECT_LT(cv::norm(tracked[0].point_in_display - tip), 0.01);
}

// A silent camera may not see the point because another finger hides it:
// then the point lies behind that finger's tip (on its knuckle side), not
// beyond it, the way it points. A tip very near the projection may be the
// point's own, seen a few pixels off: then the camera is not silent at all.
TEST(Correspond, ATipNearTheProjectionExcusesASilentCameraOnlyIfItsFingerCouldHideThePoint) {
  Rig rig;
  const cv::Point3d tip(200, 150, 10);
  const cv::Point2d q = rig.models[2].Project(tip);
  const FingerEvidence shows_finger = [](int, const cv::Point2d&) { return true; };
  CorrespondenceOptions o;
  o.silent_penalty = 1.0;  // a silent third camera: cost 0.5 + 1.0, benefit 0
  auto with_third = [&](const cv::Point2d& at, double yaw_deg) {
    auto det = TwoViews(rig, tip);
    det[2].push_back({at, yaw_deg, 1});
    const auto r = Correspond(rig.cams, det, rig.display, {}, o, shows_finger);
    for (const auto& f : r)
      if (f.detection[0] == 0 && f.detection[1] == 0 && cv::norm(f.point_in_display - tip) < 0.01) return true;
    return false;
  };
  // A finger pointing down the image, its tip 20 px below the projection:
  // the point is behind it, hidden.
  EXPECT_TRUE(with_third(q + cv::Point2d(0, 20), 90));
  // The same tip pointing up the image: the point lies 20 px beyond it.
  EXPECT_FALSE(with_third(q + cv::Point2d(0, 20), -90));
  // A tip 20 px above, pointing down: the point lies beyond it again.
  EXPECT_FALSE(with_third(q - cv::Point2d(0, 20), 90));
  // ... but 6 px away, whichever way it points, it may be this point's own.
  EXPECT_TRUE(with_third(q - cv::Point2d(0, 6), 90));
  // With the rule off (640 px beyond), any near tip excuses the camera.
  o.occluder_ahead_px = 640;
  EXPECT_TRUE(with_third(q - cv::Point2d(0, 20), 90));
}

TEST(Correspond, ACameraThatCannotSeeThePointIsNotAsked) {
  Rig rig;
  // The third camera turned away from the display.
  rig.models[2].cam_from_display_R = LookAtRotation({260, 520, 30}, {260, 900, 30}, {0, 0, 1});
  rig.models[2].cam_from_display_t = -(rig.models[2].cam_from_display_R * cv::Vec3d(260, 520, 30));
  const cv::Point3d tip(200, 150, 10);
  const auto det = TwoViews(rig, tip);
  int asked = 0;
  const auto r = Correspond(rig.cams, det, rig.display, {}, CorrespondenceOptions{},
                            [&asked](int, const cv::Point2d&) { return ++asked, false; });
  EXPECT_EQ(asked, 0);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_LT(cv::norm(r[0].point_in_display - tip), 0.01);
}

// The round lower end of a fist or a palm looks like a fingertip to two
// cameras, and their rays meet there as well as a finger's do. Its width
// does not: every view's width across the tip, at the distance the point
// lies from that camera, is a hand's (here 45 mm), not a finger's. One view
// that sees a finger's width keeps the hypothesis (the other's window may
// have spanned two fingers); widths not known (detections from elsewhere)
// decide nothing.
TEST(Correspond, AHypothesisEveryViewSeesAsWideAsAHandIsNoFingertip) {
  Rig rig;
  const cv::Point3d tip(200, 150, 25);
  auto det = TwoViews(rig, tip);
  auto width_px = [&](int c, double mm) { return mm * rig.models[c].camera_matrix(0, 0) / rig.models[c].ToCamera(tip)[2]; };
  CorrespondenceOptions o;
  o.max_width_mm = 28;
  o.no_finger_penalty = 0;
  auto found = [&]() {
    const auto r = Correspond(rig.cams, det, rig.display, {}, o);
    return r.size() == 1 && cv::norm(r[0].point_in_display - tip) < 0.01;
  };
  EXPECT_TRUE(found()) << "widths unknown";
  for (int c = 0; c < 2; ++c) det[c][0].width_px = width_px(c, 15);
  EXPECT_TRUE(found()) << "a finger's width";
  for (int c = 0; c < 2; ++c) det[c][0].width_px = width_px(c, 45);
  EXPECT_FALSE(found()) << "a hand's width in both views";
  det[1][0].width_px = width_px(1, 20);
  EXPECT_TRUE(found()) << "one view sees a finger";
  det[1][0].width_px = width_px(1, 45);
  o.max_width_mm = 0;
  EXPECT_TRUE(found()) << "off";
}

// The finger's 3D direction comes from every view's image direction: one
// view's far off (its window's edge another finger's) no longer decides it
// when two others agree (here 10 deg off; from the first two views alone, as
// before, 41 deg).
TEST(Correspond, ThreeViewsDirectionOutweighsOneWrongImageDirection) {
  Rig rig;
  const cv::Point3d tip(200, 150, 10);
  auto det = Views(rig, tip, 3);
  auto angle_deg = [&](const std::vector<std::vector<ViewDetection>>& d) {
    const auto tips = Correspond(rig.cams, d, rig.display, {}, CorrespondenceOptions{});
    EXPECT_EQ(tips.size(), 1u);
    if (tips.empty() || !tips[0].direction) return 180.0;
    return std::acos(std::clamp(tips[0].direction->dot(kFingerDir), -1.0, 1.0)) * 180 / CV_PI;
  };
  EXPECT_LT(angle_deg(det), 0.1);
  det[0][0].yaw_deg += 25;
  EXPECT_LT(angle_deg(det), 15);
}

}  // namespace
}  // namespace mt::stereo
