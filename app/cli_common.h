#pragma once
// Shared by the subcommands: the JSON summary line, a progress bar on a
// terminal, and the mapping from errors to exit codes (spec: 0 ok, 2 bad
// input, 1 anything else).

#include <functional>
#include <string>

#include <nlohmann/json.hpp>

namespace mt::cli {

// Prints the summary as one JSON object on the last line of stdout.
void PrintSummary(const nlohmann::json& summary);

// A progress bar on stderr when it is a terminal; silent otherwise.
class ProgressBar {
 public:
  explicit ProgressBar(std::string label);
  ~ProgressBar();
  void Update(int done, int total);

 private:
  std::string label_;
  bool tty_;
  int last_percent_ = -1;
};

// Runs body; InputError and std::invalid_argument become exit 2 with one line
// on stderr, anything else exit 1.
int Guarded(const std::function<int()>& body);

}  // namespace mt::cli
