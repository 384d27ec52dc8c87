#include "app/cli_common.h"

#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <stdexcept>

#include "engine/core/error.h"

namespace mt::cli {

void PrintSummary(const nlohmann::json& summary) {
  std::cout << summary.dump() << std::endl;
}

ProgressBar::ProgressBar(std::string label) : label_(std::move(label)), tty_(::isatty(2) != 0) {}

ProgressBar::~ProgressBar() {
  if (tty_ && last_percent_ >= 0) std::fprintf(stderr, "\n");
}

void ProgressBar::Update(int done, int total) {
  if (!tty_ || total <= 0) return;
  const int pct = static_cast<int>(100.0 * done / total);
  if (pct == last_percent_) return;
  last_percent_ = pct;
  const int width = 40, fill = width * done / total;
  std::fprintf(stderr, "\r%s [%.*s%*s] %3d%% (%d/%d)", label_.c_str(), fill,
               "########################################", width - fill, "", pct, done, total);
  std::fflush(stderr);
}

int Guarded(const std::function<int()>& body) {
  try {
    return body();
  } catch (const InputError& e) {
    std::cerr << "mirrortrack: " << e.what() << std::endl;
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "mirrortrack: " << e.what() << std::endl;
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "mirrortrack: internal error: " << e.what() << std::endl;
    return 1;
  }
}

}  // namespace mt::cli
