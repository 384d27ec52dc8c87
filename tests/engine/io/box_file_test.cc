#include "engine/io/box_file.h"

#include <gtest/gtest.h>

#include "tests/support/temp_dir.h"

namespace mt {
namespace {

TEST(BoxFile, DefaultBox48RoundTrips) {
  const CalibrationBox box = DefaultBox48();
  ASSERT_EQ(box.points_in_display.size(), 48u);
  EXPECT_FALSE(box.IsCoplanar());
  const std::string path = (testing::TempDir() / "box48.json").string();
  WriteBoxFile(path, box);
  const CalibrationBox back = ReadBoxFile(path);
  EXPECT_EQ(back.name, "box48");
  ASSERT_EQ(back.points_in_display.size(), 48u);
  for (size_t i = 0; i < 48; ++i) EXPECT_EQ(back.points_in_display[i], box.points_in_display[i]);
  EXPECT_EQ(back.labels, box.labels);
  ASSERT_TRUE(back.display.has_value());
  EXPECT_EQ(*back.display, *box.display);
}

TEST(BoxFile, ShippedAssetIsTheDefaultBox) {
  const CalibrationBox shipped = ReadBoxFile(std::string(MT_SOURCE_DIR) + "/assets/box48.json");
  const CalibrationBox def = DefaultBox48();
  ASSERT_EQ(shipped.points_in_display.size(), def.points_in_display.size());
  for (size_t i = 0; i < def.points_in_display.size(); ++i)
    EXPECT_LT(cv::norm(shipped.points_in_display[i] - def.points_in_display[i]), 1e-9);
}

TEST(BoxFile, DetectsCoplanarTargets) {
  CalibrationBox b;
  for (int i = 0; i < 10; ++i) b.points_in_display.emplace_back(i * 10.0, (i % 3) * 7.0, 0.0);
  EXPECT_TRUE(b.IsCoplanar());
  b.points_in_display.emplace_back(5, 5, 20);
  EXPECT_FALSE(b.IsCoplanar());
}

TEST(BoxFile, BadFilesNameTheField) {
  auto err = [](const std::string& text) {
    return testing::InputErrorOf([&] { ParseBoxJson(text, "box.json"); });
  };
  EXPECT_EQ(err(R"({"points": [[0,0,0],[1,0,0],[0,1,0],[0,0,1],[1,1,"x"]]})"),
            "box.json: points[4]: expected [x, y, z]");
  EXPECT_EQ(err(R"({"name": "b"})"), "box.json: points: missing");
  EXPECT_EQ(err(R"({"points": [[0,0,0]]})"), "box.json: points: at least 5 points are needed");
  EXPECT_EQ(err(R"({"points": [[0,0,0],[1,0,0],[0,1,0],[0,0,1],[1,1,1]], "labels": ["a"]})"),
            "box.json: labels: expected one label per point");
  EXPECT_EQ(err(R"({"points": [[0,0,0],[1,0,0],[0,1,0],[0,0,1],[1,1,1e999]]})"),
            "box.json: number out of range (non-finite values are not allowed)");
  EXPECT_EQ(err("{\"points\": [\n[0,0,0],\n}"), "box.json: line 3: invalid JSON");
  EXPECT_EQ(err(R"({"units": "in", "points": []})"), "box.json: units: expected \"mm\"");
}

}  // namespace
}  // namespace mt
