#include "engine/calib/tsai.h"

#include <gtest/gtest.h>

#include "tests/support/willson_data.h"

namespace mt::calib {
namespace {

constexpr double kDeg = 180 / CV_PI;

TsaiOptions WillsonOptions() {
  TsaiOptions o;
  o.objective = TsaiObjective::kUndistortedSensor;  // what Willson's nccal_fo / ccal_fo minimise
  o.solver = TsaiSolver::kWillsonMinpack;           // and how: his lmdif stages and tolerances
  return o;
}

// Willson's objective: sum of squared undistorted sensor-plane errors (mm^2).
double WillsonObjective(const std::vector<TsaiPoint>& pts, const TsaiCamera& c) {
  double s = 0;
  for (const auto& p : pts) {
    const cv::Vec3d pc = c.R() * cv::Vec3d(p.world.x, p.world.y, p.world.z) + c.T();
    const cv::Point2d e = cv::Point2d(c.f * pc[0] / pc[2], c.f * pc[1] / pc[2]) - c.Undistort(p.pixel);
    s += e.dot(e);
  }
  return s;
}

// Willson's non-coplanar set (300 points) reproduces his published full
// optimisation (ncc_cpcc.dat). Tolerances are the issue's: f and T 1e-4
// relative, rotation 0.001 deg, kappa1 1e-3 relative, RMS <= 0.090 px.
TEST(CalibrateTsaiNonCoplanar, ReproducesWillsonsPublishedResult) {
  const auto pts = mt::testing::ReadWillsonPoints("ncc_cd.dat");
  ASSERT_EQ(pts.size(), 300u);
  const TsaiCamera pub = mt::testing::ReadWillsonCamera("ncc_cpcc.dat");
  const TsaiResult r = CalibrateTsaiNonCoplanar(pts, mt::testing::WillsonConstants(), WillsonOptions());
  ASSERT_TRUE(r.ok) << r.reason;
  const TsaiCamera& c = r.camera;
  EXPECT_NEAR(c.f, pub.f, 1e-4 * pub.f);
  EXPECT_NEAR(c.tx_mm, pub.tx_mm, 1e-4 * std::abs(pub.tx_mm));
  EXPECT_NEAR(c.ty_mm, pub.ty_mm, 1e-4 * std::abs(pub.ty_mm));
  EXPECT_NEAR(c.tz_mm, pub.tz_mm, 1e-4 * std::abs(pub.tz_mm));
  EXPECT_NEAR(c.rx_rad * kDeg, pub.rx_rad * kDeg, 1e-3);
  EXPECT_NEAR(c.ry_rad * kDeg, pub.ry_rad * kDeg, 1e-3);
  EXPECT_NEAR(c.rz_rad * kDeg, pub.rz_rad * kDeg, 1e-3);
  EXPECT_NEAR(c.kappa1, pub.kappa1, 1e-3 * std::abs(pub.kappa1));
  EXPECT_NEAR(c.cx_px, pub.cx_px, 0.01);
  EXPECT_NEAR(c.cy_px, pub.cy_px, 0.01);
  EXPECT_NEAR(c.sx, pub.sx, 1e-5);
  EXPECT_LE(r.rms_px, 0.090);
  EXPECT_TRUE(r.suspects.empty());
  // the parameter uncertainty is small and finite
  ASSERT_EQ(r.param_names.size(), 11u);
  for (size_t k = 0; k < r.stddev.size(); ++k) EXPECT_TRUE(std::isfinite(r.stddev[k])) << r.param_names[k];
}

// Willson's coplanar set (100 points, 6.6 m away, nearly orthographic): f
// and Tz are weakly determined one from the other, so the check is f/Tz.
TEST(CalibrateTsaiCoplanar, ReproducesWillsonsPublishedResult) {
  const auto pts = mt::testing::ReadWillsonPoints("cc_cd.dat");
  ASSERT_EQ(pts.size(), 100u);
  const TsaiCamera pub = mt::testing::ReadWillsonCamera("cc_cpcc.dat");
  const TsaiResult r = CalibrateTsaiCoplanar(pts, mt::testing::WillsonConstants(), WillsonOptions());
  ASSERT_TRUE(r.ok) << r.reason;
  EXPECT_TRUE(r.coplanar);
  EXPECT_NEAR(r.camera.f / r.camera.tz_mm, pub.f / pub.tz_mm, 1e-3 * pub.f / pub.tz_mm);
  EXPECT_LE(r.rms_px, 0.111);
  EXPECT_NEAR(r.camera.rz_rad * kDeg, pub.rz_rad * kDeg, 0.01);
  EXPECT_DOUBLE_EQ(r.camera.sx, 1.0);  // a plane cannot determine sx
}

// Run to convergence, the same objective goes lower than Willson's published
// point (his lmdif stops at a 1e-5 relative reduction), and the difference
// lies well inside the parameters' standard deviation.
TEST(CalibrateTsaiNonCoplanar, ConvergedSolverBeatsThePublishedObjective) {
  const auto pts = mt::testing::ReadWillsonPoints("ncc_cd.dat");
  const TsaiCamera pub = mt::testing::ReadWillsonCamera("ncc_cpcc.dat");
  TsaiOptions o;
  o.objective = TsaiObjective::kUndistortedSensor;
  const TsaiResult r = CalibrateTsaiNonCoplanar(pts, mt::testing::WillsonConstants(), o);
  ASSERT_TRUE(r.ok);
  EXPECT_LT(WillsonObjective(pts, r.camera), WillsonObjective(pts, pub));
  for (size_t k = 0; k < r.param_names.size(); ++k)
    if (r.param_names[k] == "f") {
      EXPECT_LT(std::abs(r.camera.f - pub.f), r.stddev[k]);
    }
  EXPECT_LE(r.rms_px, 0.090);
}

TEST(CalibrateTsai, PicksTheMethodByGeometry) {
  EXPECT_FALSE(CalibrateTsai(mt::testing::ReadWillsonPoints("ncc_cd.dat"), mt::testing::WillsonConstants(), WillsonOptions()).coplanar);
  EXPECT_TRUE(CalibrateTsai(mt::testing::ReadWillsonPoints("cc_cd.dat"), mt::testing::WillsonConstants(), WillsonOptions()).coplanar);
}

TEST(CalibrateTsai, ExpectedFailuresComeBackWithAReason) {
  auto pts = mt::testing::ReadWillsonPoints("ncc_cd.dat");
  const auto k = mt::testing::WillsonConstants();
  std::vector<TsaiPoint> few(pts.begin(), pts.begin() + 10);
  TsaiResult r = CalibrateTsaiNonCoplanar(few, k, {});
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.reason, "the non-coplanar method needs at least 11 points, got 10");
  r = CalibrateTsaiNonCoplanar(mt::testing::ReadWillsonPoints("cc_cd.dat"), k, {});
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.reason.find("coplanar"), std::string::npos) << r.reason;
  r = CalibrateTsaiCoplanar(std::vector<TsaiPoint>(pts.begin(), pts.begin() + 4), k, {});
  EXPECT_EQ(r.reason, "the coplanar method needs at least 5 points, got 4");
  pts[7].pixel.x = NAN;
  pts[7].label = "point 7";
  r = CalibrateTsaiNonCoplanar(pts, k, {});
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.reason, "non-finite point (point 7)");
}

// One click 10 px off is named, and the robust fit is not pulled by it.
TEST(CalibrateTsai, AWrongClickIsNamedNotAveragedIn) {
  auto pts = mt::testing::ReadWillsonPoints("ncc_cd.dat");
  const TsaiResult clean = CalibrateTsaiNonCoplanar(pts, mt::testing::WillsonConstants(), {});
  ASSERT_TRUE(clean.ok);
  pts[123].pixel += cv::Point2d(8, -6);  // 10 px
  const TsaiResult r = CalibrateTsaiNonCoplanar(pts, mt::testing::WillsonConstants(), {});
  ASSERT_TRUE(r.ok) << r.reason;
  ASSERT_EQ(r.suspects.size(), 1u);
  EXPECT_EQ(r.suspects[0], 123);
  EXPECT_NEAR(cv::norm(r.residuals_px[123]), 10.0, 0.2);
  EXPECT_NEAR(r.camera.f, clean.camera.f, 2e-4 * clean.camera.f);
  EXPECT_NEAR(r.camera.tz_mm, clean.camera.tz_mm, 2e-4 * clean.camera.tz_mm);
}

}  // namespace
}  // namespace mt::calib
