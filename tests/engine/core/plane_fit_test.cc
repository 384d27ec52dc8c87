#include "engine/core/plane_fit.h"

#include <gtest/gtest.h>

namespace mt {
namespace {

TEST(FitPlane, FindsTheVerticalFaceAndItsFrame) {
  std::vector<cv::Point3d> pts;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 3; ++j) pts.emplace_back(10.0 * i, 50.0, 15.0 * j);  // the plane y = 50
  const PlaneFit f = FitPlane(pts);
  EXPECT_LT(f.rms_mm, 1e-12);
  EXPECT_NEAR(std::abs(f.plane_from_world(2, 1)), 1.0, 1e-12);  // normal along y
  EXPECT_NEAR(cv::determinant(f.plane_from_world), 1.0, 1e-12);
  EXPECT_NEAR(f.centroid[1], 50.0, 1e-12);
  pts.emplace_back(15, 60, 15);  // one point 10 mm off the plane among 13
  EXPECT_GT(FitPlane(pts).rms_mm, 1.0);
}

}  // namespace
}  // namespace mt
