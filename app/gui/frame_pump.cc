#include "app/gui/frame_pump.h"

#include <chrono>

namespace mt::gui {

FramePump::FramePump(FrameSource* source) : source_(source), thread_(&FramePump::Loop, this) {}

FramePump::~FramePump() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

void FramePump::Request(int index) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    requested_ = index;
  }
  cv_.notify_all();
}

std::optional<FrameSet> FramePump::Take() {
  std::lock_guard<std::mutex> lock(mu_);
  if (!ready_ || ready_->index != requested_) return std::nullopt;
  std::optional<FrameSet> out = std::move(ready_);
  ready_.reset();
  requested_ = -1;
  return out;
}

void FramePump::Loop() {
  std::unique_lock<std::mutex> lock(mu_);
  for (;;) {
    cv_.wait(lock, [&] { return stop_ || (requested_ >= 0 && (!ready_ || ready_->index != requested_)); });
    if (stop_) return;
    const int index = requested_;
    lock.unlock();
    const auto t0 = std::chrono::steady_clock::now();
    std::optional<FrameSet> set;
    if (source_->Seek(index)) set = source_->Next();
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    lock.lock();
    last_fetch_ms_ = ms;
    if (set) {
      set->index = index;
      ready_ = std::move(set);
    } else {
      requested_ = -1;  // nothing there; the GUI will see no frame and stay where it is
    }
  }
}

}  // namespace mt::gui
