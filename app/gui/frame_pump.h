#pragma once
// Fetches frame sets from a source on a background thread, so rendering the
// simulator or decoding PNGs never stalls the GUI. The GUI asks for an index
// and takes the result when it is ready; only the newest request counts.

#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "engine/io/source.h"

namespace mt::gui {

class FramePump {
 public:
  explicit FramePump(FrameSource* source);
  ~FramePump();
  void Request(int index);
  // The frame set for the newest request, once it is ready.
  std::optional<FrameSet> Take();
  double last_fetch_ms() const { return last_fetch_ms_; }

 private:
  void Loop();
  FrameSource* source_;
  std::mutex mu_;
  std::condition_variable cv_;
  int requested_ = -1;
  std::optional<FrameSet> ready_;
  bool stop_ = false;
  double last_fetch_ms_ = 0;
  std::thread thread_;
};

}  // namespace mt::gui
