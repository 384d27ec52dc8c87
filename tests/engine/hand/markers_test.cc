#include "engine/hand/markers.h"

#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

namespace mt::hand {
namespace {

// Six coloured caps on a skin-coloured hand over a grey background, with
// sensor noise and a darker half (the light falls off).
TEST(MarkerTracker, SixColoursFoundWhereTheyAre) {
  const cv::Scalar colours[kMaxMarkers] = {{40, 40, 200},  {40, 180, 40},  {200, 60, 40},
                                           {40, 200, 220}, {200, 60, 200}, {220, 200, 60}};
  const char* names[kMaxMarkers] = {"red", "green", "blue", "yellow", "magenta", "cyan"};
  cv::Mat img(240, 320, CV_8UC3, cv::Scalar(90, 90, 90));
  cv::ellipse(img, {160, 150}, {110, 70}, 0, 0, 360, cv::Scalar(120, 150, 200), cv::FILLED);  // skin
  std::vector<cv::Point> where;
  for (int i = 0; i < kMaxMarkers; ++i) {
    where.push_back({70 + 36 * i, 120 + (i % 2) * 30});
    cv::circle(img, where.back(), 7, colours[i], cv::FILLED);
  }
  img.colRange(200, 320) *= 0.7;
  cv::Mat noise(img.size(), CV_16SC3);
  cv::randn(noise, 0, 4);
  img.convertTo(img, CV_16SC3);
  img += noise;
  img.convertTo(img, CV_8UC3);

  std::vector<MarkerModel> models;
  std::mt19937 rng(3);
  for (int i = 0; i < kMaxMarkers; ++i) {
    // The sample the user holds up: pixels of the cap (calibration frame, bright side).
    std::vector<cv::Vec3b> sample;
    for (int k = 0; k < 60; ++k) {
      int dx = static_cast<int>(rng() % 9) - 4, dy = static_cast<int>(rng() % 9) - 4;
      sample.push_back(img.at<cv::Vec3b>(where[i] + cv::Point(dx, dy)));
    }
    models.push_back(CalibrateMarker(names[i], sample));
  }
  MarkerTracker tracker(models);
  auto hits = tracker.Find(img);
  ASSERT_EQ(hits.size(), static_cast<size_t>(kMaxMarkers));
  for (int i = 0; i < kMaxMarkers; ++i) {
    ASSERT_TRUE(hits[i].has_value()) << names[i];
    EXPECT_LT(cv::norm(hits[i]->centroid_px - cv::Point2d(where[i])), 1.5) << names[i];
  }
  // Take one cap away: that marker is not seen, the others still are.
  cv::circle(img, where[2], 8, cv::Scalar(120, 150, 200), cv::FILLED);
  hits = tracker.Find(img);
  EXPECT_FALSE(hits[2].has_value());
  EXPECT_TRUE(hits[3].has_value());
  std::vector<MarkerModel> seven(7, models[0]);
  EXPECT_THROW(MarkerTracker{seven}, std::invalid_argument);
}

}  // namespace
}  // namespace mt::hand
