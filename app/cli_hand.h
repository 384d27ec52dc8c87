#pragma once
#include <CLI/CLI.hpp>

namespace mt::cli {
// `mirrortrack hand SESSION --out fingertips.csv [--settings S.yaml]`
void AddHandCommand(CLI::App& app, int& exit_code);
}  // namespace mt::cli
