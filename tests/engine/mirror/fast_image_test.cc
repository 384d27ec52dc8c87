#include "engine/mirror/fast_image.h"

#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "engine/mirror/detector.h"
#include "engine/sim/sim_source.h"

namespace mt::mirror {
namespace {

// Grey frames of the simulated rig (all three cameras) and noise, smoothed
// and not: the kernels must give OpenCV's result on every one.
std::vector<cv::Mat> TestImages() {
  std::vector<cv::Mat> out;
  sim::SimSource src(sim::SimSourceOptions{});
  for (int f = 0; f < 12; f += 3)
    for (const auto& fr : src.Render(f).frames) {
      cv::Mat g;
      cv::cvtColor(fr.image, g, cv::COLOR_BGR2GRAY);
      out.push_back(g);
    }
  cv::RNG rng(7);
  for (int i = 0; i < 6; ++i) {
    cv::Mat a(96 + 4 * i, 128 + 8 * i, CV_8U);
    rng.fill(a, cv::RNG::UNIFORM, 0, 256);
    if (i % 2) cv::GaussianBlur(a, a, cv::Size(5, 5), 1.3);
    out.push_back(a);
  }
  return out;
}

int Differing(const cv::Mat& a, const cv::Mat& b) {
  EXPECT_EQ(a.size(), b.size());
  EXPECT_EQ(a.type(), b.type());
  return a.size() == b.size() && a.type() == b.type() ? cv::countNonZero(a != b) : -1;
}

TEST(AreaDownscale4, IsOpenCvsAreaResizeBitForBit) {
  for (const cv::Mat& g : TestImages()) {
    cv::Mat ours, theirs;
    AreaDownscale4(g, ours);
    cv::resize(g, theirs, cv::Size(g.cols / 4, g.rows / 4), 0, 0, cv::INTER_AREA);
    EXPECT_EQ(Differing(ours, theirs), 0) << g.size();
  }
}

TEST(AreaDownscale4, RoundsHalfToEven) {
  // Blocks summing to 16 q + 8: OpenCV's cvRound goes to the even neighbour.
  cv::Mat g(4, 8, CV_8U, cv::Scalar(2));
  g(cv::Rect(0, 0, 4, 4)).setTo(2), g.at<uint8_t>(0, 0) = 10;  // 15 * 2 + 10 = 40 = 16 * 2 + 8: 2.5 -> 2
  g(cv::Rect(4, 0, 4, 4)).setTo(3), g.at<uint8_t>(0, 4) = 11;  // 15 * 3 + 11 = 56 = 16 * 3 + 8: 3.5 -> 4
  cv::Mat out;
  AreaDownscale4(g, out);
  EXPECT_EQ(out.at<uint8_t>(0, 0), 2);
  EXPECT_EQ(out.at<uint8_t>(0, 1), 4);
  cv::Mat theirs;
  cv::resize(g, theirs, cv::Size(2, 1), 0, 0, cv::INTER_AREA);
  EXPECT_EQ(Differing(out, theirs), 0);
}

TEST(Sobel3x3, IsOpenCvsIsolatedSobelBitForBitReflectedOrReplicated) {
  std::vector<int16_t> rows;
  int compared = 0;
  std::vector<cv::Mat> images = TestImages();
  // Odd sizes (SIMD tails), single rows and columns, one pixel.
  cv::RNG rng(3);
  for (cv::Size sz : {cv::Size(1, 1), cv::Size(1, 9), cv::Size(9, 1), cv::Size(2, 2), cv::Size(17, 3), cv::Size(31, 23)}) {
    cv::Mat a(sz, CV_8U);
    rng.fill(a, cv::RNG::UNIFORM, 0, 256);
    images.push_back(a);
  }
  // Each image with AVX2 (when the CPU has it), then without.
  const size_t n_images = images.size();
  for (size_t k = 0; k < 2 * n_images; ++k) {
    const bool extensions = k < n_images;
    const cv::Mat& g = images[k % n_images];
    UseCpuExtensions(extensions);
    // The whole image, and a view whose surroundings must not be used.
    for (bool view : {false, true}) {
      const cv::Mat im = view && g.cols > 20 ? g(cv::Rect(11, 5, g.cols / 2, g.rows / 2)) : g;
      cv::Mat dx, dy, their_dx, their_dy;
      Sobel3x3(im, dx, dy, rows);
      cv::Sobel(im, their_dx, CV_16S, 1, 0, 3, 1, 0, cv::BORDER_DEFAULT | cv::BORDER_ISOLATED);
      cv::Sobel(im, their_dy, CV_16S, 0, 1, 3, 1, 0, cv::BORDER_DEFAULT | cv::BORDER_ISOLATED);
      EXPECT_EQ(Differing(dx, their_dx), 0) << im.size() << " view " << view;
      EXPECT_EQ(Differing(dy, their_dy), 0) << im.size() << " view " << view;
      // The border replicated (as cv::Canny of an image takes its gradients).
      Sobel3x3(im, dx, dy, rows, true);
      cv::Sobel(im, their_dx, CV_16S, 1, 0, 3, 1, 0, cv::BORDER_REPLICATE | cv::BORDER_ISOLATED);
      cv::Sobel(im, their_dy, CV_16S, 0, 1, 3, 1, 0, cv::BORDER_REPLICATE | cv::BORDER_ISOLATED);
      EXPECT_EQ(Differing(dx, their_dx), 0) << im.size() << " view " << view << " replicated";
      EXPECT_EQ(Differing(dy, their_dy), 0) << im.size() << " view " << view << " replicated";
      ++compared;
    }
  }
  UseCpuExtensions(true);
  EXPECT_EQ(compared, 96);
  // Into views of larger buffers (the detector's window groups), nothing else written.
  cv::Mat g = images[0](cv::Rect(100, 80, 64, 48));
  cv::Mat bx(100, 120, CV_16S, cv::Scalar(7)), by(100, 120, CV_16S, cv::Scalar(7));
  cv::Mat vx = bx(cv::Rect(10, 20, 64, 48)), vy = by(cv::Rect(10, 20, 64, 48)), their_dx, their_dy;
  Sobel3x3(g, vx, vy, rows);
  cv::Sobel(g, their_dx, CV_16S, 1, 0, 3, 1, 0, cv::BORDER_DEFAULT | cv::BORDER_ISOLATED);
  cv::Sobel(g, their_dy, CV_16S, 0, 1, 3, 1, 0, cv::BORDER_DEFAULT | cv::BORDER_ISOLATED);
  EXPECT_EQ(vx.data, bx.ptr<uint8_t>(20) + 10 * sizeof(int16_t));
  EXPECT_EQ(Differing(vx, their_dx), 0);
  EXPECT_EQ(Differing(vy, their_dy), 0);
  EXPECT_GT(cv::countNonZero(their_dx), 0);
  EXPECT_EQ(cv::countNonZero(bx != 7) - cv::countNonZero(vx != 7), 0);
  EXPECT_EQ(cv::countNonZero(by != 7) - cv::countNonZero(vy != 7), 0);
}

TEST(Canny16, IsOpenCvsCannyBitForBit) {
  CannyScratch scratch;
  int images = 0;
  for (const cv::Mat& g : TestImages()) {
    for (bool isolated_view : {false, true}) {
      // A view inside a larger image, its gradients with the border isolated
      // (as the detector's window groups take them), and the whole image.
      const cv::Mat im = isolated_view ? g(cv::Rect(11, 5, g.cols / 2, g.rows / 2)) : g;
      const int border = isolated_view ? cv::BORDER_DEFAULT | cv::BORDER_ISOLATED : cv::BORDER_REPLICATE;
      cv::Mat dx, dy;
      cv::Sobel(im, dx, CV_16S, 1, 0, 3, 1, 0, border);
      cv::Sobel(im, dy, CV_16S, 0, 1, 3, 1, 0, border);
      for (bool l2 : {false, true}) {
        for (auto [low, high] : {std::pair{20.0, 80.0}, std::pair{10.0, 28.0}, std::pair{60.0, 30.0}}) {
          cv::Mat ours, theirs, narrow;
          cv::Canny(dx, dy, theirs, low, high, l2);
          EXPECT_GT(cv::countNonZero(theirs), 0);  // the test compares edges, not two empty maps
          // The 32-bit suppression, and the 16-bit one (L1 of an 8-bit
          // image's Sobel gradients), with AVX2 (when the CPU has it) and without.
          for (bool extensions : {true, false}) {
            UseCpuExtensions(extensions);
            Canny16(dx, dy, ours, low, high, l2, scratch);
            EXPECT_EQ(Differing(ours, theirs), 0)
                << im.size() << " l2 " << l2 << " low " << low << " high " << high << " extensions " << extensions;
            Canny16(dx, dy, narrow, low, high, l2, scratch, 4 * 255);
            EXPECT_EQ(Differing(narrow, theirs), 0)
                << im.size() << " l2 " << l2 << " low " << low << " high " << high << " narrow, extensions " << extensions;
          }
          UseCpuExtensions(true);
        }
      }
      if (!isolated_view) {  // Canny of the image itself: its own gradients, border replicated
        cv::Mat ours, theirs;
        cv::Canny(im, theirs, 10, 28, 3, true);
        for (bool extensions : {true, false}) {
          UseCpuExtensions(extensions);
          Canny16(dx, dy, ours, 10, 28, true, scratch);
          EXPECT_EQ(Differing(ours, theirs), 0) << im.size() << " extensions " << extensions;
        }
        UseCpuExtensions(true);
      }
      ++images;
    }
  }
  EXPECT_EQ(images, 36);
}

// Gradient fields that are not an image's: every direction and magnitude up
// to a Sobel's of an 8-bit image (+-1020), pixel by pixel at random, and the
// same with |dx| = |dy| or one of them 0 (the direction test's edge cases).
TEST(Canny16, TheSixteenBitSuppressionIsOpenCvsOnAnyGradientsOfAnEightBitImage) {
  cv::RNG rng(11);
  CannyScratch scratch;
  int edges = 0;
  for (int t = 0; t < 6; ++t) {
    cv::Mat dx(120 + t, 161 + 3 * t, CV_16S), dy(dx.size(), CV_16S);
    rng.fill(dx, cv::RNG::UNIFORM, -1020, 1021);
    rng.fill(dy, cv::RNG::UNIFORM, -1020, 1021);
    if (t == 1) dy = cv::abs(dx);
    if (t == 2) dy.setTo(0, cv::abs(dy) < 400);
    if (t == 3) dx.setTo(0, cv::abs(dx) < 400);
    if (t >= 4) cv::GaussianBlur(dx, dx, cv::Size(5, 5), 1.5), cv::GaussianBlur(dy, dy, cv::Size(5, 5), 1.5);
    for (auto [low, high] : {std::pair{20.0, 80.0}, std::pair{300.0, 900.0}, std::pair{0.0, 1500.0}}) {
      cv::Mat ours, theirs;
      cv::Canny(dx, dy, theirs, low, high, false);
      for (bool extensions : {true, false}) {  // with AVX2 (when the CPU has it) and without
        UseCpuExtensions(extensions);
        Canny16(dx, dy, ours, low, high, false, scratch, 1020);
        EXPECT_EQ(Differing(ours, theirs), 0) << "case " << t << " low " << low << " high " << high << " extensions " << extensions;
      }
      UseCpuExtensions(true);
      edges += cv::countNonZero(theirs);
    }
  }
  EXPECT_GT(edges, 50000);  // edges compared, not empty maps (the smoothed fields have few strong pixels)
}

TEST(Canny16, WritesIntoAViewOfALargerBuffer) {
  cv::Mat g(60, 80, CV_8U, cv::Scalar(40));
  g(cv::Rect(30, 0, 50, 60)).setTo(200);
  cv::Mat dx, dy;
  cv::Sobel(g, dx, CV_16S, 1, 0);
  cv::Sobel(g, dy, CV_16S, 0, 1);
  cv::Mat buffer(100, 120, CV_8U, cv::Scalar(7));
  cv::Mat view = buffer(cv::Rect(10, 20, 80, 60));
  CannyScratch scratch;
  Canny16(dx, dy, view, 20, 80, false, scratch);
  EXPECT_EQ(view.data, buffer.ptr<uint8_t>(20) + 10);  // not reallocated
  EXPECT_EQ(cv::countNonZero(view.col(29) | view.col(30)), 60);  // the step's edge, top to bottom
  EXPECT_EQ(buffer.at<uint8_t>(0, 0), 7);  // nothing outside the view written
  EXPECT_EQ(buffer.at<uint8_t>(80, 90), 7);
}

// R - G of an 8-bit BGR image as float, area-resized to 1/factor of each
// side (the whole blocks): the reference for BlockMeanRedMinusGreen and the
// detector's R - G background.
cv::Mat RedMinusGreenAreaResized(const cv::Mat& bgr, int factor) {
  cv::Mat ch[3], r, g, out;
  cv::split(bgr, ch);
  ch[2].convertTo(r, CV_32F);
  ch[1].convertTo(g, CV_32F);
  const cv::Mat rg = r - g;
  const cv::Size low(bgr.cols / factor, bgr.rows / factor);
  cv::resize(rg(cv::Rect(0, 0, low.width * factor, low.height * factor)), out, low, 0, 0, cv::INTER_AREA);
  return out;
}

// R - G at low resolution is OpenCV's area resize of R - G, bit for bit for
// factors 1, 2 and 4, on noise and on a simulated frame, with a width that is
// not a whole number of blocks or SIMD lanes.
TEST(FastImage, BlockMeanRedMinusGreenIsOpenCvsAreaResize) {
  cv::Mat noise(122, 250, CV_8UC3);
  cv::randu(noise, 0, 256);
  const cv::Mat frame = sim::SimSource(sim::SimSourceOptions{}).Render(0).frames[0].image;
  std::vector<int16_t> scratch;
  const cv::Mat* images[] = {&noise, &frame};
  // With SSSE3 (when the CPU has it) and without: both paths.
  for (bool extensions : {true, false}) {
    UseCpuExtensions(extensions);
    for (const cv::Mat* image : images) {
      for (int factor : {1, 2, 3, 4}) {
        cv::Mat ours;
        BlockMeanRedMinusGreen(*image, factor, ours, scratch);
        const cv::Mat ref = RedMinusGreenAreaResized(*image, factor);
        ASSERT_EQ(ours.size(), cv::Size(image->cols / factor, image->rows / factor));
        EXPECT_EQ(cv::norm(ours, ref, cv::NORM_INF), 0.0)
            << "factor " << factor << ", " << image->cols << " wide, extensions " << extensions;
      }
    }
  }
  UseCpuExtensions(true);
}

// The faster paths for newer CPUs change nothing the detector finds: two
// detectors, one with them and one without, side by side over 40 frames of
// a camera with sensor noise 5 (its noisy windows take the median-filtered
// path too), give the same detections, number for number.
TEST(CameraDetector, FindsTheSameWithAndWithoutTheFasterKernels) {
  sim::SimSourceOptions so;
  so.render.noise_sigma_dn = 5;
  sim::SimSource src(so);
  const auto rig = src.rig();
  const int cam = 1;
  CameraDetector fast(DetectorOptions{}, MirrorGeometry(rig.cameras[cam], rig.display), 4);
  CameraDetector baseline(DetectorOptions{}, MirrorGeometry(rig.cameras[cam], rig.display), 4);
  int detections = 0;
  for (int f = 0; f < 40; ++f) {
    const cv::Mat image = src.Render(f).frames[cam].image;
    UseCpuExtensions(true);
    const std::vector<Detection> a = fast.Process(image).detections;
    UseCpuExtensions(false);
    const std::vector<Detection> b = baseline.Process(image).detections;
    UseCpuExtensions(true);
    ASSERT_EQ(a.size(), b.size()) << "frame " << f;
    for (size_t k = 0; k < a.size(); ++k) {
      EXPECT_EQ(a[k].tip_px, b[k].tip_px) << "frame " << f;
      EXPECT_EQ(a[k].yaw_deg, b[k].yaw_deg) << "frame " << f;
      EXPECT_EQ(a[k].score, b[k].score) << "frame " << f;
    }
    detections += static_cast<int>(a.size());
  }
  EXPECT_GT(detections, 40);  // the frames have fingers in them
}

// The detector's interest areas and change image, computed in one pass, are
// the OpenCV expressions of the background model bit for bit: the model is
// run here in those expressions beside the detector, frame after frame.
TEST(CameraDetector, InterestIsTheOpenCvBackgroundModelBitForBit) {
  sim::SimSource src(sim::SimSourceOptions{});
  const auto rig = src.rig();
  const int cam = 1;
  const DetectorOptions o;
  CameraDetector det(o, MirrorGeometry(rig.cameras[cam], rig.display), 4);
  cv::Mat background, previous, background_rg;
  std::vector<cv::Point2d> last_tips;
  int compared = 0;
  for (int f = 0; f < 40; ++f) {
    const cv::Mat image = src.Render(f).frames[cam].image;
    const DetectorStages& st = det.Process(image);
    const cv::Mat& grey = st.low_grey;
    const cv::Mat rg = RedMinusGreenAreaResized(image, 4);  // chroma_background
    if (f == 0) {
      grey.convertTo(background, CV_32F);
      previous = grey.clone();
      background_rg = rg.clone();
    } else {
      const double mean_now = cv::mean(grey)[0];
      const double gain_bg = std::clamp(mean_now / std::max(1.0, cv::mean(background)[0]), 0.5, 2.0);
      const double gain_prev = std::clamp(mean_now / std::max(1.0, cv::mean(previous)[0]), 0.5, 2.0);
      cv::Mat grey_f, diff_bg, prev_f, diff_prev;
      grey.convertTo(grey_f, CV_32F);
      cv::absdiff(grey_f, background * gain_bg, diff_bg);
      previous.convertTo(prev_f, CV_32F, gain_prev);
      cv::absdiff(grey_f, prev_f, diff_prev);
      cv::Mat diff_rg;
      cv::absdiff(rg, background_rg * gain_bg, diff_rg);
      cv::Mat interest =
          (diff_bg > o.background_diff_grey) | (diff_prev > o.frame_diff_grey) | (diff_rg > o.background_diff_chroma);
      for (const cv::Point2d& p : last_tips)
        cv::circle(interest, cv::Point(cvRound((p.x - 1.5) / 4), cvRound((p.y - 1.5) / 4)),
                   std::max(1, cvRound(o.keep_radius_px / 4)), cv::Scalar(255), cv::FILLED);
      cv::Mat dilated;
      cv::dilate(interest, dilated, cv::Mat(), cv::Point(-1, -1), 2);
      ASSERT_EQ(Differing(st.change, diff_bg), 0) << "frame " << f;
      ASSERT_EQ(Differing(st.interest, dilated), 0) << "frame " << f;
      cv::Mat rate(grey.size(), CV_32F, cv::Scalar(o.background_rate));
      rate.setTo(o.background_rate * 0.1, dilated);
      if (o.skin_background_slow > 0.5) {  // where the frame, one pixel a block, is of a finger's colour
        cv::Mat small, skin;
        cv::resize(image, small, grey.size(), 0, 0, cv::INTER_NEAREST);
        SkinMask(small, o, skin);
        rate.setTo(o.background_rate * 0.1, skin);
      }
      cv::Mat delta = grey_f - background;
      background += delta.mul(rate);
      cv::Mat delta_rg = rg - background_rg;
      background_rg += delta_rg.mul(rate);
      previous = grey.clone();
      ++compared;
    }
    last_tips.clear();
    for (const Detection& d : st.detections) last_tips.push_back(d.tip_px);
  }
  EXPECT_EQ(compared, 39);
  EXPECT_GT(o.skin_background_slow, 0.5);  // the default: the reference above has it
  EXPECT_GT(o.chroma_background, 0.5);     // likewise
}

// A finger the detector misses for a while must not be learned into the
// background: a still patch of a finger's colour, too faint against the
// background to be of interest (10.9 grey levels), still differs from it by
// most of that after two seconds; without skin_background_slow it is gone.
TEST(CameraDetector, AStillFingerColouredPatchIsLearnedIntoTheBackgroundSlowly) {
  auto change_after = [](double slow) {
    DetectorOptions o;
    o.skin_background_slow = slow;
    o.chroma_background = 0;  // its colour would make the patch of interest anyway
    CameraDetector det(o, std::nullopt, 4);
    cv::Mat frame(480, 640, CV_8UC3, cv::Scalar(120, 120, 120));
    det.Process(frame);
    frame(cv::Rect(300, 200, 40, 40)).setTo(cv::Scalar(95, 118, 170));  // r 0.44, g 0.31: skin
    float change = 0;
    for (int f = 1; f <= 60; ++f) change = det.Process(frame).change.at<float>(55, 80);
    return change;
  };
  EXPECT_GT(change_after(1), 8.5);
  EXPECT_LT(change_after(0), 2.5);
}

// What correspondence asks a camera whose detector was silent: does the
// image differ from the background there? Not known until the background
// has been learned over change_warmup_frames; then a patch that was in the
// scene all along does not, one that has just appeared does, and only near it.
TEST(CameraDetector, ChangeNearSaysWhereTheFrameDiffersFromTheLearnedBackground) {
  DetectorOptions o;
  o.change_warmup_frames = 10;
  CameraDetector det(o, std::nullopt, 4);
  cv::Mat frame(480, 640, CV_8UC3, cv::Scalar(120, 120, 120));
  frame(cv::Rect(100, 100, 40, 40)).setTo(cv::Scalar(95, 118, 170));  // a skin-coloured post, always there
  det.Process(frame);
  EXPECT_TRUE(std::isinf(det.ChangeNear({120, 120}))) << "no background yet";
  for (int f = 1; f < 10; ++f) det.Process(frame);
  EXPECT_TRUE(std::isinf(det.ChangeNear({120, 120}))) << "still warming up";
  det.Process(frame);
  EXPECT_LT(det.ChangeNear({120, 120}), 1.0);
  EXPECT_LT(det.ChangeNear({400, 300}), 1.0);
  cv::Mat with_finger = frame.clone();
  with_finger(cv::Rect(380, 280, 40, 40)).setTo(cv::Scalar(60, 80, 130));  // a darker skin patch appears
  det.Process(with_finger);
  EXPECT_GT(det.ChangeNear({400, 300}), 20.0);  // grey 93 against 120
  EXPECT_LT(det.ChangeNear({120, 120}), 1.0) << "the post is still the background";
  EXPECT_LT(det.ChangeNear({200, 300}), 1.0) << "only near the new patch";
  EXPECT_TRUE(std::isinf(det.ChangeNear({-50, 300}))) << "outside the image";
}

// A finger as bright as the wall behind it differs from it in colour only:
// with chroma_background its area is of interest and its sides are edges,
// where a skin-coloured post that was there all along gives neither.
TEST(CameraDetector, AFingerAsBrightAsTheWallIsFoundByItsColour) {
  auto run = [](double chroma, cv::Mat* interest, cv::Mat* edges) {
    DetectorOptions o;
    o.chroma_background = chroma;
    CameraDetector det(o, std::nullopt, 4);
    cv::Mat frame(480, 640, CV_8UC3, cv::Scalar(100, 100, 100));       // grey 100
    frame(cv::Rect(120, 160, 40, 160)).setTo(cv::Scalar(85, 86, 140));  // a skin-coloured post, grey 102
    for (int f = 0; f < 30; ++f) det.Process(frame);
    frame(cv::Rect(400, 160, 40, 160)).setTo(cv::Scalar(85, 86, 140));  // a finger of the same colour appears
    const DetectorStages& st = det.Process(frame);
    *interest = st.interest.clone();
    *edges = st.low_edges.clone();
  };
  cv::Mat in_on, edges_on, in_off, edges_off;
  run(1, &in_on, &edges_on);
  run(0, &in_off, &edges_off);
  const cv::Rect finger_low(98, 44, 14, 32), post_low(26, 44, 16, 32);  // low resolution: the finger dilated, about the post
  EXPECT_EQ(cv::countNonZero(in_off(finger_low)), 0) << "2 grey levels: no change, no motion";
  EXPECT_EQ(cv::countNonZero(edges_off), 0);
  EXPECT_EQ(cv::countNonZero(in_on(finger_low)), finger_low.area());
  EXPECT_EQ(cv::countNonZero(in_on(post_low)), 0) << "the post is the background";
  // Both sides, low-resolution columns 100 and 110, are vertical edges over most of the finger's 40 rows.
  EXPECT_GE(cv::countNonZero(edges_on(cv::Rect(99, 40, 3, 40))), 30);
  EXPECT_GE(cv::countNonZero(edges_on(cv::Rect(109, 40, 3, 40))), 30);
  EXPECT_EQ(cv::countNonZero(edges_on(cv::Rect(0, 0, 80, 120))), 0) << "none at the post";
}

}  // namespace
}  // namespace mt::mirror
