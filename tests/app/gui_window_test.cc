// The real program in a real window: under Xvfb, `mirrortrack gui` opens a
// window on the simulated rig, keeps running, and a screenshot shows panes.
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <thread>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <gtest/gtest.h>

namespace {

bool Have(const char* tool) {
  std::ostringstream cmd;
  cmd << "command -v " << tool << " >/dev/null 2>&1";
  return std::system(cmd.str().c_str()) == 0;
}

TEST(GuiWindow, OpensUnderXvfbAndKeepsRunning) {
  if (!Have("Xvfb") || !Have("import")) GTEST_SKIP() << "Xvfb or ImageMagick not installed (cmake/setup.sh installs them)";
  const int display = 90 + static_cast<int>(::getpid() % 9);
  std::string d(":");
  d.append(std::to_string(display));
  const pid_t xvfb = fork();
  if (xvfb == 0) {
    execlp("Xvfb", "Xvfb", d.c_str(), "-screen", "0", "1440x900x24", "-nolisten", "tcp", static_cast<char*>(nullptr));
    _exit(127);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  const auto shot = std::filesystem::path(MT_BINARY_DIR) / "gui_window.png";
  std::filesystem::remove(shot);
  // The program runs 16 s; screenshots are taken every 2 s from 4 s on until
  // one shows the window drawn (a sanitizer build starts far slower), while
  // it is still running; then it is left to finish.
  std::ostringstream run;  // (a stream: GCC 12 warns falsely on long operator+ chains)
  // Under LeakSanitizer the GL driver's own allocations show up as leaks of an
  // "<unknown module>": the driver is unloaded at exit, so they cannot be
  // told apart by library. The same app code is leak-checked offscreen by
  // the snapshot tests; here only the window's life is tested.
  run << "bash -c 'LSAN_OPTIONS=detect_leaks=0 DISPLAY=" << d << " " << MT_EXE
      << " gui --seconds 16 > /dev/null 2>&1 & pid=$!; sleep 4; for i in $(seq 1 5); do DISPLAY="
      << d << " import -window root " << shot.string()
      << "; kill -0 $pid || exit 3; [ \"$(convert " << shot.string()
      << " -format %[fx:standard_deviation] info:)\" != 0 ] && break; sleep 2; done; wait $pid'";
  const int status = std::system(run.str().c_str());
  kill(xvfb, SIGTERM);
  waitpid(xvfb, nullptr, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  const cv::Mat img = cv::imread(shot.string());
  ASSERT_FALSE(img.empty()) << "no screenshot";
  cv::Scalar mean, sd;
  cv::meanStdDev(img, mean, sd);
  EXPECT_GT(sd[0] + sd[1] + sd[2], 30) << "the window looks blank";
}

}  // namespace
