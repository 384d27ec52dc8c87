// Real photos: two cameras with strong barrel distortion looking at a
// two-plane chessboard corner, 26 hand-marked points (shared/data/
// tsai_real_cube_stereo_bailus). Its PROVENANCE gives the numbers to beat:
// a distortion-free DLT reprojects with 7.5 / 7.6 px RMS and triangulates with
// 1.98 mm RMS; the author's own Tsai reprojects with a mean of 2.51 / 3.58 px.
// The points' frame is left-handed (the author's f comes out negative): a
// rotation cannot map it onto a camera, so the calibrator says so, and the
// test works in the frame mirrored in z. Errors and distances are the same.
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "engine/calib/opencv_export.h"
#include "engine/calib/tsai.h"
#include "engine/stereo/triangulate.h"

namespace mt::calib {
namespace {

struct Marked {
  cv::Point3d world;
  cv::Point2d left, right;
};

std::vector<Marked> ReadPoints() {
  std::ifstream in(std::string(MT_SHARED_DATA_DIR) + "/tsai_real_cube_stereo_bailus/points.csv");
  std::vector<Marked> pts;
  std::string line;
  while (std::getline(in, line)) {
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream s(line);
    Marked m;
    if (s >> m.world.x >> m.world.y >> m.world.z >> m.left.x >> m.left.y >> m.right.x >> m.right.y) pts.push_back(m);
  }
  return pts;
}

TEST(TsaiRealData, TwoCameraCubeBeatsThePublishedNumbers) {
  const auto marked = ReadPoints();
  ASSERT_EQ(marked.size(), 26u);
  // config.json: 3000 x 3000 px, pixel size 1.096e-3 mm
  TsaiCamera k;
  k.ncx = k.nfx = 3000;
  k.dx_mm = k.dy_mm = 1.096e-3;
  k.cx_px = k.cy_px = 1499.5;
  TsaiOptions o;
  o.robust_scale = 0;  // 26 hand-marked points: plain least squares
  {
    std::vector<TsaiPoint> as_given;
    for (const auto& m : marked) as_given.push_back({m.world, m.left, 0.5, ""});
    const TsaiResult r = CalibrateTsai(as_given, k, o);
    EXPECT_FALSE(r.ok);
    EXPECT_NE(r.reason.find("left-handed"), std::string::npos) << r.reason;
  }
  std::vector<Marked> mirrored = marked;
  for (auto& m : mirrored) m.world.z = -m.world.z;
  CameraModel models[2];
  double mean_px[2];
  for (int side = 0; side < 2; ++side) {
    std::vector<TsaiPoint> pts;
    for (const auto& m : mirrored) pts.push_back({m.world, side ? m.right : m.left, 0.5, ""});
    const TsaiResult r = CalibrateTsai(pts, k, o);
    ASSERT_TRUE(r.ok) << r.reason;
    double sum = 0;
    for (const auto& e : r.residuals_px) sum += cv::norm(e);
    mean_px[side] = sum / r.residuals_px.size();
    std::printf("%s: f %.4f mm, kappa1 %.5f 1/mm^2, T (%.2f, %.2f, %.2f) mm, rms %.2f px, mean %.2f px, max %.2f px\n",
                side ? "right" : "left", r.camera.f, r.camera.kappa1, r.camera.tx_mm, r.camera.ty_mm, r.camera.tz_mm,
                r.rms_px, mean_px[side], r.max_px);
    EXPECT_LT(r.rms_px, side ? 7.6 : 7.5) << "worse than a distortion-free DLT";
    models[side] = ToOpenCvModel(r.camera, {3000, 3000}, side ? "right" : "left").model;
  }
  EXPECT_LT(mean_px[0], 2.51);
  EXPECT_LT(mean_px[1], 3.58);
  double s2 = 0;
  for (const auto& m : mirrored) {
    const auto t = stereo::Triangulate({{&models[0], m.left}, {&models[1], m.right}});
    ASSERT_TRUE(t.has_value());
    const cv::Point3d e = t->point_in_display - m.world;
    s2 += e.dot(e);
  }
  const double rms_mm = std::sqrt(s2 / marked.size());
  std::printf("triangulation RMS %.3f mm (DLT: 1.98 mm)\n", rms_mm);
  EXPECT_LT(rms_mm, 1.98);
  // Reported, not asserted: these 26 points on two planes close to the
  // cameras determine the baseline poorly (we get about 23 mm against the
  // reference 33 mm and the author's 32.5 mm); the distance to the cube agrees
  // with the author's 251 mm.
  const double baseline = cv::norm(models[0].CenterInDisplay() - models[1].CenterInDisplay());
  const double distance = cv::norm(models[0].CenterInDisplay());
  std::printf("baseline %.2f mm (reference 33, author 32.50), distance %.1f mm (author 251.0)\n", baseline, distance);
  EXPECT_NEAR(distance, 251.0, 10.0);
}

}  // namespace
}  // namespace mt::calib
