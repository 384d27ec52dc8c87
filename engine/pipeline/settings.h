#pragma once
// All of the tool's tunable thresholds in one settings file (see
// engine/io/settings_file.h): the mirror tracker's 2D detector, its
// correspondence and its 3D tracker (touch threshold and hysteresis among
// them), and the depth hand tracker, each a section generated from its
// option table. A section or name left out keeps its default.

#include <string>

#include "engine/hand/hand_tracker.h"
#include "engine/mirror/detector_options.h"
#include "engine/stereo/correspondence.h"
#include "engine/track/tracker.h"

namespace mt::pipeline {

struct Settings {
  mirror::DetectorOptions detector;
  stereo::CorrespondenceOptions correspondence;
  track::TrackerOptions tracker;
  hand::HandOptions hand;
};

Settings ReadSettings(const std::string& path);
void WriteSettings(const std::string& path, const Settings& settings);

}  // namespace mt::pipeline
