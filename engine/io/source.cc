#include "engine/io/source.h"

#include <chrono>
#include <filesystem>
#include <future>

#include <opencv2/videoio.hpp>

#include "engine/core/error.h"

namespace mt {

class VideoCaptureHolder {
 public:
  cv::VideoCapture cap;
};

// ---------------------------------------------------------------- session

SessionSource::SessionSource(std::string dir) : dir_(std::move(dir)), info_(ReadSessionInfo(dir_)) {
  if (info_.kind != SessionKind::kMirror)
    throw InputError(dir_ + "/session.json", "kind", "expected a mirror session for the camera tracker");
}

FrameSet SessionSource::Load(int index) const {
  FrameSet set;
  set.index = index;
  set.time_s = index / info_.fps;
  set.frames.resize(info_.cameras.size());
  // PNG decoding dominates; decode the cameras in parallel.
  std::vector<std::future<Frame>> jobs;
  for (size_t c = 1; c < info_.cameras.size(); ++c)
    jobs.push_back(std::async(std::launch::async, LoadMirrorFrame, dir_, info_.cameras[c], index, info_.fps));
  set.frames[0] = LoadMirrorFrame(dir_, info_.cameras[0], index, info_.fps);
  for (size_t c = 1; c < info_.cameras.size(); ++c) set.frames[c] = jobs[c - 1].get();
  return set;
}

std::optional<FrameSet> SessionSource::Next() {
  if (next_ >= info_.frames) return std::nullopt;
  return Load(next_++);
}

bool SessionSource::Seek(int index) {
  if (index < 0 || index >= info_.frames) return false;
  next_ = index;
  return true;
}

// ---------------------------------------------------------------- video files

VideoFileSource::VideoFileSource(std::vector<std::string> names, const std::vector<std::string>& paths)
    : names_(std::move(names)) {
  if (names_.size() != paths.size() || paths.empty())
    throw InputError("video sources", "", "need one camera name per video file");
  frames_ = -1;
  for (const auto& p : paths) {
    auto h = std::make_unique<VideoCaptureHolder>();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(p, ec)) throw InputError(p, "", "no such video file");
    // FFmpeg first: trying every backend would probe USB cameras for a file
    if (!h->cap.open(p, cv::CAP_FFMPEG) && !h->cap.open(p)) throw InputError(p, "", "cannot open video file");
    const int n = static_cast<int>(h->cap.get(cv::CAP_PROP_FRAME_COUNT));
    frames_ = frames_ < 0 ? n : std::min(frames_, n);
    const double f = h->cap.get(cv::CAP_PROP_FPS);
    if (f > 0) fps_ = f;
    caps_.push_back(std::move(h));
  }
}

VideoFileSource::~VideoFileSource() = default;

std::optional<FrameSet> VideoFileSource::Next() {
  if (frames_ >= 0 && next_ >= frames_) return std::nullopt;
  FrameSet set;
  set.index = next_;
  set.time_s = next_ / fps_;
  bool any = false;
  for (size_t c = 0; c < caps_.size(); ++c) {
    Frame f;
    f.time_s = set.time_s;
    if (!caps_[c]->cap.read(f.image) || f.image.empty()) {
      f.image.release();
      f.error = "no frame " + std::to_string(next_) + " from " + names_[c];
    } else {
      any = true;
    }
    set.frames.push_back(std::move(f));
  }
  ++next_;
  if (!any) return std::nullopt;
  return set;
}

bool VideoFileSource::Seek(int index) {
  if (index < 0 || (frames_ >= 0 && index >= frames_)) return false;
  for (auto& h : caps_) h->cap.set(cv::CAP_PROP_POS_FRAMES, index);
  next_ = index;
  return true;
}

// ---------------------------------------------------------------- grouping

FrameGrouper::FrameGrouper(int cameras, double tolerance_s, double timeout_s)
    : cameras_(cameras),
      tolerance_s_(tolerance_s),
      timeout_s_(timeout_s),
      queues_(cameras),
      last_seen_s_(cameras, 0.0),
      stopped_(cameras, false) {}

void FrameGrouper::Push(int camera, Frame frame) {
  last_seen_s_[camera] = frame.time_s;
  stopped_[camera] = false;
  auto& q = queues_[camera];
  q.push_back(std::move(frame));
  while (q.size() > 8) q.pop_front();  // a slow consumer drops old frames, not new ones
}

std::optional<FrameSet> FrameGrouper::Pop(double now_s) {
  for (int c = 0; c < cameras_; ++c) stopped_[c] = now_s - last_seen_s_[c] > timeout_s_;
  // Reference time: the newest of the oldest frames of live cameras; drop
  // frames that are too old to match it, so the sets stay aligned.
  double ref = -1e300;
  bool any = false;
  for (int c = 0; c < cameras_; ++c) {
    if (queues_[c].empty()) {
      if (!stopped_[c]) return std::nullopt;  // still waiting for this camera
      continue;
    }
    ref = std::max(ref, queues_[c].front().time_s);
    any = true;
  }
  if (!any) return std::nullopt;
  for (int c = 0; c < cameras_; ++c) {
    auto& q = queues_[c];
    while (q.size() > 1 && q.front().time_s < ref - tolerance_s_ && q[1].time_s <= ref + tolerance_s_) q.pop_front();
    if (!q.empty() && q.front().time_s < ref - tolerance_s_ && !stopped_[c]) {
      q.pop_front();  // this camera's only frame is too old: wait for its next one
      return std::nullopt;
    }
  }
  FrameSet set;
  set.index = next_index_++;
  set.time_s = ref;
  set.frames.resize(cameras_);
  for (int c = 0; c < cameras_; ++c) {
    auto& q = queues_[c];
    if (!q.empty() && std::abs(q.front().time_s - ref) <= tolerance_s_) {
      set.frames[c] = std::move(q.front());
      q.pop_front();
    } else {
      set.frames[c].time_s = ref;
      set.frames[c].error = "camera stopped delivering frames";
    }
  }
  return set;
}

// ---------------------------------------------------------------- live

LiveCameraSource::LiveCameraSource(const std::vector<LiveCameraOptions>& cameras, double timeout_s)
    : options_(cameras),
      grouper_(static_cast<int>(cameras.size()), cameras.empty() ? 0.02 : 0.5 / cameras[0].fps, timeout_s) {
  start_s_ = Now();
  for (const auto& o : options_) {
    auto h = std::make_unique<VideoCaptureHolder>();
    std::string dev("/dev/video");
    dev.append(std::to_string(o.device));
    std::error_code ec;
    if (!std::filesystem::exists(dev, ec)) throw InputError(dev, "", "no such camera device");
    if (!h->cap.open(o.device, cv::CAP_V4L2))
      throw InputError(dev, "", "cannot open camera (in use by another program, or no permission?)");
    h->cap.set(cv::CAP_PROP_FRAME_WIDTH, o.width_px);
    h->cap.set(cv::CAP_PROP_FRAME_HEIGHT, o.height_px);
    h->cap.set(cv::CAP_PROP_FPS, o.fps);
    if (o.exposure >= 0) {
      h->cap.set(cv::CAP_PROP_AUTO_EXPOSURE, 1);  // V4L2: 1 = manual
      h->cap.set(cv::CAP_PROP_EXPOSURE, o.exposure);
    }
    caps_.push_back(std::move(h));
  }
  for (size_t c = 0; c < caps_.size(); ++c) threads_.emplace_back(&LiveCameraSource::CaptureLoop, this, static_cast<int>(c));
}

LiveCameraSource::~LiveCameraSource() {
  stop_ = true;
  for (auto& t : threads_) t.join();
}

double LiveCameraSource::Now() const {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count() - start_s_;
}

std::vector<std::string> LiveCameraSource::CameraNames() const {
  std::vector<std::string> n;
  for (size_t c = 0; c < options_.size(); ++c) n.push_back("cam" + std::to_string(c));
  return n;
}

double LiveCameraSource::Fps() const { return options_.empty() ? 30 : options_[0].fps; }

void LiveCameraSource::CaptureLoop(int camera) {
  int failures = 0;
  while (!stop_) {
    Frame f;
    const bool ok = caps_[camera]->cap.read(f.image);
    f.time_s = Now();
    if (!ok || f.image.empty()) {
      if (++failures == 10) {
        std::lock_guard<std::mutex> lock(mu_);
        problems_.push_back("cam" + std::to_string(camera) + " (/dev/video" + std::to_string(options_[camera].device) +
                            ") stopped delivering frames");
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      continue;
    }
    failures = 0;
    {
      std::lock_guard<std::mutex> lock(mu_);
      grouper_.Push(camera, std::move(f));
    }
    cv_.notify_one();
  }
}

std::optional<FrameSet> LiveCameraSource::Next() {
  std::unique_lock<std::mutex> lock(mu_);
  for (;;) {
    if (auto set = grouper_.Pop(Now())) return set;
    bool all_stopped = true;
    for (bool s : grouper_.stopped()) all_stopped = all_stopped && s;
    if (all_stopped && Now() > 5.0) return std::nullopt;
    cv_.wait_for(lock, std::chrono::milliseconds(10));
  }
}

std::vector<std::string> LiveCameraSource::Problems() const {
  std::lock_guard<std::mutex> lock(mu_);
  return problems_;
}

}  // namespace mt
