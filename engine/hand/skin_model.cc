#include "engine/hand/skin_model.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace mt::hand {

Chroma NormalizedRg(const cv::Vec3b& bgr) {
  const int sum = bgr[0] + bgr[1] + bgr[2];
  if (sum == 0) return {};
  return {static_cast<double>(bgr[2]) / sum, static_cast<double>(bgr[1]) / sum, true};
}

cv::Vec3b BoostSaturation(const cv::Vec3b& bgr, double boost) {
  if (boost == 1.0) return bgr;
  cv::Mat3b px(1, 1, bgr), hsv;
  cv::cvtColor(px, hsv, cv::COLOR_BGR2HSV);
  cv::Vec3b& h = hsv(0, 0);
  h[1] = cv::saturate_cast<uint8_t>(h[1] * boost);
  cv::cvtColor(hsv, px, cv::COLOR_HSV2BGR);
  return px(0, 0);
}

namespace {

double Quantile(const std::vector<double>& sorted, double q) {
  // Linear interpolation between order statistics (type 7).
  double pos = q * static_cast<double>(sorted.size() - 1);
  size_t i = static_cast<size_t>(pos);
  double frac = pos - static_cast<double>(i);
  return i + 1 < sorted.size() ? sorted[i] * (1 - frac) + sorted[i + 1] * frac : sorted[i];
}

template <class Model>
cv::Mat ClassifyWith(const Model& m, const cv::Mat& bgr) {
  CV_Assert(bgr.type() == CV_8UC3);
  cv::Mat out(bgr.size(), CV_8U);
  for (int y = 0; y < bgr.rows; ++y) {
    const cv::Vec3b* p = bgr.ptr<cv::Vec3b>(y);
    uint8_t* o = out.ptr<uint8_t>(y);
    for (int x = 0; x < bgr.cols; ++x) o[x] = m.Contains(p[x]) ? 255 : 0;
  }
  return out;
}

}  // namespace

BoxPlotRange BoxPlot(std::vector<double> v, double stretch) {
  if (v.size() < 4) throw std::invalid_argument("box plot: need at least 4 samples");
  std::sort(v.begin(), v.end());
  BoxPlotRange b;
  b.q1 = Quantile(v, 0.25);
  b.q3 = Quantile(v, 0.75);
  const double iqr = b.q3 - b.q1;
  b.low = b.q1 - stretch * iqr;
  b.high = b.q3 + stretch * iqr;
  for (double x : v) b.outliers += x < b.low || x > b.high;
  return b;
}

BoxPlotSkinModel CalibrateBoxPlot(const std::vector<cv::Vec3b>& samples, double stretch, double boost) {
  std::vector<double> r, g;
  for (const auto& s : samples) {
    Chroma c = NormalizedRg(BoostSaturation(s, boost));
    if (!c.valid) continue;
    r.push_back(c.r);
    g.push_back(c.g);
  }
  BoxPlotSkinModel m;
  m.r = BoxPlot(r, stretch);
  m.g = BoxPlot(g, stretch);
  m.saturation_boost = boost;
  return m;
}

bool BoxPlotSkinModel::Contains(const cv::Vec3b& bgr) const {
  Chroma c = NormalizedRg(BoostSaturation(bgr, saturation_boost));
  return c.valid && c.r >= r.low && c.r <= r.high && c.g >= g.low && c.g <= g.high;
}

cv::Mat BoxPlotSkinModel::Classify(const cv::Mat& bgr) const {
  if (saturation_boost == 1.0) return ClassifyWith(*this, bgr);
  cv::Mat hsv, boosted;
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
  std::vector<cv::Mat> ch;
  cv::split(hsv, ch);
  ch[1].convertTo(ch[1], CV_8U, saturation_boost);
  cv::merge(ch, hsv);
  cv::cvtColor(hsv, boosted, cv::COLOR_HSV2BGR);
  BoxPlotSkinModel plain = *this;
  plain.saturation_boost = 1.0;
  return ClassifyWith(plain, boosted);
}

bool FixedYCrCbSkin::Contains(const cv::Vec3b& bgr) const {
  // ITU-R BT.601 as in OpenCV's COLOR_BGR2YCrCb for 8-bit images.
  const double b = bgr[0], g = bgr[1], r = bgr[2];
  const double y = 0.299 * r + 0.587 * g + 0.114 * b;
  const double cr = (r - y) * 0.713 + 128, cb = (b - y) * 0.564 + 128;
  return cr >= cr_min && cr <= cr_max && cb >= cb_min && cb <= cb_max;
}

cv::Mat FixedYCrCbSkin::Classify(const cv::Mat& bgr) const {
  cv::Mat ycrcb, out;
  cv::cvtColor(bgr, ycrcb, cv::COLOR_BGR2YCrCb);
  cv::inRange(ycrcb, cv::Scalar(0, cr_min, cb_min), cv::Scalar(255, cr_max, cb_max), out);
  return out;
}

int HistogramSkinModel::Bin(const cv::Vec3b& bgr) const {
  const int n = options_.chroma_bins, nb = options_.brightness_bins;
  const int sum = bgr[0] + bgr[1] + bgr[2];
  if (sum == 0) return -1;
  int ri = std::min(n - 1, bgr[2] * n / sum);
  int gi = std::min(n - 1, bgr[1] * n / sum);
  int bi = std::min(nb - 1, sum * nb / 766);
  return (bi * n + gi) * n + ri;
}

HistogramSkinModel::HistogramSkinModel(const std::vector<cv::Vec3b>& skin, const std::vector<cv::Vec3b>& background,
                                       const HistogramSkinOptions& options)
    : options_(options) {
  if (skin.empty() || background.empty()) throw std::invalid_argument("histogram skin model: empty sample");
  const int n = options_.chroma_bins, nb = options_.brightness_bins;
  const int sizes[3] = {nb, n, n};
  cv::Mat hs(3, sizes, CV_32F, cv::Scalar(0)), hb(3, sizes, CV_32F, cv::Scalar(0));
  for (const auto& p : skin)
    if (int b = Bin(p); b >= 0) hs.ptr<float>()[b] += 1.f;
  for (const auto& p : background)
    if (int b = Bin(p); b >= 0) hb.ptr<float>()[b] += 1.f;
  // Smooth each brightness slice in chromaticity (a 2000-pixel sample leaves
  // most bins empty), and across brightness with a [1 2 1] kernel.
  auto smooth = [&](cv::Mat& h, double total) {
    for (int i = 0; i < nb; ++i) {
      cv::Mat slice(n, n, CV_32F, h.ptr<float>() + static_cast<size_t>(i) * n * n);
      if (options_.smooth_bins > 0) cv::GaussianBlur(slice, slice, cv::Size(0, 0), options_.smooth_bins);
    }
    cv::Mat copy = h.clone();
    for (int i = 0; i < nb; ++i) {
      float* dst = h.ptr<float>() + static_cast<size_t>(i) * n * n;
      const float* mid = copy.ptr<float>() + static_cast<size_t>(i) * n * n;
      const float* lo = copy.ptr<float>() + static_cast<size_t>(std::max(0, i - 1)) * n * n;
      const float* hi = copy.ptr<float>() + static_cast<size_t>(std::min(nb - 1, i + 1)) * n * n;
      for (int k = 0; k < n * n; ++k) dst[k] = static_cast<float>((lo[k] + 2 * mid[k] + hi[k]) / (4 * total));
    }
  };
  smooth(hs, static_cast<double>(skin.size()));
  smooth(hb, static_cast<double>(background.size()));
  probability_.resize(static_cast<size_t>(nb) * n * n);
  const double ps = options_.prior_skin;
  const float* s = hs.ptr<float>();
  const float* b = hb.ptr<float>();
  for (size_t k = 0; k < probability_.size(); ++k) {
    double num = ps * s[k], den = ps * s[k] + (1 - ps) * b[k];
    probability_[k] = den > 1e-12 ? static_cast<float>(num / den) : 0.f;
  }
}

double HistogramSkinModel::SkinProbability(const cv::Vec3b& bgr) const {
  int b = Bin(bgr);
  return b < 0 ? 0.0 : probability_[static_cast<size_t>(b)];
}

cv::Mat HistogramSkinModel::Classify(const cv::Mat& bgr) const { return ClassifyWith(*this, bgr); }

}  // namespace mt::hand
