#pragma once
// All of the tool's tunable thresholds in one settings file (see
// engine/io/settings_file.h): the mirror tracker's 2D detector and the depth
// hand tracker, each a section generated from its option table.

#include <string>

#include "engine/hand/hand_tracker.h"
#include "engine/mirror/detector_options.h"

namespace mt::pipeline {

struct Settings {
  mirror::DetectorOptions detector;
  hand::HandOptions hand;
};

Settings ReadSettings(const std::string& path);
void WriteSettings(const std::string& path, const Settings& settings);

}  // namespace mt::pipeline
