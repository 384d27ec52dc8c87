#pragma once
#include <CLI/CLI.hpp>

namespace mt::cli {
// `mirrortrack simulate --out SESSION [--kind mirror|depth] [--frames N] [--seed S] ...`
void AddSimulateCommand(CLI::App& app, int& exit_code);
}  // namespace mt::cli
