#pragma once
// Skin (and marker) colour models for the depth hand tracker.
//
// - BoxPlotSkinModel: the published method. Normalised chromaticity
//   r = R/(R+G+B), g = G/(R+G+B); from a sample the user holds up, each of r
//   and g gets the range of a box plot: quartiles, IQR, whiskers at the most
//   extreme samples within [Q1 - stretch IQR, Q3 + stretch IQR] (Tukey),
//   outliers dropped. Optionally the HSV saturation is boosted first.
// - FixedYCrCbSkin: the classic fixed range Cr 133..173, Cb 77..127 (Chai &
//   Ngan 1999), the baseline that needs no calibration.
// - HistogramSkinModel: ours, no more user effort: a smoothed histogram of
//   the same skin sample over (r, g, brightness), against a histogram of a
//   background frame taken without the hand; skin where the likelihood ratio
//   wins.

#include <array>
#include <vector>

#include <opencv2/core.hpp>

namespace mt::hand {

struct Chroma {
  double r = 0, g = 0;
  bool valid = false;  // R+G+B > 0
};
Chroma NormalizedRg(const cv::Vec3b& bgr);
// Scales the HSV saturation by `boost` (1 = unchanged).
cv::Vec3b BoostSaturation(const cv::Vec3b& bgr, double boost);

struct BoxPlotRange {
  double q1 = 0, q3 = 0, low = 0, high = 0;  // quartiles and whiskers (the range kept)
  int outliers = 0;                          // samples outside [low, high]
};

struct BoxPlotSkinModel {
  BoxPlotRange r, g;
  double saturation_boost = 1.0;
  bool Contains(const cv::Vec3b& bgr) const;
  cv::Mat Classify(const cv::Mat& bgr) const;  // CV_8U 0/255
};

// Throws std::invalid_argument with fewer than 4 valid samples.
BoxPlotRange BoxPlot(std::vector<double> values, double stretch);
BoxPlotSkinModel CalibrateBoxPlot(const std::vector<cv::Vec3b>& samples_bgr, double stretch = 1.5,
                                  double saturation_boost = 1.0);

struct FixedYCrCbSkin {
  int cr_min = 133, cr_max = 173, cb_min = 77, cb_max = 127;
  bool Contains(const cv::Vec3b& bgr) const;
  cv::Mat Classify(const cv::Mat& bgr) const;
};

struct HistogramSkinOptions {
  int chroma_bins = 64;       // per axis of r and g (0..1)
  int brightness_bins = 8;    // of (R+G+B)/3: dark pixels have unreliable chromaticity
  double smooth_bins = 0.5;   // Gaussian sigma, in bins, of both histograms
  double prior_skin = 0.3;    // weight of skin against background: a hand covers less of a frame than the rest
};

class HistogramSkinModel {
 public:
  HistogramSkinModel(const std::vector<cv::Vec3b>& skin_bgr, const std::vector<cv::Vec3b>& background_bgr,
                     const HistogramSkinOptions& options = {});
  double SkinProbability(const cv::Vec3b& bgr) const;
  bool Contains(const cv::Vec3b& bgr) const { return SkinProbability(bgr) > 0.5; }
  cv::Mat Classify(const cv::Mat& bgr) const;

 private:
  int Bin(const cv::Vec3b& bgr) const;
  HistogramSkinOptions options_;
  std::vector<float> probability_;  // per bin
};

}  // namespace mt::hand
