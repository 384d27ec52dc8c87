#pragma once
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace mt::gui {

// The interactive tool in a window. session_dir empty: the simulated rig.
// max_seconds > 0 closes it after that long (for smoke tests under Xvfb).
// devices: live webcams instead (a camera that does not open is bad input).
// Prints one JSON line at exit: UI frames drawn and their frame time.
int RunGui(const std::string& session_dir, double max_seconds = 0, const std::vector<int>& devices = {});

struct SnapshotView {
  std::string name;  // file stem, e.g. "overview"
  cv::Mat image;     // 8-bit BGR
};

// Renders every view offscreen at a fixed size and state (simulated rig,
// seed 1, frame 45, paused).
std::vector<SnapshotView> RenderSnapshots(int width = 1280, int height = 800);

}  // namespace mt::gui
