#pragma once
// Frames as they come from a source: one image per camera, grouped into a
// frame set by time.

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace mt {

struct Frame {
  cv::Mat image;       // 8-bit BGR or grey; empty when the frame is missing or unreadable
  double time_s = 0;   // capture time, seconds since the start of the run
  std::string error;   // why `image` is empty ("missing", "unreadable: ...", "camera stopped")
  bool ok() const { return !image.empty(); }
};

struct FrameSet {
  int index = 0;       // frame number in the session (0-based)
  double time_s = 0;   // time of the set, seconds
  std::vector<Frame> frames;  // one per camera, in the source's camera order
};

}  // namespace mt
