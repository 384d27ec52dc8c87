#include "app/cli_simulate.h"

#include <filesystem>
#include <memory>

#include "app/cli_common.h"
#include "engine/core/error.h"
#include "engine/sim/session_writer.h"

namespace mt::cli {

namespace {
struct SimulateArgs {
  std::string out;
  std::string kind = "mirror";
  int frames = 90;
  uint64_t seed = 1;
  double fps = 30;
  int cameras = 3;
  int hands = 2;
  int width = 640, height = 480;
  double noise = 2.0;
  bool person = true;
  bool force = false;
};

int RunSimulate(const SimulateArgs& a) {
  namespace fs = std::filesystem;
  if (fs::exists(fs::path(a.out) / "session.json") && !a.force)
    throw InputError(a.out, "", "already holds a session (use --force to overwrite)");
  ProgressBar bar("simulate");
  sim::SimSessionSummary s;
  if (a.kind == "mirror") {
    sim::MirrorSessionOptions o;
    o.frames = a.frames;
    o.fps = a.fps;
    o.seed = a.seed;
    o.rig.cameras = a.cameras;
    o.rig.image_size = {a.width, a.height};
    o.scene.hands = a.hands;
    o.scene.person = a.person;
    o.render.noise_sigma_dn = a.noise;
    s = sim::WriteMirrorSession(a.out, o, [&](int d, int t) { bar.Update(d, t); });
  } else {
    sim::DepthSessionOptions o;
    o.frames = a.frames;
    o.fps = a.fps;
    o.seed = a.seed;
    if (a.width != 640 || a.height != 480) o.hand.image_size = {a.width, a.height};
    s = sim::WriteDepthSession(a.out, o, [&](int d, int t) { bar.Update(d, t); });
  }
  PrintSummary({{"command", "simulate"},
                {"kind", a.kind},
                {"session", s.dir},
                {"frames", s.frames},
                {"cameras", s.cameras},
                {"groundtruth_rows", s.tips},
                {"visible_views", s.visible_views},
                {"render_fps_per_core", s.render_fps},
                {"seconds", s.seconds}});
  return 0;
}
}  // namespace

void AddSimulateCommand(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "simulate",
      "Write a simulated session with ground truth (mirror: 3+ cameras over a glossy display; depth: one depth+colour "
      "camera and a hand)");
  cmd->add_option("--out", args->out, "Session directory to write")->required();
  cmd->add_option("--kind", args->kind, "mirror or depth")->check(CLI::IsMember({"mirror", "depth"}))->capture_default_str();
  cmd->add_option("--frames", args->frames, "Number of frames")->check(CLI::Range(1, 100000))->capture_default_str();
  cmd->add_option("--seed", args->seed, "Seed: the same seed gives the same session")->capture_default_str();
  cmd->add_option("--fps", args->fps, "Frame rate of the session")->check(CLI::Range(1.0, 1000.0))->capture_default_str();
  cmd->add_option("--cameras", args->cameras, "mirror: number of cameras")->check(CLI::Range(2, 12))->capture_default_str();
  cmd->add_option("--hands", args->hands, "mirror: number of hands (0-3)")->check(CLI::Range(0, 3))->capture_default_str();
  cmd->add_option("--width", args->width, "Image width in pixels (depth default 320)")->check(CLI::Range(64, 4096));
  cmd->add_option("--height", args->height, "Image height in pixels (depth default 240)")->check(CLI::Range(48, 4096));
  cmd->add_option("--noise", args->noise, "mirror: sensor noise sigma, 8-bit DN")->check(CLI::Range(0.0, 30.0))->capture_default_str();
  cmd->add_flag("!--no-person", args->person, "mirror: no passer-by in the background");
  cmd->add_flag("--force", args->force, "Overwrite an existing session");
  cmd->callback([args, &exit_code] { exit_code = Guarded([&] { return RunSimulate(*args); }); });
}

}  // namespace mt::cli
