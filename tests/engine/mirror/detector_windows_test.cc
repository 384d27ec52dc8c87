// The low-resolution windows on a constructed frame: which fingers the
// high-resolution pass gets to look at.
#include <algorithm>
#include <cstdio>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "engine/mirror/detector.h"
#include "engine/sim/rig.h"

namespace mt::mirror {
namespace {

// A thin finger (10 mm) standing on the glass without a reflection (dim
// glass), its left side against a dark background, its right side the same
// grey as the wall behind it (no edge there), and 33 mm to the right of its
// left edge a dark cupboard: the finger's one edge and the cupboard's make a
// pair of unreflected edges whose middle lies off the finger. (Their width
// is taken where the glass lies a width lower, closer to the camera: 33 mm
// there reads as 16 mm, within the default tolerance; the test sets its own.)
struct Scene {
  cv::Mat image{480, 640, CV_8UC3, cv::Scalar(75, 80, 85)};  // the glass below
  cv::Point2d tip;
};

Scene ThinFingerBesideCupboard(const MirrorGeometry& g) {
  Scene s;
  const cv::Point3d foot(260, 120, 0);
  s.tip = g.camera().Project(foot);
  const double ppm = g.PxPerMm(foot);
  const int x_left = cvRound(s.tip.x - 5 * ppm), x_cupboard = cvRound(s.tip.x + 28 * ppm);
  const int r = cvRound(5 * ppm), y_tip = cvRound(s.tip.y);
  const cv::Scalar wall(126, 126, 126), dark(40, 40, 40), skin(90, 110, 170);  // skin's grey is the wall's
  cv::rectangle(s.image, cv::Point(0, 0), cv::Point(639, y_tip), wall, cv::FILLED);
  // The dark background and the cupboard end where the rounded end begins (the
  // finger's edge ends there; below, only the wall behind the tip).
  cv::rectangle(s.image, cv::Point(0, 0), cv::Point(x_left - 1, y_tip - r), dark, cv::FILLED);
  cv::rectangle(s.image, cv::Point(x_cupboard, 0), cv::Point(639, y_tip - r), dark, cv::FILLED);
  cv::rectangle(s.image, cv::Point(x_left, 0), cv::Point(x_left + 2 * r, y_tip - r), skin, cv::FILLED);
  cv::circle(s.image, cv::Point(x_left + r, y_tip - r), r, skin, cv::FILLED);
  return s;
}

int DetectionsNear(const DetectorStages& st, const cv::Point2d& p, double radius) {
  int n = 0;
  for (const Detection& d : st.detections) n += cv::norm(d.tip_px - p) < radius;
  return n;
}

TEST(CameraDetectorWindows, AnEdgeOfAnUnreflectedPairIsAlsoTriedAsALoneEdge) {
  sim::Rig rig = sim::MakeRig(sim::RigOptions{});
  MirrorGeometry g(rig.cameras[0], rig.display);
  Scene s = ThinFingerBesideCupboard(g);
  ASSERT_GT(g.PxPerMm({260, 120, 0}), 1.0);
  DetectorOptions o;
  o.lone_edge_width_tolerance = 0;  // every edge of an unreflected pair is also tried alone
  CameraDetector det(o, g);
  const DetectorStages& st = det.Process(s.image);
  EXPECT_EQ(DetectionsNear(st, s.tip, 6), 1);
  bool lone = false;
  for (const LowResFinger& f : st.low_fingers) lone |= f.unreflected && f.single_edge && f.roi.contains(s.tip);
  EXPECT_TRUE(lone);
  // Without: the pair's window grows nothing (its seed lies between the
  // finger and the cupboard) and the finger is lost.
  o.lone_edge_width_tolerance = 1;
  CameraDetector old(o, g);
  EXPECT_EQ(DetectionsNear(old.Process(s.image), s.tip, 6), 0);
}

// The same finger over the glass from the first frame on, still: the
// background starts as that frame, finger and all, so the finger's area
// does not differ from it. It is found while the background is being
// learned (change_warmup_frames), not only in the first frame.
TEST(CameraDetectorWindows, AFingerOverTheGlassFromTheFirstFrameIsFoundWhileTheBackgroundIsLearned) {
  sim::Rig rig = sim::MakeRig(sim::RigOptions{});
  MirrorGeometry g(rig.cameras[0], rig.display);
  Scene s = ThinFingerBesideCupboard(g);
  DetectorOptions o;
  o.lone_edge_width_tolerance = 0;  // as above: the finger is found by its lone edge
  ASSERT_GE(o.change_warmup_frames, 5);
  CameraDetector det(o, g);
  for (int f = 0; f < 5; ++f) EXPECT_EQ(DetectionsNear(det.Process(s.image), s.tip, 6), 1) << "frame " << f;
  o.change_warmup_frames = 0;
  CameraDetector at_once(o, g);
  EXPECT_EQ(DetectionsNear(at_once.Process(s.image), s.tip, 6), 1) << "the first frame has no background to differ from";
  const DetectorStages& st = at_once.Process(s.image);
  EXPECT_EQ(DetectionsNear(st, s.tip, 6), 0) << "the second is compared with the first";
  bool background = false;
  for (size_t k = 0; k < st.rois.size(); ++k)
    background |= st.roi_outcome[k] == WindowOutcome::kBackground && st.rois[k].contains(s.tip);
  EXPECT_TRUE(background) << "its window says why";
}

// The same finger with skin running on from its left side just above its
// rounded end (a band of skin colour over the dark background, without an
// edge between it and the finger; left of the corridor the finger's edge
// bounds, so the finger's area is the same): the round end of a fist or a
// palm, not of a finger, which is a finger's width across there.
TEST(CameraDetectorWindows, ARoundEndWhoseSkinRunsOnBeyondItIsNoFingertip) {
  sim::Rig rig = sim::MakeRig(sim::RigOptions{});
  MirrorGeometry g(rig.cameras[0], rig.display);
  Scene s = ThinFingerBesideCupboard(g);
  const double ppm = g.PxPerMm({260, 120, 0});
  const int r = cvRound(5 * ppm), y_tip = cvRound(s.tip.y), x_left = cvRound(s.tip.x - 5 * ppm);
  // Where the rounded end begins, a quarter of the window's width (the lone
  // edge's guess of a typical finger, wider than this one) above the end.
  const int y0 = y_tip - r, y1 = y_tip - r / 2;
  DetectorOptions o;
  o.lone_edge_width_tolerance = 0;  // as above: the finger is found by its lone edge
  {
    CameraDetector det(o, g);
    ASSERT_EQ(DetectionsNear(det.Process(s.image), s.tip, 6), 1) << "the finger alone is found";
  }
  cv::rectangle(s.image, cv::Point(x_left - 6 * r, y0), cv::Point(x_left + r, y1),
                cv::Scalar(90, 110, 170), cv::FILLED);
  CameraDetector det(o, g);
  const DetectorStages& st = det.Process(s.image);
  EXPECT_EQ(DetectionsNear(st, s.tip, 6), 0);
  bool wide = false;
  for (size_t k = 0; k < st.rois.size(); ++k)
    wide |= st.roi_outcome[k] == WindowOutcome::kWideEnd && st.rois[k].contains(s.tip);
  EXPECT_TRUE(wide) << "its window says why";

  // A band of skin narrower than the limit (twice the window's width) leaves it.
  cv::Mat narrow = ThinFingerBesideCupboard(g).image;
  cv::rectangle(narrow, cv::Point(x_left - r, y0), cv::Point(x_left + r, y1),
                cv::Scalar(90, 110, 170), cv::FILLED);
  CameraDetector det_narrow(o, g);
  EXPECT_EQ(DetectionsNear(det_narrow.Process(narrow), s.tip, 6), 1);
  o.max_end_width_fraction = 0;  // off
  CameraDetector off(o, g);
  EXPECT_EQ(DetectionsNear(off.Process(s.image), s.tip, 6), 1);
}

// A skin-coloured bar on a wall (a window seeded off skin is not opened),
// its lower end where a tip hovering 35 mm over the
// display's far corner would be seen (the ray misses the display's glass but
// passes through the hover volume), upright or leaning `lean_deg` (its lower
// end staying put). Whether a lone-edge window is opened at that end.
bool HoverWindowAtBarEnd(const MirrorGeometry& g, const cv::Point3d& hover, double lean_deg, DetectorOptions o) {
  const cv::Point2d end = g.camera().Project(hover);
  cv::Mat image(480, 640, CV_8UC3, cv::Scalar(126, 126, 126));
  const double top = std::max(0.0, end.y - 120), dx = (end.y - top) * std::tan(lean_deg * CV_PI / 180);
  const std::vector<cv::Point> bar = {cv::Point(cvRound(end.x - dx), cvRound(top)), cv::Point(cvRound(end.x - dx) + 60, cvRound(top)),
                                      cv::Point(cvRound(end.x) + 60, cvRound(end.y)), cv::Point(cvRound(end.x), cvRound(end.y))};
  cv::fillConvexPoly(image, bar, cv::Scalar(60, 80, 150));
  CameraDetector det(o, g);
  const DetectorStages& st = det.Process(image);
  for (const LowResFinger& f : st.low_fingers)
    if (f.unreflected && f.single_edge && f.roi.contains(end)) return true;
  return false;
}

TEST(CameraDetectorWindows, AnUprightEdgeBeyondTheDisplayIsTheSceneNotAHoveringFinger) {
  sim::Rig rig = sim::MakeRig(sim::RigOptions{});
  MirrorGeometry g(rig.cameras[0], rig.display);
  const cv::Vec3d c = rig.cameras[0].CenterInDisplay();
  const cv::Point3d hover(c[0] < 260 ? 480 : 40, c[1] < 160 ? 300 : 20, 35);
  const cv::Point2d px = g.camera().Project(hover);
  ASSERT_TRUE(px.x > 80 && px.x < 560 && px.y > 40 && px.y < 440) << px;
  const auto glass = g.GlassPoint(px);
  ASSERT_TRUE(!glass || !rig.display.Contains(glass->x, glass->y, 15)) << "the ray misses the display's glass";
  ASSERT_TRUE(g.VolumePoint(px, 40, 15)) << "... but passes through the hover volume";
  DetectorOptions o;
  EXPECT_FALSE(HoverWindowAtBarEnd(g, hover, 0, o)) << "upright: the scene behind";
  EXPECT_TRUE(HoverWindowAtBarEnd(g, hover, 20, o)) << "leaning 20 deg: may be a finger";
  o.hover_min_lean_deg = 0;
  EXPECT_TRUE(HoverWindowAtBarEnd(g, hover, 0, o)) << "without the upright rule";
  o.hover_volume_windows = 0;
  EXPECT_FALSE(HoverWindowAtBarEnd(g, hover, 20, o)) << "without hover-volume windows";
}

// One finger, found twice: its area grown from the tip up to the top of its
// window, and a tip 25 px up it (beyond half its width) where another
// window's area stopped at an edge across the finger. The higher one lies
// inside the lower one's area and is dropped, in either order; a tip as
// high beside the finger (another finger's) is kept, and so is the higher
// one with the rule off.
// A finger standing on the glass at the image's left border: a third of its
// rounded end lies outside the image. Its tip is where the area ends; the
// corrections for a whole end (the middle of its lowest chords, the circle
// about its centre) would move it half a width sideways.
TEST(CameraDetectorWindows, AFingertipTheImageBorderCutsStaysWhereItsAreaEnds) {
  sim::Rig rig = sim::MakeRig(sim::RigOptions{});
  MirrorGeometry g(rig.cameras[0], rig.display);
  // The foot of the finger: a point of the glass that this camera sees 4 px
  // from its left border, a third of the way down the display.
  cv::Point3d foot(0, 0.35 * rig.display.height_mm, 0);
  for (double x = 0; x < rig.display.width_mm; x += 0.25) {
    const cv::Point2d p = g.camera().Project({x, foot.y, 0});
    if (p.x >= 4 && p.x < 40) {
      foot.x = x;
      break;
    }
  }
  const cv::Point2d tip = g.camera().Project(foot);
  ASSERT_GE(tip.x, 4);
  ASSERT_LT(tip.x, 6);
  const double ppm = g.PxPerMm(foot);
  const int r = cvRound(8 * ppm), y_tip = cvRound(tip.y), x_tip = cvRound(tip.x);
  cv::Mat image(480, 640, CV_8UC3, cv::Scalar(75, 80, 85));  // the glass
  const cv::Scalar wall(126, 126, 126), dark(40, 40, 40), skin(90, 110, 170);
  cv::rectangle(image, cv::Point(0, 0), cv::Point(639, y_tip - r), dark, cv::FILLED);
  cv::rectangle(image, cv::Point(0, y_tip - r), cv::Point(639, y_tip + 2), wall, cv::FILLED);
  cv::rectangle(image, cv::Point(0, 0), cv::Point(x_tip + r, y_tip - r), skin, cv::FILLED);
  cv::circle(image, cv::Point(x_tip, y_tip - r), r, skin, cv::FILLED);
  for (double widths : {0.5, 0.0}) {
    DetectorOptions o;
    o.border_cut_widths = widths;
    CameraDetector det(o, g);
    const DetectorStages& st = det.Process(image);
    double nearest = 1e9;
    for (const Detection& d : st.detections) nearest = std::min(nearest, cv::norm(d.tip_px - tip));
    std::printf("border_cut_widths %.1f: %zu detections, nearest %.2f px\n", widths, st.detections.size(), nearest);
    if (widths > 0) {
      EXPECT_LT(nearest, 3) << "the tip where the area ends";
    } else {
      EXPECT_GT(nearest, 5) << "without the rule, moved as a whole end would be";
    }
  }
}

// A finger slanting 49 deg from the image's vertical, hovering just over
// the glass against a plain wall: the lowest point of its rounded end lies
// r (1 - sin 49 deg) inside its lower edge, 0.12 of the width between its
// edges along a row. With the inset test asking 0.15 of the width, only the
// slant's share keeps it. (At the default 0.1 a drawn finger's edges are
// exact enough to pass; a rendered one's, a pixel off, often are not, and
// past 53 deg no edge that slanted makes a window.)
TEST(CameraDetectorWindows, ASlantedFingersTipNearItsLowerEdgeIsFoundByItsSlant) {
  sim::Rig rig = sim::MakeRig(sim::RigOptions{});
  MirrorGeometry g(rig.cameras[0], rig.display);
  const cv::Point3d foot(0.45 * rig.display.width_mm, 0.3 * rig.display.height_mm, 0);
  const cv::Point2d p = g.camera().Project(foot);
  const double ppm = g.PxPerMm(foot);
  const double r = 7 * ppm, tilt = 49 * CV_PI / 180;
  const cv::Point2d centre(p.x, p.y - 4 - r);  // the end's circle, its lowest point 4 px above the glass's image
  const cv::Point2d lowest = centre + cv::Point2d(0, r);
  cv::Mat background(480, 640, CV_8UC3, cv::Scalar(75, 80, 85));  // the glass
  const cv::Scalar wall(120, 120, 120), skin(90, 110, 170);
  cv::rectangle(background, cv::Point(0, 0), cv::Point(639, cvRound(p.y)), wall, cv::FILLED);
  cv::Mat image = background.clone();
  // The finger runs up to the left from its end, pointing down to the right.
  const cv::Point2d up(-std::sin(tilt), -std::cos(tilt));
  const cv::Point2d across(std::cos(tilt), -std::sin(tilt));
  const cv::Point2d knuckle = centre + 12 * r * up;
  std::vector<cv::Point> body = {centre + r * across, knuckle + r * across, knuckle - r * across, centre - r * across};
  for (cv::Point& q : body) q = cv::Point(cvRound(q.x), cvRound(q.y));
  cv::fillConvexPoly(image, body, skin, cv::LINE_AA);
  cv::circle(image, cv::Point(cvRound(centre.x), cvRound(centre.y)), cvRound(r), skin, cv::FILLED, cv::LINE_AA);
  for (double share : {0.3, 0.0}) {
    DetectorOptions o;
    o.min_tip_inset_fraction = 0.15;
    o.slant_inset_share = share;
    // Only the window of its two edges: one of its end alone (its rounded
    // lower curve, an edge of the end's side) is upright or leans the other
    // way, and its corridor puts the tip well inside.
    o.curve_end_windows = 0;
    o.lone_edge_windows = 0;
    CameraDetector det(o, g);
    for (int i = 0; i < 12; ++i) det.Process(background);  // the background learned
    const DetectorStages& st = det.Process(image);
    double nearest = 1e9;
    bool by_slant = false;
    for (const Detection& d : st.detections)
      if (cv::norm(d.tip_px - lowest) < nearest) nearest = cv::norm(d.tip_px - lowest), by_slant = d.slant_inset;
    std::printf("slant_inset_share %.1f: %zu detections, nearest %.2f px (by its slant: %d)\n", share,
                st.detections.size(), nearest, by_slant);
    if (share > 0) {
      EXPECT_LT(nearest, 6) << "found, at its end";
      EXPECT_TRUE(by_slant);
    } else {
      EXPECT_GT(nearest, 6) << "the inset test alone takes it for a corner";
    }
  }
}

// A detection at (x, y) of a finger 30 px wide, with no window.
Detection TipAt(double x, double y, bool slant_inset = false) {
  Detection d;
  d.tip_px = {x, y};
  d.width_px = 30;
  d.slant_inset = slant_inset;
  return d;
}

// One rounded end seen through three windows' corridors, each clipping it
// differently: their lowest points lie within a pixel or two in height and a
// few pixels apart across. The tip is their mean column, at the lowest; a tip
// of the same finger stopped higher up is not averaged in, nor is another
// finger's.
TEST(OnePerFingertip, TheSameEndThroughSeveralWindowsIsTheirMeanColumn) {
  const std::vector<cv::Rect> rois;
  const std::vector<cv::Mat> areas;
  const DetectorOptions o;
  ASSERT_GE(o.tip_merge_px, 1.5);
  auto kept = OnePerFingertip({TipAt(52, 199), TipAt(44, 200), TipAt(51, 198.5), TipAt(50, 190), TipAt(120, 200)}, rois, areas, o);
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_NEAR(kept[0].tip_px.x, (44 + 52 + 51) / 3.0, 1e-9);
  EXPECT_EQ(kept[0].tip_px.y, 200);
  EXPECT_EQ(kept[1].tip_px, cv::Point2d(120, 200));
  DetectorOptions lowest = o;
  lowest.tip_merge_px = 0;
  kept = OnePerFingertip({TipAt(52, 199), TipAt(44, 200), TipAt(51, 198.5), TipAt(48, 200)}, rois, areas, lowest);
  ASSERT_EQ(kept.size(), 1u);
  EXPECT_EQ(kept[0].tip_px.y, 200);
  EXPECT_TRUE(kept[0].tip_px.x == 44 || kept[0].tip_px.x == 48) << "one of the lowest, not a mean";
}

// A tip that passed the inset test only by its finger's slant (near an
// edge, as a band's corner is too) counts only where no other tip of the
// same finger does: it neither moves nor replaces one, even lower down.
TEST(OnePerFingertip, ATipFoundOnlyByItsSlantCountsWhereNoOtherOfItsFingerDoes) {
  const std::vector<cv::Rect> rois;
  const std::vector<cv::Mat> areas;
  const DetectorOptions o;
  auto kept = OnePerFingertip({TipAt(56, 201, true), TipAt(50, 200), TipAt(120, 200, true)}, rois, areas, o);
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_EQ(kept[0].tip_px, cv::Point2d(50, 200)) << "not averaged with the slant's tip beside it, nor replaced by it";
  EXPECT_FALSE(kept[0].slant_inset);
  EXPECT_EQ(kept[1].tip_px, cv::Point2d(120, 200)) << "alone, it counts";
  kept = OnePerFingertip({TipAt(56, 201, true), TipAt(58, 200.5, true)}, rois, areas, o);
  ASSERT_EQ(kept.size(), 1u) << "one per fingertip among themselves too";
  EXPECT_EQ(kept[0].tip_px, cv::Point2d(56, 201));
}

TEST(OnePerFingertip, ATipInsideALowerTipsAreaIsThatFingers) {
  const std::vector<cv::Rect> rois = {cv::Rect(70, 60, 60, 100), cv::Rect(80, 50, 50, 90)};
  std::vector<cv::Mat> areas = {cv::Mat::zeros(rois[0].size(), CV_8U), cv::Mat::zeros(rois[1].size(), CV_8U)};
  // The finger: 20 px wide (x 90..109), from the window's top to its round end at y 150.
  cv::rectangle(areas[0], cv::Rect(90, 60, 20, 80) - rois[0].tl(), cv::Scalar(255), cv::FILLED);
  cv::circle(areas[0], cv::Point(100, 140) - rois[0].tl(), 10, cv::Scalar(255), cv::FILLED);
  cv::rectangle(areas[1], cv::Rect(90, 50, 20, 75) - rois[1].tl(), cv::Scalar(255), cv::FILLED);
  Detection low, high;
  low.tip_px = {100, 150};
  low.width_px = 20;
  low.window = 0;
  high.tip_px = {103, 125};
  high.width_px = 20;
  high.window = 1;
  ASSERT_GT(cv::norm(high.tip_px - low.tip_px), 0.5 * low.width_px) << "the test's tips must be too far apart for the width rule";
  const DetectorOptions o;
  const auto kept = OnePerFingertip({high, low}, rois, areas, o);
  ASSERT_EQ(kept.size(), 1u);
  EXPECT_EQ(kept[0].tip_px, low.tip_px);
  EXPECT_EQ(OnePerFingertip({low, high}, rois, areas, o).size(), 1u) << "in either order";
  Detection beside = high;
  beside.tip_px.x = 125;  // right of the finger's area
  EXPECT_EQ(OnePerFingertip({low, beside}, rois, areas, o).size(), 2u);
  DetectorOptions off;
  off.tip_in_area_drops = 0;
  EXPECT_EQ(OnePerFingertip({low, high}, rois, areas, off).size(), 2u);
  Detection near = high;
  near.tip_px = {102, 142};  // within half a width: the same tip, whatever the areas
  EXPECT_EQ(OnePerFingertip({low, near}, rois, areas, off).size(), 1u);
  Detection no_window = low;
  no_window.window = -1;  // a detection from no window has no area to hold another
  EXPECT_EQ(OnePerFingertip({no_window, high}, rois, areas, o).size(), 2u);
}

// A finger touching the glass, slanted (it points 40 deg off the line to the
// camera and 45 deg down), as each camera of the default rig projects it: its
// tip, and the far end of its reflection (the mirror image of a point 60 mm
// up the finger). The reflection's end is dropped; it is kept when it scores
// higher than the tip, when it lies off the reflection's axis, or when the
// rule is off. A tip as far down the finger's own line (not mirrored) is
// another finger's.
TEST(DropReflectionEnds, ATipDownAnothersReflectionIsItsFarEnd) {
  sim::Rig rig = sim::MakeRig(sim::RigOptions{});
  for (const CameraModel& cam : rig.cameras) {
    const MirrorGeometry g(cam, rig.display);
    const cv::Point3d tip(260, 150, 0);
    const cv::Vec3d c = cam.CenterInDisplay();
    const double to_camera = std::atan2(c[1] - tip.y, c[0] - tip.x), yaw = to_camera + CV_PI + 40 * CV_PI / 180;
    const cv::Point3d dir(std::cos(yaw) * std::cos(CV_PI / 4), std::sin(yaw) * std::cos(CV_PI / 4), -std::sin(CV_PI / 4));
    const cv::Point3d up = tip - 60 * dir;
    Detection q;
    q.tip_px = cam.Project(tip);
    const cv::Point2d k = cam.Project(up);
    q.yaw_deg = std::atan2(q.tip_px.y - k.y, q.tip_px.x - k.x) * 180 / CV_PI;
    q.width_px = 16 * g.PxPerMm(tip);
    q.score = 0.8;
    Detection end = q;
    end.tip_px = cam.Project(cv::Point3d(up.x, up.y, -up.z));
    end.score = 0.6;
    const double widths = cv::norm(end.tip_px - q.tip_px) / q.width_px;
    ASSERT_GT(widths, 2.5) << cam.name << ": the test's reflection must be long enough";
    ASSERT_LT(widths, 8) << cam.name;
    auto kept = [&](std::vector<Detection> d, DetectorOptions o = {}) {
      DropReflectionEnds(d, g, o);
      return d.size();
    };
    EXPECT_EQ(kept({q, end}), 1u) << cam.name;
    EXPECT_EQ(kept({end, q}), 1u) << cam.name << " (in either order)";
    DetectorOptions off;
    off.reflection_end_min_widths = 0;
    EXPECT_EQ(kept({q, end}, off), 2u) << cam.name;
    Detection strong = end;
    strong.score = 0.9;
    EXPECT_EQ(kept({q, strong}), 2u) << cam.name << ": the lower one scores higher";
    Detection beside = end;
    const cv::Point2d axis = (end.tip_px - q.tip_px) / cv::norm(end.tip_px - q.tip_px);
    beside.tip_px += 0.6 * q.width_px * cv::Point2d(-axis.y, axis.x);
    EXPECT_EQ(kept({q, beside}), 2u) << cam.name << ": 0.6 widths off the axis";
    Detection on_line = q;
    on_line.score = 0.6;
    on_line.tip_px = q.tip_px + (q.tip_px - k) / cv::norm(q.tip_px - k) * cv::norm(end.tip_px - q.tip_px);
    EXPECT_EQ(kept({q, on_line}), 2u) << cam.name << ": down the finger's own line, unmirrored";
  }
}

}  // namespace
}  // namespace mt::mirror
