#include "engine/io/recorder.h"

#include <filesystem>
#include <future>

#include "engine/io/atomic_file.h"

namespace fs = std::filesystem;

namespace mt {

SessionRecorder::SessionRecorder(std::string dir, std::vector<std::string> cameras, double fps, DisplayGeometry display)
    : dir_(std::move(dir)) {
  info_.kind = SessionKind::kMirror;
  info_.cameras = std::move(cameras);
  info_.fps = fps;
  info_.display = display;
  for (const auto& c : info_.cameras) fs::create_directories(fs::path(dir_) / c);
  WriteSessionInfo(dir_, info_);
}

SessionRecorder::~SessionRecorder() {
  if (!closed_) {
    try {
      Close();
    } catch (...) {
      // a destructor must not throw; the frames written so far are on disk
    }
  }
}

void SessionRecorder::Write(const FrameSet& set) {
  std::vector<std::future<void>> jobs;
  for (size_t c = 0; c < set.frames.size() && c < info_.cameras.size(); ++c) {
    if (!set.frames[c].ok()) continue;
    jobs.push_back(std::async(std::launch::async, [this, c, &set] {
      WriteImageAtomic(FramePath(dir_, info_.cameras[c], frames_), set.frames[c].image);
    }));
  }
  for (auto& j : jobs) j.get();
  ++frames_;
  if (frames_ % std::max(1, static_cast<int>(info_.fps)) == 0) {
    info_.frames = frames_;
    WriteSessionInfo(dir_, info_);
  }
}

void SessionRecorder::Close(const Calibration* calibration) {
  info_.frames = frames_;
  WriteSessionInfo(dir_, info_);
  if (calibration) WriteCalibrationFile((fs::path(dir_) / "calibration.yaml").string(), *calibration);
  closed_ = true;
}

}  // namespace mt
