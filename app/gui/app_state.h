#pragma once
// What the GUI shows and edits: the source, the frame set on screen, its
// textures, and view settings. The engine does the work; this holds copies
// of its results.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/gui/frame_pump.h"
#include "engine/io/calibration_file.h"
#include "engine/io/session.h"
#include "engine/sim/sim_source.h"
#include "widgets/image_view.h"
#include "widgets/texture.h"

namespace mt::gui {

struct AppOptions {
  std::string session_dir;  // empty: the built-in simulated rig
  uint64_t seed = 1;
  bool playing = true;
  bool background_fetch = true;  // false: frames load synchronously (snapshots, tests)
  bool show_timings = true;      // false: no measured times on screen, so snapshots repeat
  bool defer_textures = false;   // true: load no frame until Seek (no GL context yet)
};

// A ground-truth fingertip as one camera sees it.
struct TipMark {
  int id = 0;
  double u = 0, v = 0;
  bool hidden = false;
  bool touching = false;
};

// A ground-truth fingertip in the display frame.
struct TipInDisplay {
  int id = 0;
  double x_mm = 0, y_mm = 0, z_mm = 0, yaw_deg = 0;
  bool touching = false;
};

class AppState {
 public:
  explicit AppState(const AppOptions& options);  // throws InputError for a bad session
  ~AppState();

  // Advances playback when due and uploads new frames to textures.
  void Update(double now_s);
  void Seek(int index);
  void Step(int delta) { Seek(frame_index_ + delta); }
  void SetPlaying(bool p) { playing_ = p; }

  bool playing() const { return playing_; }
  int frame_index() const { return frame_index_; }
  int frame_count() const { return source_->FrameCount(); }
  double fps() const { return source_->Fps(); }
  const std::vector<std::string>& camera_names() const { return camera_names_; }
  const FrameSet& current() const { return current_; }
  const widgets::Texture& texture(int cam) const { return textures_[cam]; }
  const std::vector<TipMark>& marks(int cam) const { return marks_[cam]; }
  const std::vector<TipInDisplay>& tips() const { return tips_; }
  const std::optional<Calibration>& calibration() const { return calibration_; }
  const DisplayGeometry& display() const { return display_; }
  const std::string& source_label() const { return source_label_; }
  double fetch_ms() const;
  double display_fps() const { return display_fps_; }
  int dropped_frames() const { return dropped_; }

  std::vector<widgets::ImageViewState> view_states;
  bool show_groundtruth = true;
  bool show_timings() const { return options_.show_timings; }

 private:
  void Show(FrameSet set);
  void ComputeMarks();

  AppOptions options_;
  std::unique_ptr<FrameSource> source_;
  sim::SimSource* sim_ = nullptr;  // when source_ is the simulator
  std::optional<Session> session_;
  std::unique_ptr<FramePump> pump_;
  std::vector<std::string> camera_names_;
  std::optional<Calibration> calibration_;
  DisplayGeometry display_;
  std::string source_label_;
  FrameSet current_;
  int frame_index_ = -1;
  bool playing_ = true;
  double last_shown_s_ = -1;
  double next_due_s_ = -1;
  double display_fps_ = 0;
  int dropped_ = 0;
  double sync_fetch_ms_ = 0;
  std::vector<widgets::Texture> textures_;
  std::vector<std::vector<TipMark>> marks_;
  std::vector<TipInDisplay> tips_;
};

}  // namespace mt::gui
