#pragma once
#include <CLI/CLI.hpp>

namespace mt::cli {
// `mirrortrack train SESSION... --out S.yaml [--settings START.yaml] [--rounds N] [--frames N]`
void AddTrainCommand(CLI::App& app, int& exit_code);
}  // namespace mt::cli
