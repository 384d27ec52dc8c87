#pragma once
// Camera sources: one interface, several kinds. A source hands out frame
// sets, one image per camera; a camera that fails gives an empty Frame with
// the reason, and the others go on.
//   SessionSource    a recorded or simulated session directory
//   VideoFileSource  one video file per camera
//   LiveCameraSource webcams through cv::VideoCapture (V4L2 on Linux)
//   SimSource        the built-in simulated rig (engine/sim/sim_source.h)

#include <atomic>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "engine/core/frame.h"
#include "engine/io/session.h"

namespace mt {

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  virtual std::vector<std::string> CameraNames() const = 0;
  // Number of frame sets, or -1 for a live source.
  virtual int FrameCount() const = 0;
  // The next frame set, or nullopt at the end (or when a live source stopped).
  virtual std::optional<FrameSet> Next() = 0;
  // Random access for recorded sources; live sources return false.
  virtual bool Seek(int /*index*/) { return false; }
  virtual double Fps() const = 0;
};

// Plays a session directory. Each frame set's images are decoded in parallel
// (one task per camera).
class SessionSource : public FrameSource {
 public:
  explicit SessionSource(std::string dir);  // throws InputError on a broken session.json
  std::vector<std::string> CameraNames() const override { return info_.cameras; }
  int FrameCount() const override { return info_.frames; }
  std::optional<FrameSet> Next() override;
  bool Seek(int index) override;
  double Fps() const override { return info_.fps; }
  FrameSet Load(int index) const;
  const SessionInfo& info() const { return info_; }

 private:
  std::string dir_;
  SessionInfo info_;
  int next_ = 0;
};

// One video file per camera, played in lock step.
class VideoFileSource : public FrameSource {
 public:
  // names[i] is the camera name of paths[i]. Throws InputError for a file
  // that cannot be opened.
  VideoFileSource(std::vector<std::string> names, const std::vector<std::string>& paths);
  ~VideoFileSource() override;
  std::vector<std::string> CameraNames() const override { return names_; }
  int FrameCount() const override { return frames_; }
  std::optional<FrameSet> Next() override;
  bool Seek(int index) override;
  double Fps() const override { return fps_; }

 private:
  std::vector<std::string> names_;
  std::vector<std::unique_ptr<class VideoCaptureHolder>> caps_;
  int frames_ = 0;
  int next_ = 0;
  double fps_ = 30;
};

// Groups frames that arrive from several free-running cameras into frame
// sets by timestamp. Pure logic, no threads, so it is testable.
class FrameGrouper {
 public:
  // tolerance_s: frames within this of each other form one set;
  // timeout_s: a camera silent this long is reported stopped and left out.
  FrameGrouper(int cameras, double tolerance_s, double timeout_s);
  void Push(int camera, Frame frame);
  // A complete set, or one whose missing cameras have timed out, as of now_s.
  std::optional<FrameSet> Pop(double now_s);
  // Cameras that have been silent longer than the timeout as of the last Pop.
  const std::vector<bool>& stopped() const { return stopped_; }

 private:
  int cameras_;
  double tolerance_s_, timeout_s_;
  std::vector<std::deque<Frame>> queues_;
  std::vector<double> last_seen_s_;
  std::vector<bool> stopped_;
  int next_index_ = 0;
};

struct LiveCameraOptions {
  int device = 0;          // /dev/videoN
  int width_px = 640;      // requested; the driver may choose another
  int height_px = 480;
  double fps = 30;         // requested frame rate
  double exposure = -1;    // driver units; < 0 leaves auto exposure on
};

// Live webcams. One capture thread per camera timestamps each frame on
// arrival; Next() blocks until a frame set is complete or a camera times out.
class LiveCameraSource : public FrameSource {
 public:
  // Throws InputError("/dev/videoN", ...) for a camera that does not open.
  explicit LiveCameraSource(const std::vector<LiveCameraOptions>& cameras, double timeout_s = 1.0);
  ~LiveCameraSource() override;
  std::vector<std::string> CameraNames() const override;
  int FrameCount() const override { return -1; }
  std::optional<FrameSet> Next() override;
  double Fps() const override;
  // Human-readable problems so far ("cam1 stopped delivering frames").
  std::vector<std::string> Problems() const;

 private:
  void CaptureLoop(int camera);
  double Now() const;

  std::vector<LiveCameraOptions> options_;
  std::vector<std::unique_ptr<class VideoCaptureHolder>> caps_;
  std::vector<std::thread> threads_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  FrameGrouper grouper_;
  std::atomic<bool> stop_{false};
  std::vector<std::string> problems_;
  double start_s_ = 0;
};

}  // namespace mt
