#include "engine/io/settings_file.h"

namespace mt {

cv::FileStorage OpenSettingsFile(const std::string& path) {
  // OpenCV reads YAML only after its "%YAML:1.0" line; a hand-written file
  // (`tracker: { touch_mm: 5 }`) seldom has one, and means the same.
  std::string yaml = ReadTextFile(path);
  if (yaml.rfind("%YAML", 0) != 0) yaml = "%YAML:1.0\n---\n" + yaml;
  cv::FileStorage fs;
  try {
    fs.open(yaml, cv::FileStorage::READ | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
  } catch (const cv::Exception& e) {
    throw InputError(path, "", std::string("not a settings file: ") + e.err);
  }
  if (!fs.isOpened()) throw InputError(path, "", "not a settings file");
  return fs;
}

cv::FileStorage StartSettingsFile() { return cv::FileStorage(".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY); }

void FinishSettingsFile(const std::string& path, cv::FileStorage& fs) { WriteFileAtomic(path, fs.releaseAndGetString()); }

}  // namespace mt
