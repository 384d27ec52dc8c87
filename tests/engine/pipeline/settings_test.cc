#include "engine/pipeline/settings.h"

#include <set>
#include <span>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/temp_dir.h"

namespace mt::pipeline {
namespace {

TEST(Settings, RoundTripEverySection) {
  auto dir = testing::TempDir();
  Settings s;
  s.detector.canny_high_grey = 33;
  s.detector.max_hover_mm = 25;
  s.correspondence.cell_mm = 45;
  s.tracker.touch_mm = 5.5;
  s.tracker.confirm_frames = 3;
  s.hand.depth_band_mm = 140;
  s.hand.use_skin = 0;
  WriteSettings((dir / "s.yaml").string(), s);
  Settings back = ReadSettings((dir / "s.yaml").string());
  for (const auto& info : mirror::DetectorOptionTable())
    EXPECT_EQ(back.detector.*info.field, s.detector.*info.field) << info.name;
  for (const auto& info : stereo::CorrespondenceOptionTable())
    EXPECT_EQ(back.correspondence.*info.field, s.correspondence.*info.field) << info.name;
  for (const auto& info : track::TrackerOptionTable()) EXPECT_EQ(back.tracker.*info.field, s.tracker.*info.field) << info.name;
  for (const auto& info : hand::HandOptionTable()) EXPECT_EQ(back.hand.*info.field, s.hand.*info.field) << info.name;
  EXPECT_EQ(back.tracker.touch_mm, 5.5);
}

// Every double of each options struct is in its table once, within range
// (the structs hold only doubles), so the settings file and the sliders
// cover every threshold.
template <class Options>
void ExpectTableCoversEveryField(std::span<const OptionInfo<Options>> table) {
  Options defaults;
  EXPECT_NO_THROW(defaults.Check());
  std::set<std::string> names;
  for (const auto& info : table) {
    EXPECT_TRUE(names.insert(info.name).second) << info.name;
    EXPECT_GE(defaults.*info.field, info.min) << info.name;
    EXPECT_LE(defaults.*info.field, info.max) << info.name;
  }
  EXPECT_EQ(names.size() * sizeof(double), sizeof(Options));
}

TEST(Settings, TrackerAndCorrespondenceTablesCoverEveryField) {
  ExpectTableCoversEveryField(track::TrackerOptionTable());
  ExpectTableCoversEveryField(stereo::CorrespondenceOptionTable());
}

TEST(Settings, MissingSectionsAndNamesKeepDefaults) {
  auto dir = testing::TempDir();
  testing::WriteText(dir / "s.yaml", "%YAML:1.0\n---\nhand:\n   tip_angle_deg: 75\n");
  Settings s = ReadSettings((dir / "s.yaml").string());
  EXPECT_EQ(s.hand.tip_angle_deg, 75);
  EXPECT_EQ(s.hand.depth_band_mm, hand::HandOptions{}.depth_band_mm);
  EXPECT_EQ(s.detector.canny_low_grey, mirror::DetectorOptions{}.canny_low_grey);
}

// A file written by hand, without OpenCV's "%YAML:1.0" line (as the README
// shows it), reads the same.
TEST(Settings, AFileWithoutTheYamlDirectiveReads) {
  auto dir = testing::TempDir();
  testing::WriteText(dir / "plain.yaml", "tracker: { touch_mm: 5, hysteresis_mm: 2 }\nhand:\n  tip_angle_deg: 75\n");
  const Settings s = ReadSettings((dir / "plain.yaml").string());
  EXPECT_EQ(s.tracker.touch_mm, 5);
  EXPECT_EQ(s.tracker.hysteresis_mm, 2);
  EXPECT_EQ(s.hand.tip_angle_deg, 75);
  testing::WriteText(dir / "empty.yaml", "\n");
  EXPECT_EQ(ReadSettings((dir / "empty.yaml").string()).tracker.touch_mm, track::TrackerOptions{}.touch_mm);
}

TEST(Settings, BadFilesNameFileAndField) {
  auto dir = testing::TempDir();
  auto error_of = [&](const std::string& name, const std::string& text) {
    testing::WriteText(dir / name, text);
    return testing::InputErrorOf([&] { ReadSettings((dir / name).string()); });
  };
  const std::string d = dir.string() + "/";
  EXPECT_EQ(error_of("range.yaml", "%YAML:1.0\n---\ndetector:\n   pair_dx_px: 500\n"),
            d + "range.yaml: detector.pair_dx_px: must lie in [0, 80]");
  EXPECT_EQ(error_of("unknown.yaml", "%YAML:1.0\n---\nhand:\n   tip_angel_deg: 5\n"),
            d + "unknown.yaml: hand.tip_angel_deg: unknown setting");
  EXPECT_EQ(error_of("text.yaml", "%YAML:1.0\n---\nhand:\n   use_skin: yes\n"),
            d + "text.yaml: hand.use_skin: expected a number");
  EXPECT_EQ(error_of("touch.yaml", "%YAML:1.0\n---\ntracker:\n   touch_mm: -1\n"),
            d + "touch.yaml: tracker.touch_mm: must lie in [0, 50]");
  EXPECT_EQ(error_of("report.yaml", "%YAML:1.0\n---\ntracker:\n   max_missed_frames: 2\n"),
            d + "report.yaml: tracker: report_missed_frames: must not exceed max_missed_frames");
  EXPECT_EQ(error_of("order.yaml", "%YAML:1.0\n---\ndetector:\n   canny_low_grey: 50\n   canny_high_grey: 20\n"),
            d + "order.yaml: detector: canny_low_grey: must not exceed canny_high_grey");
  EXPECT_NE(error_of("garbage.yaml", "{{{ not yaml").find("garbage.yaml"), std::string::npos);
}

}  // namespace
}  // namespace mt::pipeline
