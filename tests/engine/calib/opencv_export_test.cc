#include "engine/calib/opencv_export.h"

#include <gtest/gtest.h>

#include "tests/support/willson_data.h"

namespace mt::calib {
namespace {

// cv::projectPoints of the exported model follows Tsai's own projection
// everywhere in the image, for mild webcam-like and for strong distortion.
TEST(ToOpenCvModel, ProjectPointsReproducesTsai) {
  TsaiCamera t;
  t.f = 540;
  t.cx_px = 321;
  t.cy_px = 238;
  t.rx_rad = 1.7;
  t.ry_rad = 0.3;
  t.tz_mm = 300;
  for (const double kappa : {1.5e-7, 6e-7}) {
    t.kappa1 = kappa;
    const OpenCvExport e = ToOpenCvModel(t, {640, 480}, "cam0");
    EXPECT_LT(e.max_model_difference_px, kappa < 3e-7 ? 0.01 : 0.2) << kappa;
    EXPECT_DOUBLE_EQ(e.model.camera_matrix(0, 0), 540);
    EXPECT_EQ(e.model.distortion[2], 0);  // Tsai has no tangential term
  }
  // Willson's published camera, in sensor units
  const TsaiCamera w = mt::testing::ReadWillsonCamera("ncc_cpcc.dat");
  const OpenCvExport e = ToOpenCvModel(w, {576, 384}, "willson");
  EXPECT_LT(e.max_model_difference_px, 0.01);
  cv::Point2d tsai_px;
  ASSERT_TRUE(w.Project(cv::Point3d(100, 100, 20), &tsai_px));
  EXPECT_LT(cv::norm(e.model.Project(cv::Point3d(100, 100, 20)) - tsai_px), 0.01);
}

// The way back, for a refined model: Tsai's camera with the same pose and
// the polynomial distortion as one kappa1, close to the camera it came from.
TEST(ToTsaiModel, RecoversTheTsaiCameraOfAnExport) {
  TsaiCamera t;
  t.f = 530;
  t.sx = 1.002;
  t.cx_px = 318;
  t.cy_px = 243;
  t.kappa1 = 2.5e-7;
  t.rx_rad = 1.65;
  t.ry_rad = -0.2;
  t.rz_rad = 0.05;
  t.tx_mm = 12;
  t.ty_mm = -30;
  t.tz_mm = 280;
  const OpenCvExport e = ToOpenCvModel(t, {640, 480}, "cam0");
  const TsaiCamera back = ToTsaiModel(e.model, TsaiCamera{});
  EXPECT_NEAR(back.f, t.f, 1e-9);
  EXPECT_NEAR(back.sx, t.sx, 1e-12);
  EXPECT_NEAR(back.kappa1, t.kappa1, 0.02 * t.kappa1);
  EXPECT_NEAR(back.rx_rad, t.rx_rad, 1e-12);
  EXPECT_NEAR(back.rz_rad, t.rz_rad, 1e-12);
  EXPECT_NEAR(back.tz_mm, t.tz_mm, 1e-12);
  // both project a point in front of the camera to within a few hundredths of a pixel
  const cv::Matx33d Rt = t.R().t();
  for (const cv::Vec3d& pc : {cv::Vec3d(0, 0, 300), cv::Vec3d(150, 100, 300), cv::Vec3d(-160, -110, 280)}) {
    const cv::Vec3d w = Rt * (pc - t.T());
    cv::Point2d a, b;
    ASSERT_TRUE(t.Project(cv::Point3d(w[0], w[1], w[2]), &a));
    ASSERT_TRUE(back.Project(cv::Point3d(w[0], w[1], w[2]), &b));
    EXPECT_LT(cv::norm(a - b), 0.05) << pc;
  }
}

}  // namespace
}  // namespace mt::calib
