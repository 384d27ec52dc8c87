#include "engine/mirror/detector_options.h"

#include <set>

#include <gtest/gtest.h>

#include "tests/support/temp_dir.h"

namespace mt::mirror {
namespace {

TEST(DetectorOptions, TableCoversEveryFieldOnceWithDefaultsInRange) {
  DetectorOptions defaults;
  EXPECT_NO_THROW(defaults.Check());
  std::set<std::string> names;
  for (const auto& info : DetectorOptionTable()) {
    EXPECT_TRUE(names.insert(info.name).second) << info.name;
    EXPECT_GE(defaults.*info.field, info.min) << info.name;
    EXPECT_LE(defaults.*info.field, info.max) << info.name;
  }
  // Every double in the struct is in the table (the struct holds only them).
  EXPECT_EQ(names.size() * sizeof(double), sizeof(DetectorOptions));
}

TEST(DetectorOptions, CheckNamesTheFieldOutOfRange) {
  DetectorOptions o;
  o.pair_angle_deg = 90;
  try {
    o.Check();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("pair_angle_deg"), std::string::npos);
  }
}

TEST(DetectorSettings, RoundTripAndBadFiles) {
  auto dir = testing::TempDir();
  DetectorOptions o;
  o.canny_high_grey = 33;
  o.max_hover_mm = 25;
  WriteDetectorSettings((dir / "s.yaml").string(), o);
  DetectorOptions back = ReadDetectorSettings((dir / "s.yaml").string());
  for (const auto& info : DetectorOptionTable()) EXPECT_EQ(back.*info.field, o.*info.field) << info.name;

  testing::WriteText(dir / "bad.yaml", "%YAML:1.0\n---\ndetector:\n   pair_dx_px: 500\n");
  EXPECT_EQ(testing::InputErrorOf([&] { ReadDetectorSettings((dir / "bad.yaml").string()); }),
            (dir / "bad.yaml").string() + ": detector.pair_dx_px: must lie in [0, 80]");
  testing::WriteText(dir / "unknown.yaml", "%YAML:1.0\n---\ndetector:\n   cany_low: 5\n");
  EXPECT_EQ(testing::InputErrorOf([&] { ReadDetectorSettings((dir / "unknown.yaml").string()); }),
            (dir / "unknown.yaml").string() + ": detector.cany_low: unknown setting");
}

}  // namespace
}  // namespace mt::mirror
