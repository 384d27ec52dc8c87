#pragma once
#include <CLI/CLI.hpp>

namespace mt::cli {
// `mirrortrack gui [SESSION]` (also what `mirrortrack` alone runs) and
// `mirrortrack snapshot --out DIR`.
void AddGuiCommands(CLI::App& app, int& exit_code);
int RunGuiDefault();
}  // namespace mt::cli
