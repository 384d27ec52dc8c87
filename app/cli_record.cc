#include "app/cli_record.h"

#include <chrono>
#include <csignal>
#include <filesystem>
#include <memory>

#include "app/cli_common.h"
#include "engine/core/error.h"
#include "engine/io/recorder.h"
#include "engine/io/source.h"

namespace mt::cli {

namespace {

volatile std::sig_atomic_t g_stop = 0;
void OnSignal(int) { g_stop = 1; }

struct RecordArgs {
  std::vector<int> devices;
  std::string out;
  double seconds = 10;
  int width = 640, height = 480;
  double fps = 30;
  double exposure = -1;
  bool force = false;
};

int RunRecord(const RecordArgs& a) {
  namespace fs = std::filesystem;
  if (fs::exists(fs::path(a.out) / "session.json") && !a.force)
    throw InputError(a.out, "", "already holds a session (use --force to overwrite)");
  std::vector<LiveCameraOptions> cams;
  for (int d : a.devices) cams.push_back({d, a.width, a.height, a.fps, a.exposure});
  LiveCameraSource src(cams);  // InputError naming /dev/videoN when a camera does not open
  SessionRecorder rec(a.out, src.CameraNames(), a.fps);
  std::signal(SIGINT, OnSignal);  // Ctrl-C ends the recording cleanly
  ProgressBar bar("record");
  const int total = static_cast<int>(a.seconds * a.fps);
  std::vector<int> missing(cams.size(), 0);
  while (!g_stop && rec.frames() < total) {
    const auto set = src.Next();
    if (!set) break;  // every camera stopped
    for (size_t c = 0; c < set->frames.size(); ++c) missing[c] += !set->frames[c].ok();
    rec.Write(*set);
    bar.Update(rec.frames(), total);
  }
  rec.Close();
  nlohmann::json per_camera = nlohmann::json::array();
  for (size_t c = 0; c < cams.size(); ++c)
    per_camera.push_back({{"camera", src.CameraNames()[c]}, {"device", cams[c].device}, {"missing_frames", missing[c]}});
  PrintSummary({{"command", "record"},
                {"session", a.out},
                {"frames", rec.frames()},
                {"cameras", per_camera},
                {"problems", src.Problems()},
                {"interrupted", g_stop != 0}});
  return 0;
}

}  // namespace

void AddRecordCommand(CLI::App& app, int& exit_code) {
  auto a = std::make_shared<RecordArgs>();
  CLI::App* cmd = app.add_subcommand(
      "record", "Record live webcams (V4L2) into a session directory; frames are grouped by capture time, a camera "
                "that stops is reported and the others go on; Ctrl-C stops");
  cmd->add_option("--devices", a->devices, "Camera device numbers (/dev/videoN), one per camera")->required();
  cmd->add_option("--out", a->out, "Session directory to write")->required();
  cmd->add_option("--seconds", a->seconds, "How long to record")->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_option("--width", a->width, "Requested width (the driver may choose another)")->capture_default_str();
  cmd->add_option("--height", a->height, "Requested height")->capture_default_str();
  cmd->add_option("--fps", a->fps, "Requested frame rate")->check(CLI::Range(1.0, 240.0))->capture_default_str();
  cmd->add_option("--exposure", a->exposure, "Manual exposure in driver units; omit for auto exposure");
  cmd->add_flag("--force", a->force, "Overwrite an existing session");
  cmd->callback([a, &exit_code] { exit_code = Guarded([&] { return RunRecord(*a); }); });
}

}  // namespace mt::cli
