#include "engine/calib/tsai_model.h"

#include <gtest/gtest.h>

#include "tests/support/willson_data.h"

namespace mt::calib {
namespace {

TEST(WillsonRotation, AnglesRoundTrip) {
  for (const cv::Vec3d& a : {cv::Vec3d(0.52, 0.017, 0.035), cv::Vec3d(-1.2, 0.4, 2.9), cv::Vec3d(0.35, 0.088, 1.536)}) {
    const cv::Matx33d R = WillsonRotation(a[0], a[1], a[2]);
    EXPECT_LT(cv::norm(R.t() * R - cv::Matx33d::eye()), 1e-12);
    double rx, ry, rz;
    WillsonAngles(R, &rx, &ry, &rz);
    EXPECT_NEAR(rx, a[0], 1e-12);
    EXPECT_NEAR(ry, a[1], 1e-12);
    EXPECT_NEAR(rz, a[2], 1e-12);
  }
}

TEST(WillsonRotation, IsRzRyRx) {
  const double rx = 0.3, ry = -0.2, rz = 0.7;
  const cv::Matx33d Rx(1, 0, 0, 0, std::cos(rx), -std::sin(rx), 0, std::sin(rx), std::cos(rx));
  const cv::Matx33d Ry(std::cos(ry), 0, std::sin(ry), 0, 1, 0, -std::sin(ry), 0, std::cos(ry));
  const cv::Matx33d Rz(std::cos(rz), -std::sin(rz), 0, std::sin(rz), std::cos(rz), 0, 0, 0, 1);
  EXPECT_LT(cv::norm(WillsonRotation(rx, ry, rz) - Rz * Ry * Rx), 1e-12);
}

TEST(TsaiCamera, ProjectInvertsUndistort) {
  const TsaiCamera c = mt::testing::ReadWillsonCamera("ncc_cpcc.dat");
  for (const cv::Point3d& w : {cv::Point3d(10, 10, 0), cv::Point3d(190, 190, 40), cv::Point3d(100, 50, 20)}) {
    cv::Point2d px;
    ASSERT_TRUE(c.Project(w, &px));
    const cv::Vec3d pc = c.R() * cv::Vec3d(w.x, w.y, w.z) + c.T();
    const cv::Point2d u = c.Undistort(px);
    EXPECT_NEAR(u.x, c.f * pc[0] / pc[2], 1e-10);
    EXPECT_NEAR(u.y, c.f * pc[1] / pc[2], 1e-10);
  }
}

// Our own forward projection of Willson's published models over his data
// gives the RMS his PROVENANCE reports (0.0895 px and 0.1102 px).
TEST(TsaiCamera, WillsonPublishedModelsReprojectAsPublished) {
  for (const auto& [data, model, rms] : {std::tuple{"ncc_cd.dat", "ncc_cpcc.dat", 0.0895}, std::tuple{"cc_cd.dat", "cc_cpcc.dat", 0.1102}}) {
    const auto pts = mt::testing::ReadWillsonPoints(data);
    const TsaiCamera c = mt::testing::ReadWillsonCamera(model);
    double s2 = 0;
    for (const auto& p : pts) {
      cv::Point2d px;
      ASSERT_TRUE(c.Project(p.world, &px));
      s2 += (px - p.pixel).dot(px - p.pixel);
    }
    EXPECT_NEAR(std::sqrt(s2 / pts.size()), rms, 5e-5) << model;
  }
}

}  // namespace
}  // namespace mt::calib
