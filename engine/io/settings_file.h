#pragma once
// The settings file: OpenCV FileStorage YAML with one map per options
// struct ("detector", "hand"), each of name: value from that struct's option
// table. Missing names keep their defaults; unknown names, non-numbers and
// out-of-range values throw InputError naming the file and the field.

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "engine/core/error.h"
#include "engine/core/option_table.h"
#include "engine/io/atomic_file.h"

namespace mt {

// Opens a settings file for reading (InputError if it cannot be parsed).
cv::FileStorage OpenSettingsFile(const std::string& path);

template <class Options>
Options ReadSettingsSection(const cv::FileStorage& fs, const std::string& path, const std::string& section,
                            std::span<const OptionInfo<Options>> table, Options out = {}) {
  cv::FileNode node = fs[section];
  if (node.empty()) return out;
  if (!node.isMap()) throw InputError(path, section, "expected a map of settings");
  for (auto it = node.begin(); it != node.end(); ++it) {
    cv::FileNode item = *it;
    const OptionInfo<Options>* info = nullptr;
    for (const auto& i : table)
      if (item.name() == i.name) info = &i;
    const std::string where = section + "." + item.name();
    if (!info) throw InputError(path, where, "unknown setting");
    if (!item.isReal() && !item.isInt()) throw InputError(path, where, "expected a number");
    const double v = item.real();
    if (!std::isfinite(v) || v < info->min || v > info->max)
      throw InputError(path, where, "must lie in [" + cv::format("%g", info->min) + ", " + cv::format("%g", info->max) + "]");
    out.*(info->field) = v;
  }
  try {
    out.Check();
  } catch (const std::invalid_argument& e) {
    throw InputError(path, section, e.what());
  }
  return out;
}

template <class Options>
void WriteSettingsSection(cv::FileStorage& fs, const std::string& section, const Options& o,
                          std::span<const OptionInfo<Options>> table) {
  o.Check();
  fs.startWriteStruct(section, cv::FileNode::MAP);
  for (const auto& info : table) fs << info.name << o.*info.field;
  fs.endWriteStruct();
}

// An in-memory FileStorage for WriteSettingsSection; FinishSettingsFile
// writes it atomically.
cv::FileStorage StartSettingsFile();
void FinishSettingsFile(const std::string& path, cv::FileStorage& fs);

}  // namespace mt
