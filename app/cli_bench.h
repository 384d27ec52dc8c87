#pragma once
#include <CLI/CLI.hpp>

namespace mt::cli {
// `mirrortrack bench [--session SESSION] [--frames N]`
void AddBenchCommand(CLI::App& app, int& exit_code);
}  // namespace mt::cli
