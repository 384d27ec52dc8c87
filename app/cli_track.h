#pragma once
#include <CLI/CLI.hpp>

namespace mt::cli {
// `mirrortrack track SESSION --out tracks.csv [--detections D.csv] [--calibration CAL.yaml] [--settings S.yaml] [--tuio HOST:PORT]`
// `mirrortrack eval SESSION [--settings S.yaml]`
void AddTrackCommands(CLI::App& app, int& exit_code);
}  // namespace mt::cli
