#include "engine/io/clicks_file.h"

#include <gtest/gtest.h>

#include "tests/support/temp_dir.h"

namespace mt {
namespace {

TEST(ClicksFile, RoundTripsEveryOptionalList) {
  Clicks c;
  c.box = "box48";
  CameraClicks a;
  a.image_size = {640, 480};
  a.points = {cv::Point2d(10.25, 20.5), std::nullopt, cv::Point2d(300.125, 400.0625)};
  a.reflections = {std::nullopt, cv::Point2d(1, 2), std::nullopt};
  a.display_corners = {cv::Point2d(5, 470), cv::Point2d(630, 471), std::nullopt, std::nullopt};
  a.sensor = SensorConstants{0.023, 0.023, 576, 576, 258, 204};
  c.cameras["cam0"] = a;
  CameraClicks b;
  b.image_size = {320, 240};
  b.points = {std::nullopt, std::nullopt, cv::Point2d(3, 4)};
  c.cameras["cam1"] = b;
  const std::string path = (testing::TempDir() / "clicks.json").string();
  WriteClicksFile(path, c);
  const Clicks r = ReadClicksFile(path, 3);
  EXPECT_EQ(r.box, "box48");
  ASSERT_EQ(r.cameras.size(), 2u);
  const CameraClicks& ra = r.cameras.at("cam0");
  EXPECT_EQ(ra.image_size, cv::Size(640, 480));
  EXPECT_EQ(ra.points, a.points);
  EXPECT_EQ(ra.reflections, a.reflections);
  EXPECT_EQ(ra.display_corners, a.display_corners);
  ASSERT_TRUE(ra.sensor.has_value());
  EXPECT_EQ(*ra.sensor, *a.sensor);
  EXPECT_EQ(ra.CountPoints(), 2);
  EXPECT_TRUE(r.cameras.at("cam1").reflections.empty());
  EXPECT_FALSE(r.cameras.at("cam1").sensor.has_value());
}

TEST(ClicksFile, BadPointNamesCameraAndIndex) {
  const std::string text = R"({"box": "box48", "cameras": {
    "cam0": {"image_size": [640, 480], "points": [[1, 2], null, null, null]},
    "cam1": {"image_size": [640, 480], "points": [[1, 2], null, null, [3]]}}})";
  EXPECT_EQ(testing::InputErrorOf([&] { ParseClicksJson(text, "clicks.json"); }),
            "clicks.json: cameras.cam1.points[3]: expected [u, v] or null");
}

TEST(ClicksFile, OtherBadInputs) {
  auto err = [](const std::string& text, int n = 0) {
    return testing::InputErrorOf([&] { ParseClicksJson(text, "c.json", n); });
  };
  EXPECT_EQ(err(R"({"cameras": {}})"), "c.json: cameras: no cameras");
  EXPECT_EQ(err(R"({"cameras": {"cam0": {"points": []}}})"), "c.json: cameras.cam0.image_size: missing");
  EXPECT_EQ(err(R"({"cameras": {"cam0": {"image_size": [640, 480], "points": [[1,2]]}}})", 48),
            "c.json: cameras.cam0.points: expected 48 entries, one per box point, got 1");
  EXPECT_EQ(err(R"({"cameras": {"cam0": {"image_size": [640, 480], "points": [[1,2]], "display_corners": [null]}}})"),
            "c.json: cameras.cam0.display_corners: expected 4 entries: BL, BR, TR, TL");
  EXPECT_EQ(err(R"({"cameras": {"cam0": {"image_size": [640, 480], "points": [[1,1e999]]}}})"),
            "c.json: number out of range (non-finite values are not allowed)");
  EXPECT_EQ(err(R"({"cameras": {"cam0": {"image_size": [640, 480], "points": [[1,2]],
       "sensor": {"dx_mm": 0, "dy_mm": 1, "ncx": 1, "nfx": 1, "cx_px": 0, "cy_px": 0}}}})"),
            "c.json: cameras.cam0.sensor.dx_mm: must be positive");
}

}  // namespace
}  // namespace mt
