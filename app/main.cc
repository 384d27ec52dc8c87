// mirrortrack: camera-based finger tracking on ordinary displays.
// One executable, subcommands per shared/spec/README.md.

#include <iostream>

#include <CLI/CLI.hpp>
#include <opencv2/core/utils/logger.hpp>

#include "app/cli_calibrate.h"
#include "app/cli_hand.h"
#include "app/cli_track.h"
#include "app/cli_train.h"
#include "app/cli_bench.h"
#include "app/cli_record.h"
#include "app/cli_simulate.h"
#include "engine/core/memory.h"
#ifdef MT_WITH_GUI
#include "app/cli_gui.h"
#endif

int main(int argc, char** argv) {
  mt::KeepFreedMemory();  // before any thread: a frame's buffers are reused, not faulted in again
  // OpenCV's warnings (a backend probing, a camera refusing) would bury the
  // one line our errors promise; its errors still show.
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);
  CLI::App app{"mirrortrack: finger tracking over a glossy display from its mirror reflections, and a depth-camera "
               "hand tracker"};
  app.set_version_flag("--version", "mirrortrack 0.1.0");
  app.require_subcommand(0, 1);
  int exit_code = 0;
  mt::cli::AddCalibrateCommand(app, exit_code);
  mt::cli::AddHandCommand(app, exit_code);
  mt::cli::AddTrackCommands(app, exit_code);
  mt::cli::AddTrainCommand(app, exit_code);
  mt::cli::AddBenchCommand(app, exit_code);
  mt::cli::AddRecordCommand(app, exit_code);
  mt::cli::AddSimulateCommand(app, exit_code);
#ifdef MT_WITH_GUI
  mt::cli::AddGuiCommands(app, exit_code);
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;  // bad command line is bad input
  }
  if (app.get_subcommands().empty()) {
#ifdef MT_WITH_GUI
    return mt::cli::RunGuiDefault();  // `mirrortrack` alone: the tool on the simulated rig
#else
    std::cout << app.help() << std::endl;
    return 0;
#endif
  }
  return exit_code;
}
