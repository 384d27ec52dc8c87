#pragma once
// Writes frame sets from any source into a session directory (spec). Every
// image is written atomically, and session.json is rewritten every second
// of frames, so a crash leaves a playable session of what was recorded.

#include <string>
#include <vector>

#include "engine/core/frame.h"
#include "engine/io/session.h"

namespace mt {

class SessionRecorder {
 public:
  SessionRecorder(std::string dir, std::vector<std::string> cameras, double fps, DisplayGeometry display = {});
  ~SessionRecorder();
  // Writes the set as the next frame; a camera's missing image is skipped
  // (the session then has a missing frame, which readers report).
  void Write(const FrameSet& set);
  // Finalises session.json (and the optional calibration).
  void Close(const Calibration* calibration = nullptr);
  int frames() const { return frames_; }

 private:
  std::string dir_;
  SessionInfo info_;
  int frames_ = 0;
  bool closed_ = false;
};

}  // namespace mt
