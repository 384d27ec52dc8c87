// Skin models on the UCI Skin Segmentation data set (shared/data/
// uci_skin_segmentation): calibrate from 2000 skin pixels, classify all
// 245,057. Printed side by side: the published box plot, a fixed YCrCb range,
// and our histogram model against a background sample.
#include "engine/hand/skin_model.h"

#include <cstdio>
#include <fstream>
#include <random>
#include <set>

#include <gtest/gtest.h>

namespace mt::hand {
namespace {

struct UciPixel {
  cv::Vec3b bgr;
  bool skin;
};

const std::vector<UciPixel>& Uci() {
  static const std::vector<UciPixel> rows = [] {
    std::vector<UciPixel> out;
    std::ifstream in(std::string(MT_SHARED_DATA_DIR) + "/uci_skin_segmentation/Skin_NonSkin.txt");
    int b, g, r, label;
    while (in >> b >> g >> r >> label)
      out.push_back({cv::Vec3b(static_cast<uint8_t>(b), static_cast<uint8_t>(g), static_cast<uint8_t>(r)), label == 1});
    return out;
  }();
  return rows;
}

// n random rows of one class; their row numbers go into `used`.
std::vector<cv::Vec3b> Sample(bool skin, size_t n, uint64_t seed, std::set<int>* used = nullptr) {
  std::vector<int> pool;
  for (size_t i = 0; i < Uci().size(); ++i)
    if (Uci()[i].skin == skin) pool.push_back(static_cast<int>(i));
  std::mt19937_64 rng(seed);
  std::shuffle(pool.begin(), pool.end(), rng);
  pool.resize(std::min(n, pool.size()));
  std::vector<cv::Vec3b> out;
  for (int i : pool) {
    out.push_back(Uci()[static_cast<size_t>(i)].bgr);
    if (used) used->insert(i);
  }
  return out;
}

template <class Model>
double Accuracy(const Model& m, const std::set<int>* skip = nullptr) {
  size_t right = 0, n = 0;
  for (size_t i = 0; i < Uci().size(); ++i) {
    if (skip && skip->count(static_cast<int>(i))) continue;
    right += m.Contains(Uci()[i].bgr) == Uci()[i].skin;
    ++n;
  }
  return static_cast<double>(right) / static_cast<double>(n);
}

TEST(UciSkin, DataSetIsWhatItsProvenanceSays) {
  ASSERT_EQ(Uci().size(), 245057u);
  EXPECT_EQ(std::count_if(Uci().begin(), Uci().end(), [](const UciPixel& p) { return p.skin; }), 50859);
}

TEST(BoxPlot, QuartilesWhiskersAndOutliers) {
  // 1, 1.5, 2..9 and an outlier at 100: Q1 2.5, Q3 7.5, IQR 5, whiskers at -5 and 15.
  BoxPlotRange b = BoxPlot({5, 1, 2, 3, 4, 6, 7, 8, 9, 100, 1.5}, 1.5);
  EXPECT_NEAR(b.q1, 2.5, 1e-12);
  EXPECT_NEAR(b.q3, 7.5, 1e-12);
  EXPECT_NEAR(b.low, -5, 1e-12);
  EXPECT_NEAR(b.high, 15, 1e-12);  // 100 does not widen it
  EXPECT_EQ(b.outliers, 1);
  EXPECT_NEAR(BoxPlot({5, 1, 2, 3, 4, 6, 7, 8, 9, 100, 1.5}, 3.0).high, 22.5, 1e-12);  // the stretch
  EXPECT_THROW(BoxPlot({1, 2, 3}, 1.5), std::invalid_argument);
}

TEST(UciSkin, ThreeModelsSideBySide) {
  // The 2000-pixel sample decides a lot: over 21 random draws the published
  // box plot scores between about 96.3% and 98.7% (two clusters, depending on
  // where g's quartiles fall). We report the median and the spread, and hold
  // every draw of our model to the target.
  const int draws = 21;
  std::vector<double> box, hist, hist_held_out;
  for (int d = 0; d < draws; ++d) {
    std::set<int> used;
    auto skin = Sample(true, 2000, 100 + d, &used);
    box.push_back(Accuracy(CalibrateBoxPlot(skin, 1.5)));
    if (d >= 5) continue;  // the histogram model is slower to score; five draws
    // The background frame: a 320x240 frame's worth of non-skin pixels.
    HistogramSkinModel model(skin, Sample(false, 76800, 200 + d, &used));
    hist.push_back(Accuracy(model));
    // The same on only the rows neither sample used (UCI repeats many colours,
    // so this is not independent either, but it cannot score its own sample).
    hist_held_out.push_back(Accuracy(model, &used));
  }
  const double fixed = Accuracy(FixedYCrCbSkin{});
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  std::printf("UCI skin, 245057 pixels, 2000-pixel skin sample: box plot (stretch 1.5) median %.4f [%.4f..%.4f] | "
              "fixed YCrCb %.4f | histogram + background frame median %.4f [min %.4f; %.4f min on rows outside "
              "both samples]\n",
              median(box), *std::min_element(box.begin(), box.end()), *std::max_element(box.begin(), box.end()),
              fixed, median(hist), *std::min_element(hist.begin(), hist.end()),
              *std::min_element(hist_held_out.begin(), hist_held_out.end()));
  // Published method ~98.2% in the issue's own measurement; the fixed range ~98.8%.
  EXPECT_NEAR(median(box), 0.982, 0.004);
  EXPECT_NEAR(fixed, 0.988, 0.002);
  EXPECT_GE(*std::min_element(hist.begin(), hist.end()), 0.993);
  EXPECT_GE(*std::min_element(hist_held_out.begin(), hist_held_out.end()), 0.993);
}

}  // namespace
}  // namespace mt::hand
