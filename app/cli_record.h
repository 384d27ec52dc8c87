#pragma once
#include <CLI/CLI.hpp>

namespace mt::cli {
// `mirrortrack record --devices 0 1 2 --out SESSION [--seconds S]`: live
// webcams to a session directory (an extension of shared/spec's commands).
void AddRecordCommand(CLI::App& app, int& exit_code);
}  // namespace mt::cli
