#include "app/cli_gui.h"

#include <filesystem>
#include <iostream>
#include <memory>

#include "app/cli_common.h"
#include "app/gui/gui_main.h"
#include "engine/io/atomic_file.h"

namespace mt::cli {

namespace {
int RunSnapshot(const std::string& out, int width, int height) {
  std::filesystem::create_directories(out);
  const auto views = gui::RenderSnapshots(width, height);
  nlohmann::json files = nlohmann::json::array();
  for (const auto& v : views) {
    const std::string path = (std::filesystem::path(out) / (v.name + ".png")).string();
    WriteImageAtomic(path, v.image);
    files.push_back(path);
  }
  PrintSummary({{"command", "snapshot"}, {"views", views.size()}, {"width", width}, {"height", height}, {"files", files}});
  return 0;
}
}  // namespace

int RunGuiDefault() {
  return Guarded([] { return gui::RunGui(""); });
}

void AddGuiCommands(CLI::App& app, int& exit_code) {
  struct GuiArgs {
    std::string session;
    double seconds = 0;
    std::vector<int> devices;
  };
  auto g = std::make_shared<GuiArgs>();
  CLI::App* gui = app.add_subcommand("gui", "The interactive tool; with no SESSION it runs the built-in simulated rig");
  gui->add_option("SESSION", g->session, "Session directory to open")->check(CLI::ExistingDirectory);
  gui->add_option("--seconds", g->seconds, "Close after this many seconds (0 = run until closed)");
  gui->add_option("--devices", g->devices, "Live webcams /dev/videoN instead of a session (record from the status bar)");
  gui->callback([g, &exit_code] { exit_code = Guarded([&] { return gui::RunGui(g->session, g->seconds, g->devices); }); });

  struct SnapArgs {
    std::string out;
    int width = 1280, height = 800;
  };
  auto s = std::make_shared<SnapArgs>();
  CLI::App* snap = app.add_subcommand("snapshot", "Render the GUI's views offscreen (OSMesa) to PNG files");
  snap->add_option("--out", s->out, "Directory for the PNG files")->required();
  snap->add_option("--width", s->width, "Image width")->check(CLI::Range(320, 4096))->capture_default_str();
  snap->add_option("--height", s->height, "Image height")->check(CLI::Range(240, 4096))->capture_default_str();
  snap->callback([s, &exit_code] { exit_code = Guarded([&] { return RunSnapshot(s->out, s->width, s->height); }); });
}

}  // namespace mt::cli
