// The detector's skin gate (a finger's area must have skin's chromaticity)
// against real skin: the UCI Skin Segmentation set (shared/data/
// uci_skin_segmentation, 50,859 skin and 194,198 non-skin pixels of face
// images). The default ranges come from that set's box plot; here they are
// held to what they do on it, pixel by pixel (the detector applies them to
// an area's mean colour, which is steadier than one pixel).
#include <algorithm>
#include <fstream>
#include <vector>

#include <gtest/gtest.h>

#include "engine/mirror/detector.h"

namespace mt::mirror {
namespace {

TEST(SkinGate, DefaultRangesKeepRealSkinAndRejectMostElse) {
  std::ifstream in(std::string(MT_SHARED_DATA_DIR) + "/uci_skin_segmentation/Skin_NonSkin.txt");
  ASSERT_TRUE(in) << "UCI skin data missing";
  const DetectorOptions o;
  int b, g, r, label;
  long skin = 0, skin_kept = 0, other = 0, other_kept = 0;
  std::vector<cv::Vec3b> pixels;
  std::vector<char> per_pixel;
  while (in >> b >> g >> r >> label) {
    const bool kept = IsSkinColour(cv::Scalar(b, g, r), o);
    if (label == 1) ++skin, skin_kept += kept;
    else ++other, other_kept += kept;
    pixels.emplace_back(b, g, r);
    per_pixel.push_back(IsSkinColour<float>(b, g, r, o));
  }
  // The tip finder's mask of a whole image (SkinMask) says the same of every
  // pixel, with AVX2 (when the CPU has it) and without.
  cv::Mat image(1, static_cast<int>(pixels.size()), CV_8UC3, pixels.data()), mask;
  for (bool extensions : {true, false}) {
    UseCpuExtensions(extensions);
    SkinMask(image, o, mask);
    long differ = 0;
    for (size_t i = 0; i < pixels.size(); ++i)
      differ += (mask.at<uint8_t>(0, static_cast<int>(i)) == 255) != bool(per_pixel[i]);
    EXPECT_EQ(differ, 0) << "extensions " << extensions;
    EXPECT_EQ(cv::countNonZero(mask), static_cast<int>(std::count(per_pixel.begin(), per_pixel.end(), 1)));
  }
  UseCpuExtensions(true);
  ASSERT_EQ(skin, 50859);
  ASSERT_EQ(other, 194198);
  const double skin_rate = static_cast<double>(skin_kept) / skin, other_rate = static_cast<double>(other_kept) / other;
  std::printf("skin kept %.5f, non-skin kept %.4f\n", skin_rate, other_rate);
  EXPECT_GE(skin_rate, 0.999);
  EXPECT_LE(other_rate, 0.02);
}

TEST(SkinGate, BlackGreyAndBlueAreNotSkinAndTheGateCanBeOpened) {
  DetectorOptions o;
  EXPECT_FALSE(IsSkinColour(cv::Scalar(0, 0, 0), o));
  EXPECT_FALSE(IsSkinColour(cv::Scalar(120, 120, 120), o));   // r = g = 1/3
  EXPECT_FALSE(IsSkinColour(cv::Scalar(120, 80, 50), o));     // bluish glass: r 0.20
  EXPECT_TRUE(IsSkinColour(cv::Scalar(110, 140, 200), o));    // skin: r 0.44, g 0.31
  o.min_skin_r = o.min_skin_g = 0;
  o.max_skin_r = o.max_skin_g = 1;
  EXPECT_TRUE(IsSkinColour(cv::Scalar(120, 120, 120), o));
}

}  // namespace
}  // namespace mt::mirror
