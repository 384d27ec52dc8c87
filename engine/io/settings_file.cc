#include "engine/io/settings_file.h"

namespace mt {

cv::FileStorage OpenSettingsFile(const std::string& path) {
  cv::FileStorage fs;
  try {
    fs.open(path, cv::FileStorage::READ);
  } catch (const cv::Exception& e) {
    throw InputError(path, "", std::string("not a settings file: ") + e.err);
  }
  if (!fs.isOpened()) throw InputError(path, "", "cannot open");
  return fs;
}

cv::FileStorage StartSettingsFile() { return cv::FileStorage(".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY); }

void FinishSettingsFile(const std::string& path, cv::FileStorage& fs) { WriteFileAtomic(path, fs.releaseAndGetString()); }

}  // namespace mt
