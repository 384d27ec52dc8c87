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

}  // namespace
}  // namespace mt::calib
