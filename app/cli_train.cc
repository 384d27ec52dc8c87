#include "app/cli_train.h"

#include <memory>

#include "app/cli_common.h"
#include "engine/pipeline/train.h"

namespace mt::cli {

namespace {

struct TrainArgs {
  std::vector<std::string> sessions;
  std::string out, settings;
  pipeline::TrainOptions options;
};

int RunTrain(const TrainArgs& a) {
  pipeline::Settings start;
  if (!a.settings.empty()) start = pipeline::ReadSettings(a.settings);
  ProgressBar bar("train");
  const pipeline::TrainReport report =
      pipeline::Train(a.sessions, start, a.options, [&](int done, int total) { bar.Update(done, total); });
  pipeline::WriteSettings(a.out, report.settings);
  nlohmann::json changed = nlohmann::json::array(), sessions = nlohmann::json::array();
  for (const auto& c : report.changed)
    changed.push_back({{"section", c.section}, {"name", c.name}, {"from", c.from}, {"to", c.to}});
  for (const auto& s : report.sessions) {
    nlohmann::json j = {{"session", s.dir}, {"score_before", s.before}, {"score_after", s.after}};
    if (s.recall_before || s.recall_after || s.precision_before || s.precision_after) {
      j["recall_before"] = s.recall_before, j["recall_after"] = s.recall_after;
      j["precision_before"] = s.precision_before, j["precision_after"] = s.precision_after;
      j["median_px_before"] = s.median_px_before, j["median_px_after"] = s.median_px_after;
    } else {
      j["found_before"] = s.found_before, j["found_after"] = s.found_after;
      j["named_before"] = s.named_before, j["named_after"] = s.named_after;
    }
    sessions.push_back(j);
  }
  PrintSummary({{"command", "train"},
                {"out", a.out},
                {"evaluations", report.evaluations},
                {"changed", changed},
                {"sessions", sessions}});
  return 0;
}

}  // namespace

void AddTrainCommand(CLI::App& app, int& exit_code) {
  auto a = std::make_shared<TrainArgs>();
  CLI::App* cmd = app.add_subcommand(
      "train",
      "Fits the tracker's thresholds to sessions with ground truth: coordinate search over every setting of the 2D "
      "detector (mirror sessions) and the hand tracker (depth sessions), re-running them on all frames and keeping a "
      "change only when the score rises (mirror: F1 of detections within 6 px; depth: tips named right per true or "
      "false tip); writes the settings file and prints each session's score before and after");
  cmd->add_option("sessions", a->sessions, "Sessions with ground truth (mirror or depth)")->required();
  cmd->add_option("--out", a->out, "Settings file (YAML) to write")->required();
  cmd->add_option("--settings", a->settings, "Start from this settings file instead of the defaults");
  cmd->add_option("--rounds", a->options.rounds, "Passes over the settings")
      ->check(CLI::Range(1, 20))
      ->capture_default_str();
  cmd->add_option("--frames", a->options.max_frames, "Use the first N frames of each session (0: all)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->callback([a, &exit_code] { exit_code = Guarded([&] { return RunTrain(*a); }); });
}

}  // namespace mt::cli
