#pragma once
// What the GUI shows and edits: the source, the frame set on screen, its
// textures, and view settings. The engine does the work; this holds copies
// of its results.

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/gui/calib_state.h"
#include "app/gui/frame_pump.h"
#include "engine/mirror/detection_score.h"
#include "engine/mirror/detector.h"
#include "engine/pipeline/mirror_pipeline.h"
#include "engine/pipeline/settings.h"
#include <deque>
#include <map>
#include "engine/io/calibration_file.h"
#include "engine/io/recorder.h"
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
  // The simulated rig with the calibration box on the display and no hands:
  // the scene of the calibration workflow.
  bool calibration_scene = false;
  std::vector<int> devices;     // live webcams (/dev/videoN) instead of a session or the simulator
  std::string clicks_path = "clicks.json";            // autosaved while clicking
  std::string calibration_path = "calibration.yaml";  // written by Solve
};

// Which 2D stages the camera panes draw.
struct StageOverlays {
  bool interest = false, edges = false, regions = false, lines = false, joins = true, pairs = true, windows = true,
       canny = false, fills = true, tips = true;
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
  // The simulated rig (only when the source is the simulator).
  const sim::Rig& sim_rig() const { return sim_->rig(); }
  bool is_simulated() const { return sim_ != nullptr; }
  double fetch_ms() const;
  double display_fps() const { return display_fps_; }
  int dropped_frames() const { return dropped_; }

  std::vector<widgets::ImageViewState> view_states;
  std::vector<widgets::ImageView> last_views;  // where each pane drew its image last (screen mapping)
  bool show_groundtruth = true;
  bool show_timings() const { return options_.show_timings; }

  // The 2D detector on every shown frame, per camera.
  const mirror::DetectorStages& stages(int cam) const { return stages_[cam]; }
  const mirror::DetectorOptions& detector_options() const { return detector_options_; }
  // New options: the paused frame is detected again at once.
  void SetDetectorOptions(const mirror::DetectorOptions& o);
  // The 3D stages' options (correspondence, tracker: touch threshold,
  // hysteresis, gates): the tracks start afresh with them from the next frame.
  const stereo::CorrespondenceOptions& correspondence_options() const { return correspondence_options_; }
  const track::TrackerOptions& tracker_options() const { return tracker_options_; }
  void SetTrackingOptions(const stereo::CorrespondenceOptions& c, const track::TrackerOptions& t);
  StageOverlays overlays;
  // Detections against the ground truth marks of this frame (6 px); missed
  // (optional): each missed tip counted by the stage that lost it
  // (mirror::WhyMissed's names), over all cameras.
  mirror::DetectionScore FrameScore(std::map<std::string, int>* missed = nullptr) const;
  bool has_groundtruth() const { return sim_ != nullptr || (session_ && !session_->groundtruth_views.empty()); }

  // The calibration workflow (created on first use), for the placement of
  // the box being clicked: 0 at its first mark, 1 at its second (clicks to
  // clicks_b.json; the simulated rig then shows the box there).
  CalibrationSession& calibration_session();
  int calibration_placement() const { return placement_; }
  // Whether there is a box file for that placement (the simulator and a
  // session with box48_b.json have one).
  bool HasPlacement(int k) const;
  void SetCalibrationPlacement(int k);
  std::string PlacementClicksPath(int k) const;
  // Solves from every placement that has clicks; writes the calibration file.
  const calib::RigCalibrationResult& SolveCalibration();
  bool calibrating = false;  // camera panes take clicks
  ImVec2 solve_button_min, solve_button_max;  // where the Solve button was drawn (tests)
  // The view the window shows (a Layout; the status bar's selector), and for
  // the camera view, which camera.
  int layout = 0, layout_camera = 0;
  std::map<std::string, std::pair<ImVec2, ImVec2>> slider_rects;  // tuning sliders' screen rectangles (tests)
  // Tuning
  pipeline::Settings settings;
  char settings_path[256] = "settings.yaml";
  std::string tuning_message;
  // 3D view: the box's marks and each ground-truth tip's recent path.
  const std::vector<cv::Point3d>& box_points() const { return box_points_; }
  const std::map<int, std::deque<cv::Vec3d>>& trails() const { return trails_; }
  // The tracker's own 3D fingertips on the shown frame, and their recent paths.
  const std::vector<track::TrackedTip>& tracks() const { return tracks_; }
  const std::map<int, std::deque<cv::Vec3d>>& track_trails() const { return track_trails_; }
  // 3D view orbit
  float view_yaw_deg = -30, view_pitch_deg = 35, view_distance_mm = 620;
  const AppOptions& options() const { return options_; }
  // Live cameras: recording every shown frame set to a session directory.
  bool live() const { return live_; }
  bool recording() const { return recorder_ != nullptr; }
  void StartRecording(const std::string& dir);
  void StopRecording();
  int recorded_frames() const;
  std::string record_message;
  char record_dir[256] = "recorded_session";
  // The current frame's image of one camera (empty when it failed).
  const cv::Mat& image(int cam) const;

 private:
  void Show(FrameSet set);
  void ComputeMarks();
  void Detect(bool rerun);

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
  mirror::DetectorOptions detector_options_;
  stereo::CorrespondenceOptions correspondence_options_;
  track::TrackerOptions tracker_options_;
  std::vector<std::unique_ptr<mirror::CameraDetector>> detectors_;
  std::unique_ptr<pipeline::MirrorPipeline> tracker_;  // the 3D stages on the detections shown
  std::vector<track::TrackedTip> tracks_;
  std::map<int, std::deque<cv::Vec3d>> track_trails_;
  std::vector<mirror::DetectorStages> stages_;
  std::unique_ptr<CalibrationSession> calib_;
  int placement_ = 0;
  CalibrationBox PlacementBox(int k) const;
  std::unique_ptr<sim::SimSource> MakeSim(int placement) const;
  std::vector<cv::Point3d> box_points_;
  bool live_ = false;
  std::unique_ptr<SessionRecorder> recorder_;
  std::map<int, std::deque<cv::Vec3d>> trails_;
};

}  // namespace mt::gui
