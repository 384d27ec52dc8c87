#include "engine/io/calibration_file.h"

#include <opencv2/core/persistence.hpp>

#include <gtest/gtest.h>

#include "engine/io/atomic_file.h"
#include "tests/support/temp_dir.h"

namespace mt {
namespace {

Calibration TwoCameras() {
  Calibration cal;
  cal.display = {500.5, 300.25};
  for (int i = 0; i < 2; ++i) {
    CameraCalibration c;
    c.model.name = "cam" + std::to_string(i);
    c.model.image_size = {640, 480};
    c.model.camera_matrix = cv::Matx33d(530.5 + i, 0, 320.25, 0, 529.75, 240.5, 0, 0, 1);
    c.model.distortion = cv::Vec<double, 5>(-0.07, 0.011, 1e-4, -2e-4, 0.001);
    c.model.cam_from_display_R = LookAtRotation({-50.0 + 600 * i, -40, 30}, {260, 160, 0}, {0, 0, 1});
    c.model.cam_from_display_t = cv::Vec3d(1.5, -2.25, 380.125 + i);
    c.reprojection_rms_px = 0.21;
    if (i == 0) c.tsai = TsaiSection{530.1, -2.5e-7, 1.0001, 320.3, 240.4, 1, 1};
    cal.cameras.push_back(c);
  }
  return cal;
}

TEST(CalibrationFile, RoundTrips) {
  const Calibration cal = TwoCameras();
  const std::string path = (testing::TempDir() / "cal.yaml").string();
  WriteCalibrationFile(path, cal);
  const Calibration r = ReadCalibrationFile(path);
  ASSERT_EQ(r.cameras.size(), 2u);
  EXPECT_EQ(r.display, cal.display);
  for (size_t i = 0; i < 2; ++i) {
    const auto& a = cal.cameras[i].model;
    const auto& b = r.cameras[i].model;
    EXPECT_EQ(b.name, a.name);
    EXPECT_EQ(b.image_size, a.image_size);
    EXPECT_LT(cv::norm(b.camera_matrix - a.camera_matrix), 1e-12);
    EXPECT_LT(cv::norm(b.distortion - a.distortion), 1e-15);
    EXPECT_LT(cv::norm(b.cam_from_display_R - a.cam_from_display_R), 1e-12);
    EXPECT_LT(cv::norm(b.cam_from_display_t - a.cam_from_display_t), 1e-12);
    EXPECT_EQ(r.cameras[i].reprojection_rms_px, cal.cameras[i].reprojection_rms_px);
  }
  ASSERT_TRUE(r.cameras[0].tsai.has_value());
  EXPECT_EQ(*r.cameras[0].tsai, *cal.cameras[0].tsai);
  EXPECT_FALSE(r.cameras[1].tsai.has_value());
}

TEST(CalibrationFile, ReadableByPlainOpenCV) {
  const std::string path = (testing::TempDir() / "cal.yaml").string();
  WriteCalibrationFile(path, TwoCameras());
  cv::FileStorage fs(path, cv::FileStorage::READ);
  ASSERT_TRUE(fs.isOpened());
  EXPECT_EQ(fs["cameras"].size(), 2u);
  cv::Mat K, D, R, t;
  fs["cam1"]["camera_matrix"] >> K;
  fs["cam1"]["distortion_coefficients"] >> D;
  fs["cam1"]["R"] >> R;
  fs["cam1"]["t"] >> t;
  EXPECT_EQ(K.size(), cv::Size(3, 3));
  EXPECT_EQ(D.size(), cv::Size(5, 1));
  EXPECT_EQ(R.size(), cv::Size(3, 3));
  EXPECT_EQ(t.size(), cv::Size(1, 3));
  EXPECT_DOUBLE_EQ(K.at<double>(0, 0), 531.5);
  EXPECT_DOUBLE_EQ(static_cast<double>(fs["display"]["width_mm"]), 500.5);
  EXPECT_EQ(static_cast<int>(fs["cam0"]["image_width"]), 640);
}

TEST(CalibrationFile, BadFilesNameTheField) {
  const auto dir = testing::TempDir();
  std::string good = CalibrationToYaml(TwoCameras());
  auto err = [&](const std::string& text) {
    const std::string p = (dir / "bad.yaml").string();
    WriteFileAtomic(p, text);
    std::string m = testing::InputErrorOf([&] { ReadCalibrationFile(p); });
    return m.substr(m.find("bad.yaml"));
  };
  // R that is not a rotation
  std::string s = good;
  const size_t r = s.find("R: !!opencv-matrix", s.find("cam1:"));
  ASSERT_NE(r, std::string::npos);
  const size_t data = s.find("data: [", r) + 7;
  s.insert(data, "2.0, 0., 0., 0., 1., 0., 0., 0., 1. ]\n   X: [");
  EXPECT_EQ(err(s), "bad.yaml: cam1.R: not a rotation matrix");
  EXPECT_EQ(err("%YAML:1.0\n---\ncameras: [ cam0 ]\n"), "bad.yaml: cam0: missing camera section");
  EXPECT_EQ(err("%YAML:1.0\n---\nfoo: 1\n"), "bad.yaml: cameras: expected a list of camera names");
  EXPECT_EQ(err("this is not yaml: [\n"), "bad.yaml: not a valid OpenCV YAML/XML file");
  std::string nan = good;
  const size_t k = nan.find("data: [", nan.find("camera_matrix")) + 7;
  nan.replace(k, nan.find(',', k) - k, ".nan");
  EXPECT_EQ(err(nan), "bad.yaml: cam0.camera_matrix: non-finite value");
}

}  // namespace
}  // namespace mt
