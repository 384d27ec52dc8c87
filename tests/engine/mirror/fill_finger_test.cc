// The high-resolution tip finder on constructed windows: a finger drawn as a
// capsule over a background with a band across it.
#include "engine/mirror/detector.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

namespace mt::mirror {
namespace {

EdgeLine Vertical(double x, double y0, double y1) {
  EdgeLine l;
  l.b = x;
  l.y0 = y0;
  l.y1 = y1;
  return l;
}

struct Window {
  cv::Mat image{120, 100, CV_8UC3, cv::Scalar(70, 80, 90)};
  cv::Mat edges, dy;
  void Finish() {
    cv::Mat grey;
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
    cv::Canny(grey, edges, 24, 56, 3, true);
    cv::Sobel(grey, dy, CV_16S, 0, 1, 3);
  }
};

// The tip finder over the whole window, in the corridor x = 37.5..62.5 (25
// px wide) whose edges end at row 60.
std::optional<Fill> FillCorridor(const Window& w, WindowOutcome* why = nullptr) {
  return FillFinger(w.image, w.edges, w.dy, cv::Rect(0, 0, 100, 120), Vertical(37.5, 0, 60), Vertical(62.5, 0, 60), 60, 25, 6,
                    cv::Mat(), 0, why);
}

// A vertical finger of radius 12 px, axis x = 50, its rounded end's lowest
// point at y = 90, in front of a brighter horizontal band (rows 40-55).
Window FingerOverBand() {
  Window w;
  cv::rectangle(w.image, cv::Point(0, 40), cv::Point(99, 55), cv::Scalar(150, 170, 190), cv::FILLED);
  cv::rectangle(w.image, cv::Point(38, 0), cv::Point(62, 78), cv::Scalar(60, 70, 160), cv::FILLED);
  cv::circle(w.image, cv::Point(50, 78), 12, cv::Scalar(60, 70, 160), cv::FILLED, cv::LINE_8);
  w.Finish();
  return w;
}

TEST(FillFinger, CrossesTheBandItHidesAndEndsAtTheRoundedEnd) {
  Window w = FingerOverBand();
  // The low-resolution edges end near the band (where their contrast
  // changed); the area grows on down to the true end.
  auto fill = FillCorridor(w);
  ASSERT_TRUE(fill);
  EXPECT_NEAR(fill->bottom.x, 50, 1.0);
  EXPECT_NEAR(fill->bottom.y, 90.5, 0.5);  // between row 90 (finger) and 91 (background)
  EXPECT_GT(fill->width_fraction, 0.8);
  EXPECT_LT(fill->cap_fraction, 0.6);    // round: narrow just above its lowest point
  EXPECT_LT(fill->cap_of_widest, 0.7);   // ... of its own width too
  EXPECT_GT(fill->cap_fraction, DetectorOptions{}.min_cap_fraction);  // ... but not a point
}

TEST(FillFinger, WritesTheAreaIntoTheCallersBufferWhenGivenOne) {
  Window w = FingerOverBand();
  const cv::Rect roi(0, 0, 100, 120);
  std::vector<uint8_t> buffer(static_cast<size_t>(roi.area()) + 7, 9);
  const cv::Mat out(roi.size(), CV_8U, buffer.data() + 7);  // a view, not aligned
  auto own = FillCorridor(w);
  auto into = FillFinger(w.image, w.edges, w.dy, roi, Vertical(37.5, 0, 60), Vertical(62.5, 0, 60), 60, 25, 6, cv::Mat(), 0,
                         nullptr, 0, out);
  ASSERT_TRUE(own && into);
  EXPECT_EQ(into->mask.data, out.data);  // the caller's buffer, no new image
  EXPECT_EQ(cv::countNonZero(own->mask != into->mask), 0);
  EXPECT_GT(cv::countNonZero(into->mask), 500);
  EXPECT_EQ(cv::countNonZero(into->mask == 255), cv::countNonZero(into->mask));  // 0 or 255
  EXPECT_EQ(buffer[0], 9);  // nothing written before the view
}

// A finger touching the glass meets its reflection: two rounded ends of the
// same colour joined at a point. The area is cut at that waist, its tip the
// finger's end.
TEST(FillFinger, AFingerTouchingItsReflectionIsCutAtTheWaist) {
  Window w;
  const cv::Scalar skin(60, 70, 160);
  cv::rectangle(w.image, cv::Point(38, 0), cv::Point(62, 68), skin, cv::FILLED);
  cv::circle(w.image, cv::Point(50, 68), 12, skin, cv::FILLED, cv::LINE_8);  // the finger's end, lowest row 80
  cv::circle(w.image, cv::Point(50, 93), 12, skin, cv::FILLED, cv::LINE_8);  // its reflection's, from row 81
  w.Finish();
  auto fill = FillCorridor(w);
  ASSERT_TRUE(fill);
  EXPECT_NEAR(fill->bottom.x, 50, 1.0);
  EXPECT_NEAR(fill->bottom.y, 80.5, 1.5);
}

// An edge across the finger's rounded end that the area grows around (a
// shading line or a crease, open at either side): few of those rows'
// pixels are in the area, but its outline has no waist there, and the tip
// stays at the finger's end.
TEST(FillFinger, AnEdgeAcrossTheRoundedEndIsNoWaist) {
  Window w = FingerOverBand();  // lowest point y = 90
  cv::line(w.edges, cv::Point(42, 80), cv::Point(58, 80), cv::Scalar(255));  // the end spans x 39..61 in row 80
  auto fill = FillCorridor(w);
  ASSERT_TRUE(fill);
  EXPECT_NEAR(fill->bottom.x, 50, 1.0);
  EXPECT_NEAR(fill->bottom.y, 90.5, 0.5);
}

TEST(FillFinger, AFlatEndedBandIsNotARoundedEnd) {
  // A corridor over a band whose lower border is straight: the area ends flat.
  Window w;
  cv::rectangle(w.image, cv::Point(0, 30), cv::Point(99, 70), cv::Scalar(150, 120, 90), cv::FILLED);
  w.Finish();
  auto fill = FillCorridor(w);
  ASSERT_TRUE(fill);
  EXPECT_NEAR(fill->bottom.y, 70.5, 0.5);
  EXPECT_GT(fill->cap_fraction, 0.85);  // the detector's default max_cap_fraction
}

TEST(FillFinger, AnUprightNarrowerThanItsCorridorEndsFlat) {
  // A post 17 px wide in a 25 px corridor (its edges the post's and some
  // other's), its lower end cut straight by a band behind: against the
  // corridor its end looks narrow, against its own width it is flat.
  Window w;
  cv::rectangle(w.image, cv::Point(42, 0), cv::Point(58, 70), cv::Scalar(60, 90, 130), cv::FILLED);
  w.Finish();
  auto fill = FillCorridor(w);
  ASSERT_TRUE(fill);
  EXPECT_NEAR(fill->bottom.y, 70.5, 0.5);
  EXPECT_LT(fill->cap_fraction, DetectorOptions{}.max_cap_fraction);  // the corridor's test takes it for round
  EXPECT_GT(fill->cap_fraction, DetectorOptions{}.min_cap_fraction);
  EXPECT_GT(fill->cap_of_widest, DetectorOptions{}.max_cap_of_widest);
  EXPECT_NEAR(fill->cap_of_widest, 1.0, 1e-9);
  // A rounded finger of the same width in the same corridor stays round.
  Window f;
  cv::rectangle(f.image, cv::Point(42, 0), cv::Point(58, 62), cv::Scalar(60, 90, 130), cv::FILLED);
  cv::circle(f.image, cv::Point(50, 62), 8, cv::Scalar(60, 90, 130), cv::FILLED, cv::LINE_8);
  f.Finish();
  auto round = FillCorridor(f);
  ASSERT_TRUE(round);
  EXPECT_NEAR(round->bottom.y, 70.5, 0.5);
  EXPECT_LT(round->cap_of_widest, DetectorOptions{}.max_cap_of_widest);
}

// The rounded end in a window's Canny curves, asked of an area that looked
// flat: a finger's round end is one, a flat end as wide is not, and nor is
// the broad round of a hand's lower edge.
TEST(RoundEndUnder, AFingersRoundEndNotAFlatEndOrAHandsBroadRound) {
  const double rise = DetectorOptions{}.flat_cup_rise;
  Window finger;  // 17 px wide, its lowest row 70
  cv::rectangle(finger.image, cv::Point(42, 0), cv::Point(58, 62), cv::Scalar(60, 90, 130), cv::FILLED);
  cv::circle(finger.image, cv::Point(50, 62), 8, cv::Scalar(60, 90, 130), cv::FILLED, cv::LINE_8);
  finger.Finish();
  EXPECT_TRUE(RoundEndUnder(finger.edges, {50, 70.5}, 17, rise));
  EXPECT_FALSE(RoundEndUnder(finger.edges, {50, 60.5}, 17, rise));  // not under that point
  Window post;  // as wide, cut flat
  cv::rectangle(post.image, cv::Point(42, 0), cv::Point(58, 70), cv::Scalar(60, 90, 130), cv::FILLED);
  post.Finish();
  EXPECT_FALSE(RoundEndUnder(post.edges, {50, 70.5}, 17, rise));
  Window hand;  // a round of radius 40 ending at row 70
  cv::circle(hand.image, cv::Point(50, 30), 40, cv::Scalar(60, 90, 130), cv::FILLED, cv::LINE_8);
  hand.Finish();
  EXPECT_FALSE(RoundEndUnder(hand.edges, {50, 70.5}, 17, rise));
}

TEST(FillFinger, ASlantedCutIsNotARoundedEnd) {
  // A band whose lower border slants across the corridor (a finger lying
  // across the corridor's background edges, a beam behind): the area ends in
  // a point, narrower above its lowest point than any rounded end.
  Window w;
  const std::vector<cv::Point> band = {{0, 30}, {99, 30}, {99, 100}, {0, 50}};
  cv::fillConvexPoly(w.image, band, cv::Scalar(150, 120, 90));
  w.Finish();
  auto fill = FillCorridor(w);
  ASSERT_TRUE(fill);
  EXPECT_NEAR(fill->bottom.x, 61, 1.5);  // the corner at the lower end of the slant
  EXPECT_LT(fill->cap_fraction, DetectorOptions{}.min_cap_fraction);
  EXPECT_LT(fill->cap_fraction, DetectorOptions{}.max_cap_fraction);  // the flat-end test alone would take it
}

TEST(FillFinger, NoEndInsideTheWindowIsNoTip) {
  // The finger runs out of the window's lower border: its end is not seen.
  Window w;
  cv::rectangle(w.image, cv::Point(38, 0), cv::Point(62, 119), cv::Scalar(60, 70, 160), cv::FILLED);
  w.Finish();
  WindowOutcome why = WindowOutcome::kTip;
  EXPECT_FALSE(FillCorridor(w, &why));
  EXPECT_EQ(why, WindowOutcome::kNoEnd);
  // Seeded on an edge (a vertical Canny line through the seed): no area at all.
  w.edges.col(50).setTo(255);
  why = WindowOutcome::kTip;
  EXPECT_FALSE(FillCorridor(w, &why));
  EXPECT_EQ(why, WindowOutcome::kNoSeed);
  // A finger of 3 px between edges 25 px apart: its area is too small.
  Window thin;
  cv::rectangle(thin.image, cv::Point(49, 0), cv::Point(51, 55), cv::Scalar(60, 70, 160), cv::FILLED);
  thin.Finish();
  why = WindowOutcome::kTip;
  EXPECT_FALSE(FillFinger(thin.image, thin.edges, thin.dy, cv::Rect(0, 0, 100, 120), Vertical(37.5, 0, 60),
                          Vertical(62.5, 0, 60), 60, 25, 6, cv::Mat(), 0, &why));
  EXPECT_EQ(why, WindowOutcome::kSmallArea);
}

TEST(FillFinger, WindowOffsetIsFullResolution) {
  Window w = FingerOverBand();
  const cv::Rect roi(200, 300, 100, 120);  // the same window placed elsewhere in the image
  auto fill = FillFinger(w.image, w.edges, w.dy, roi, Vertical(237.5, 300, 360), Vertical(262.5, 300, 360), 360, 25, 6);
  ASSERT_TRUE(fill);
  EXPECT_NEAR(fill->bottom.x, 250, 1.0);
  EXPECT_NEAR(fill->bottom.y, 390.5, 0.5);
}

TEST(FillFinger, TwoFingersSideBySideEachKeepItsOwnTip) {
  // Two fingers of the same colour 2 px apart, their ends at different
  // heights: each corridor's area is its own finger's, and ends at its tip.
  Window w;
  const cv::Scalar skin(60, 70, 160);
  cv::rectangle(w.image, cv::Point(20, 0), cv::Point(44, 70), skin, cv::FILLED);
  cv::circle(w.image, cv::Point(32, 70), 12, skin, cv::FILLED, cv::LINE_8);  // lowest row 82
  cv::rectangle(w.image, cv::Point(47, 0), cv::Point(71, 55), skin, cv::FILLED);
  cv::circle(w.image, cv::Point(59, 55), 12, skin, cv::FILLED, cv::LINE_8);  // lowest row 67
  cv::line(w.image, cv::Point(45, 0), cv::Point(45, 119), cv::Scalar(30, 35, 80));  // the shadow between them
  cv::line(w.image, cv::Point(46, 0), cv::Point(46, 119), cv::Scalar(30, 35, 80));
  w.Finish();
  const cv::Rect roi(0, 0, 100, 120);
  auto a = FillFinger(w.image, w.edges, w.dy, roi, Vertical(19.5, 0, 50), Vertical(44.5, 0, 50), 50, 25, 6);
  auto b = FillFinger(w.image, w.edges, w.dy, roi, Vertical(46.5, 0, 40), Vertical(71.5, 0, 40), 40, 25, 6);
  ASSERT_TRUE(a);
  ASSERT_TRUE(b);
  EXPECT_NEAR(a->bottom.x, 32, 1.0);
  EXPECT_NEAR(a->bottom.y, 82.5, 0.5);
  EXPECT_NEAR(b->bottom.x, 59, 1.0);
  EXPECT_NEAR(b->bottom.y, 67.5, 0.5);
}

// A skin-coloured finger whose end fades into glass of the same brightness
// (a soft edge: no Canny edge, and no step between neighbours the fill
// would stop at): grown by colour alone the area runs on to the window's
// border; with the skin barrier it ends where the colour stops being skin's.
TEST(FillFinger, TheSkinBarrierStopsTheAreaWhereASoftEdgeFadesIntoTheGlass) {
  Window w;
  w.image.setTo(cv::Scalar(160, 145, 120));  // bluish grey, about the finger's brightness
  cv::rectangle(w.image, cv::Point(38, 0), cv::Point(62, 78), cv::Scalar(110, 140, 200), cv::FILLED);
  cv::circle(w.image, cv::Point(50, 78), 12, cv::Scalar(110, 140, 200), cv::FILLED, cv::LINE_8);
  cv::GaussianBlur(w.image, w.image, cv::Size(0, 0), 8);
  w.Finish();
  const cv::Rect roi(0, 0, 100, 120);
  auto plain = FillFinger(w.image, w.edges, w.dy, roi, Vertical(37.5, 0, 60), Vertical(62.5, 0, 60), 60, 25, 6);
  EXPECT_FALSE(plain) << "the area ended at y " << plain->bottom.y;
  cv::Mat skin;
  SkinMask(w.image, DetectorOptions{}, skin);
  auto fill = FillFinger(w.image, w.edges, w.dy, roi, Vertical(37.5, 0, 60), Vertical(62.5, 0, 60), 60, 25, 6, skin);
  ASSERT_TRUE(fill);
  EXPECT_NEAR(fill->bottom.x, 50, 2.0);
  EXPECT_NEAR(fill->bottom.y, 90, 6.0);
  EXPECT_LT(fill->cap_fraction, 0.85);  // still a rounded end
}

// A shading edge along the finger, crossing to its far side (the part turned
// away from the light is darker, of the same chromaticity): the long part
// split off, which holds the rounded end, joins the body, and the tip is the
// end's lowest point, not the corner where the shading edge meets the side.
TEST(FillFinger, APartSplitOffByShadingJoinsTheArea) {
  Window w;
  const cv::Scalar skin(110, 140, 200);
  cv::rectangle(w.image, cv::Point(38, 0), cv::Point(62, 78), skin, cv::FILLED);
  cv::circle(w.image, cv::Point(50, 78), 12, skin, cv::FILLED, cv::LINE_8);
  for (int y = 0; y < w.image.rows; ++y)
    for (int x = 38; x <= 62; ++x) {
      cv::Vec3b& p = w.image.at<cv::Vec3b>(y, x);
      if (x < 35 + 0.25 * y && p[2] == 200) p = cv::Vec3b(66, 84, 120);  // skin x 0.6
    }
  w.Finish();
  const cv::Rect roi(0, 0, 100, 120);
  cv::Mat skin_ranges;
  SkinMask(w.image, DetectorOptions{}, skin_ranges);
  auto split = FillFinger(w.image, w.edges, w.dy, roi, Vertical(37.5, 0, 60), Vertical(62.5, 0, 60), 60, 25, 6, skin_ranges, 0);
  ASSERT_TRUE(split);
  EXPECT_GT(cv::norm(split->bottom - cv::Point2d(50, 90.5)), 5.0) << "the shading edge did not split the area";
  auto merged =
      FillFinger(w.image, w.edges, w.dy, roi, Vertical(37.5, 0, 60), Vertical(62.5, 0, 60), 60, 25, 6, skin_ranges, 0.01);
  ASSERT_TRUE(merged);
  EXPECT_NEAR(merged->bottom.x, 50, 1.5);
  EXPECT_NEAR(merged->bottom.y, 90.5, 1.0);
}

// Below its rounded end the finger fades, without an edge, into a strip of
// the scene behind of about its brightness but greyer (a wooden post seen
// past the tip): the area runs on down the strip. Cut where its rows turn
// from the body's chromaticity, it ends at the fingertip; a strip of the
// finger's own chromaticity, only darker (shading), is not cut.
TEST(FillFinger, TheAreaEndsWhereItsRowsTurnFromTheFingersChromaticity) {
  auto finger_over_strip = [](const cv::Vec3d& strip) {
    Window w;
    const cv::Vec3d skin(60, 70, 160);
    for (int y = 80; y <= 112; ++y) {
      const double t = std::clamp((y - 90) / 12.0, 0.0, 1.0);  // per row at most 6 grey of any channel (the fill step)
      const cv::Vec3d c = (1 - t) * skin + t * strip;
      cv::line(w.image, cv::Point(44, y), cv::Point(56, y), cv::Scalar(c[0], c[1], c[2]));
    }
    cv::rectangle(w.image, cv::Point(38, 0), cv::Point(62, 78), cv::Scalar(skin[0], skin[1], skin[2]), cv::FILLED);
    cv::circle(w.image, cv::Point(50, 78), 12, cv::Scalar(skin[0], skin[1], skin[2]), cv::FILLED, cv::LINE_8);
    w.Finish();
    return w;
  };
  const cv::Rect roi(0, 0, 100, 120);
  auto fill = [&](const Window& w, double end_chroma) {
    return FillFinger(w.image, w.edges, w.dy, roi, Vertical(37.5, 0, 60), Vertical(62.5, 0, 60), 60, 25, 6, cv::Mat(),
                      0, nullptr, end_chroma);
  };
  const Window grey = finger_over_strip({100, 100, 110});
  auto on = fill(grey, 0);
  ASSERT_TRUE(on);
  EXPECT_GT(on->bottom.y, 108) << "the area should run down the strip without the cut";
  auto cut = fill(grey, 0.02);
  ASSERT_TRUE(cut);
  EXPECT_NEAR(cut->bottom.x, 50, 1.0);
  EXPECT_NEAR(cut->bottom.y, 91, 2.0);
  // The same strip in the finger's colour at 0.6 of its brightness.
  const Window dark = finger_over_strip({36, 42, 96});
  auto shaded = fill(dark, 0.02), shaded_uncut = fill(dark, 0);
  ASSERT_TRUE(shaded && shaded_uncut);
  EXPECT_GT(shaded->bottom.y, 96) << "shading alone must not cut the area";
  EXPECT_EQ(shaded->bottom, shaded_uncut->bottom);
}

// A finger found by one edge, the other a guess: its area's side runs along
// the seen edge; the scene behind, grown from the guessed side (a pillar
// beside the edge), does not.
// The finger's image direction from its area: the midline of its rows above
// the rounded end (whose last rows, the cap, lean however the end is lit).
TEST(EndChordCentre, TheRoundedEndsColumnNotALowBumpBesideIt) {
  // A finger's rounded end (a disc about column 30) with a bump of three
  // pixels hanging one row below it at columns 36-38: the lowest row's mean
  // column is the bump's (37); the middle of the end's lowest rows is the disc's.
  cv::Mat area(60, 60, CV_8U, cv::Scalar(0));
  cv::rectangle(area, cv::Point(20, 0), cv::Point(40, 30), cv::Scalar(255), cv::FILLED);
  cv::circle(area, cv::Point(30, 30), 10, cv::Scalar(255), cv::FILLED);
  cv::line(area, cv::Point(36, 41), cv::Point(38, 41), cv::Scalar(255));
  EXPECT_DOUBLE_EQ(EndChordCentre(area, 0), 37.0) << "the lowest row alone";
  EXPECT_NEAR(EndChordCentre(area, 2), 30.0, 0.5);
  EXPECT_NEAR(EndChordCentre(area, 2, 35), 30.0, 0.5) << "lowest row at or above row 35: the disc's";
  EXPECT_EQ(EndChordCentre(cv::Mat(10, 10, CV_8U, cv::Scalar(0)), 2), -1.0) << "no area";
}

TEST(AreaAxisSlope, TheMidlineOfTheAreasRowsAboveItsEnd) {
  cv::Mat area(120, 100, CV_8U, cv::Scalar(0));
  // A finger 16 px wide leaning x = 0.4 y + 10 down to row 90 ...
  for (int y = 20; y <= 90; ++y)
    area.row(y).colRange(cvRound(0.4 * y + 2), cvRound(0.4 * y + 18)).setTo(255);
  // ... whose last 8 rows are a cap lit off to one side.
  for (int y = 83; y <= 90; ++y) area.row(y).setTo(0), area.row(y).colRange(20, 40).setTo(255);
  const auto m = AreaAxisSlope(area, 90, 16, 3);
  ASSERT_TRUE(m.has_value());
  EXPECT_NEAR(*m, 0.4, 0.02);
  // Too few rows above the end to say: none.
  EXPECT_FALSE(AreaAxisSlope(area(cv::Rect(0, 78, 100, 13)), 12, 16, 3).has_value());
}

TEST(EdgeSupport, AFingersAreaRunsAlongTheEdgeItWasFoundBy) {
  Window w = FingerOverBand();
  auto fill = FillFinger(w.image, w.edges, w.dy, cv::Rect(0, 0, 100, 120), Vertical(38, 10, 78), Vertical(62, 10, 78), 78,
                         24, 12);
  ASSERT_TRUE(fill.has_value());
  EXPECT_GT(EdgeSupport(fill->mask, {0, 0}, Vertical(38, 10, 78), -1, 2), 0.9);
  EXPECT_GT(EdgeSupport(fill->mask, {0, 0}, Vertical(62, 10, 78), +1, 2), 0.9);
  // The same area placed in the frame at (200, 300): the edge's coordinates are the frame's.
  EXPECT_GT(EdgeSupport(fill->mask, {200, 300}, Vertical(238, 310, 378), -1, 2), 0.9);
  EXPECT_LT(EdgeSupport(fill->mask, {200, 300}, Vertical(38, 310, 378), -1, 2), 0.01);
  // The guessed side's line, a width from the seen edge: nothing ends on it.
  EXPECT_LT(EdgeSupport(fill->mask, {0, 0}, Vertical(14, 10, 78), -1, 2), 0.01);

  // A pillar's area 8 px beside the edge; half of it along the edge.
  cv::Mat pillar(120, 100, CV_8U, cv::Scalar(0));
  pillar(cv::Rect(46, 0, 25, 79)).setTo(255);
  EXPECT_LT(EdgeSupport(pillar, {0, 0}, Vertical(38, 10, 78), -1, 2), 0.01);
  pillar(cv::Rect(38, 45, 8, 34)).setTo(255);  // rows 45..78 of the 69 beside the edge
  EXPECT_NEAR(EdgeSupport(pillar, {0, 0}, Vertical(38, 10, 78), -1, 2), 34.0 / 69.0, 1e-9);
  // No row beside the edge: none supports it.
  EXPECT_EQ(EdgeSupport(pillar, {0, 0}, Vertical(38, 90, 110), -1, 2), 0.0);
}

// The tip finder's flood fill is cv::floodFill's (4-connected, floating
// range, mask only): the same area, box, mask and mean colour on random grey
// and colour images, smooth and rough, with random barriers.
TEST(SkinRunPx, CountsSkinAcrossARowUpToAnEdgeNonSkinOrTheLimit) {
  const DetectorOptions o;
  cv::Mat image(10, 100, CV_8UC3, cv::Scalar(126, 126, 126));  // grey: not skin
  cv::rectangle(image, cv::Point(20, 0), cv::Point(59, 9), cv::Scalar(90, 110, 170), cv::FILLED);  // skin, x 20..59
  const cv::Mat none;
  EXPECT_EQ(SkinRunPx(image, {30, 5}, none, {0, 0}, 100, o), 40);
  EXPECT_EQ(SkinRunPx(image, {10, 5}, none, {0, 0}, 100, o), 0) << "starts off skin";
  EXPECT_EQ(SkinRunPx(image, {30, 5}, none, {0, 0}, 5, o), 11) << "5 to each side";
  EXPECT_EQ(SkinRunPx(image, {30, 20}, none, {0, 0}, 100, o), 0) << "outside the image";
  // An edge map over part of the image, placed at (25, 0): an edge at x 40 ends the run.
  cv::Mat edges(10, 30, CV_8U, cv::Scalar(0));
  edges.at<uint8_t>(5, 15) = 255;
  EXPECT_EQ(SkinRunPx(image, {30, 5}, edges, {25, 0}, 100, o), 20) << "x 20..39";
  EXPECT_EQ(SkinRunPx(image, {30, 4}, edges, {25, 0}, 100, o), 40) << "another row";
  // Skin running to the image border stops there.
  EXPECT_EQ(SkinRunPx(image(cv::Rect(30, 0, 70, 10)), {5, 5}, none, {0, 0}, 100, o), 30);
  // With the gradient along the run: an edge where the brightness changes
  // along it by less than end_run_edge_grey a pixel (a shading line the run
  // crosses, or runs along) does not stop it; a stronger one does.
  ASSERT_GT(o.end_run_edge_grey, 2);
  cv::Mat dx(10, 30, CV_16S, cv::Scalar(0));
  dx.at<int16_t>(5, 15) = static_cast<int16_t>(4 * (o.end_run_edge_grey - 1));  // Sobel 3x3: 4 per grey level
  EXPECT_EQ(SkinRunPx(image, {30, 5}, edges, {25, 0}, 100, o, dx), 40) << "a weak edge";
  dx.at<int16_t>(5, 15) = static_cast<int16_t>(-4 * (o.end_run_edge_grey + 1));
  EXPECT_EQ(SkinRunPx(image, {30, 5}, edges, {25, 0}, 100, o, dx), 20) << "a strong edge, either way";
  dx.at<int16_t>(5, 15) = 0;
  DetectorOptions every = o;
  every.end_run_edge_grey = 0;
  EXPECT_EQ(SkinRunPx(image, {30, 5}, edges, {25, 0}, 100, every, dx), 20) << "0: every edge stops it";
}

TEST(EndCutByBorder, AnAreaReachingTheImagesSideBorderInItsLowestRows) {
  cv::Mat area(40, 30, CV_8U, cv::Scalar(0));
  area(cv::Rect(0, 0, 20, 30)).setTo(255);  // the area, its lowest row 29, touching the window's left column
  const double bottom_y = 100 + 29.5;        // the window's top is image row 100
  // At the image's left border (window x 0), the right one (the window ends at the image's width), neither.
  EXPECT_TRUE(EndCutByBorder(area, cv::Rect(0, 100, 30, 40), 640, bottom_y, 5));
  EXPECT_FALSE(EndCutByBorder(area, cv::Rect(610, 100, 30, 40), 640, bottom_y, 5));
  EXPECT_FALSE(EndCutByBorder(area, cv::Rect(200, 100, 30, 40), 640, bottom_y, 5));
  // It touches only higher up: not within the lowest rows.
  area(cv::Rect(0, 20, 3, 10)).setTo(0);
  EXPECT_FALSE(EndCutByBorder(area, cv::Rect(0, 100, 30, 40), 640, bottom_y, 5));
  EXPECT_TRUE(EndCutByBorder(area, cv::Rect(0, 100, 30, 40), 640, bottom_y, 10));
  // The right border.
  cv::Mat right(40, 30, CV_8U, cv::Scalar(0));
  right(cv::Rect(12, 0, 18, 30)).setTo(255);
  EXPECT_TRUE(EndCutByBorder(right, cv::Rect(610, 100, 30, 40), 640, bottom_y, 5));
}

TEST(FloodFill4, FillsWhatCvFloodFillFills) {
  cv::RNG rng(1);
  int compared = 0;
  for (int t = 0; t < 600; ++t) {
    const int cn = t % 2 ? 3 : 1;
    cv::Mat img(30 + t % 17, 40 + t % 13, CV_8UC(cn));
    rng.fill(img, cv::RNG::UNIFORM, 0, 40 + t % 200);
    if (t % 3 == 0) cv::GaussianBlur(img, img, cv::Size(5, 5), 1.5);
    cv::Mat mask(img.rows + 2, img.cols + 2, CV_8U, cv::Scalar(1)), r(img.size(), CV_8U);
    cv::Mat inner = mask(cv::Rect(1, 1, img.cols, img.rows));
    rng.fill(r, cv::RNG::UNIFORM, 0, 100);
    inner.setTo(0);
    inner.setTo(1, r < 10);
    const cv::Point seed(rng.uniform(0, img.cols), rng.uniform(0, img.rows));
    if (inner.at<uint8_t>(seed)) continue;
    const double step = rng.uniform(1.0, 12.0);
    cv::Mat theirs = mask.clone(), ours = mask.clone();
    cv::Rect box;
    const int area = cv::floodFill(img, theirs, seed, cv::Scalar(), &box, cv::Scalar::all(step), cv::Scalar::all(step),
                                   4 | cv::FLOODFILL_MASK_ONLY | (255 << 8));
    std::vector<cv::Point> filled;
    const Flood f = FloodFill4(img, ours, seed, step, 255, filled);
    ASSERT_EQ(f.area, area) << "case " << t;
    ASSERT_EQ(f.box, box) << "case " << t;
    ASSERT_EQ(cv::countNonZero(theirs != ours), 0) << "case " << t;
    ASSERT_EQ(static_cast<int>(filled.size()), area);
    const cv::Scalar mean = cv::mean(img, theirs(cv::Rect(1, 1, img.cols, img.rows)) == 255);
    for (int c = 0; c < cn; ++c) EXPECT_EQ(f.sum[c] * (1.0 / f.area), mean[c]) << "case " << t;
    ++compared;
  }
  EXPECT_GT(compared, 500);
}

}  // namespace
}  // namespace mt::mirror
