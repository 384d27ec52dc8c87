#pragma once
#include <CLI/CLI.hpp>

namespace mt::cli {
// `mirrortrack calibrate --box BOX.json --clicks CLICKS.json --out CAL.yaml`
void AddCalibrateCommand(CLI::App& app, int& exit_code);
}  // namespace mt::cli
