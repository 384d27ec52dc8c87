#include "engine/pipeline/settings.h"

#include "engine/io/settings_file.h"

namespace mt::pipeline {

Settings ReadSettings(const std::string& path) {
  cv::FileStorage fs = OpenSettingsFile(path);
  Settings s;
  s.detector = ReadSettingsSection(fs, path, "detector", mirror::DetectorOptionTable());
  s.hand = ReadSettingsSection(fs, path, "hand", hand::HandOptionTable());
  return s;
}

void WriteSettings(const std::string& path, const Settings& s) {
  cv::FileStorage fs = StartSettingsFile();
  WriteSettingsSection(fs, "detector", s.detector, mirror::DetectorOptionTable());
  WriteSettingsSection(fs, "hand", s.hand, hand::HandOptionTable());
  FinishSettingsFile(path, fs);
}

}  // namespace mt::pipeline
