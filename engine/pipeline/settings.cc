#include "engine/pipeline/settings.h"

#include "engine/io/settings_file.h"

namespace mt::pipeline {

Settings ReadSettings(const std::string& path) {
  cv::FileStorage fs = OpenSettingsFile(path);
  Settings s;
  s.detector = ReadSettingsSection(fs, path, "detector", mirror::DetectorOptionTable());
  s.correspondence = ReadSettingsSection(fs, path, "correspondence", stereo::CorrespondenceOptionTable());
  s.tracker = ReadSettingsSection(fs, path, "tracker", track::TrackerOptionTable());
  s.hand = ReadSettingsSection(fs, path, "hand", hand::HandOptionTable());
  return s;
}

void WriteSettings(const std::string& path, const Settings& s) {
  cv::FileStorage fs = StartSettingsFile();
  WriteSettingsSection(fs, "detector", s.detector, mirror::DetectorOptionTable());
  WriteSettingsSection(fs, "correspondence", s.correspondence, stereo::CorrespondenceOptionTable());
  WriteSettingsSection(fs, "tracker", s.tracker, track::TrackerOptionTable());
  WriteSettingsSection(fs, "hand", s.hand, hand::HandOptionTable());
  FinishSettingsFile(path, fs);
}

}  // namespace mt::pipeline
