#include "app/gui/app_state.h"

#include <chrono>
#include <filesystem>

#include "engine/io/box_file.h"
#include "engine/sim/box_clicks.h"

namespace mt::gui {

namespace {
// A tip's last second of motion (30 frames), for the 3D view.
void AppendTrail(std::deque<cv::Vec3d>& trail, const cv::Vec3d& p) {
  trail.push_back(p);
  while (trail.size() > 30) trail.pop_front();
}
}  // namespace

AppState::AppState(const AppOptions& o) : options_(o), playing_(o.playing) {
  if (!o.devices.empty()) {
    std::vector<LiveCameraOptions> cams;
    for (int d : o.devices) cams.push_back({d});
    source_ = std::make_unique<LiveCameraSource>(cams);  // a camera that does not open: InputError
    live_ = true;
    source_label_ = "live cameras";
  } else if (o.session_dir.empty()) {
    auto s = MakeSim(0);
    sim_ = s.get();
    calibration_ = s->rig().ToCalibration();
    display_ = s->rig().display;
    source_ = std::move(s);
    source_label_ = std::string(o.calibration_scene ? "simulated rig with the calibration box" : "simulated rig") +
                    " (seed " + std::to_string(o.seed) + ")";
  } else {
    session_ = OpenSession(o.session_dir);
    source_ = std::make_unique<SessionSource>(o.session_dir);
    calibration_ = session_->calibration;
    display_ = session_->info.display;
    source_label_ = "session " + o.session_dir;
  }
  camera_names_ = source_->CameraNames();
  box_points_ = (sim_ ? sim::MakeSimBox48(display_).box : DefaultBox48(display_)).points_in_display;
  textures_.resize(camera_names_.size());
  marks_.resize(camera_names_.size());
  view_states.resize(camera_names_.size());
  last_views.resize(camera_names_.size());
  stages_.resize(camera_names_.size());
  for (const auto& name : camera_names_) {
    std::optional<mirror::MirrorGeometry> g;
    if (calibration_)
      if (const CameraCalibration* c = calibration_->Find(name)) g.emplace(c->model, display_);
    detectors_.push_back(std::make_unique<mirror::CameraDetector>(detector_options_, g));
  }
  if (o.background_fetch && !live_) pump_ = std::make_unique<FramePump>(source_.get());
  if (!o.defer_textures) Seek(0);
}

AppState::~AppState() = default;

double AppState::fetch_ms() const { return pump_ ? pump_->last_fetch_ms() : sync_fetch_ms_; }

void AppState::Seek(int index) {
  const int n = frame_count();
  if (n <= 0) {
    if (live_ && !options_.defer_textures) Update(0);
    return;
  }
  index = ((index % n) + n) % n;
  if (pump_) {
    pump_->Request(index);
    return;
  }
  const auto t0 = std::chrono::steady_clock::now();
  if (source_->Seek(index)) {
    if (auto set = source_->Next()) {
      set->index = index;
      sync_fetch_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      Show(std::move(*set));
    }
  }
}

void AppState::StartRecording(const std::string& dir) {
  try {
    recorder_ = std::make_unique<SessionRecorder>(dir, camera_names_, fps(), display_);
    record_message = "recording to " + dir;
  } catch (const std::exception& e) {
    record_message = e.what();
  }
}

void AppState::StopRecording() {
  if (!recorder_) return;
  recorder_->Close(calibration_ ? &*calibration_ : nullptr);
  record_message = "recorded " + std::to_string(recorder_->frames()) + " frame sets";
  recorder_.reset();
}

int AppState::recorded_frames() const { return recorder_ ? recorder_->frames() : 0; }

void AppState::Update(double now_s) {
  if (live_) {
    // Live: the newest grouped set each UI frame (the capture threads wait for nobody).
    if (!playing_) return;
    if (auto set = source_->Next()) {
      set->index = frame_index_ + 1;
      if (last_shown_s_ >= 0) {
        const double dt = now_s - last_shown_s_;
        display_fps_ = display_fps_ == 0 ? 1.0 / std::max(dt, 1e-6) : 0.9 * display_fps_ + 0.1 / std::max(dt, 1e-6);
      }
      last_shown_s_ = now_s;
      if (recorder_) recorder_->Write(*set);
      Show(std::move(*set));
    }
    return;
  }
  const double period = 1.0 / fps();
  if (pump_) {
    // A playback clock, not "one period after the last frame shown": the GUI
    // checks only once per UI frame, and that rounding must not slow playback.
    const bool due = !playing_ || next_due_s_ < 0 || now_s >= next_due_s_;
    if (due) {
      if (auto set = pump_->Take()) {
        if (playing_ && last_shown_s_ >= 0) {
          const double dt = now_s - last_shown_s_;
          display_fps_ = display_fps_ == 0 ? 1.0 / dt : 0.9 * display_fps_ + 0.1 / std::max(dt, 1e-6);
          if (now_s - next_due_s_ > period) dropped_ += static_cast<int>((now_s - next_due_s_) / period);
        }
        // fall behind by at most one period; then drop frames rather than lag
        next_due_s_ = std::max(next_due_s_ < 0 ? now_s : next_due_s_, now_s - period) + period;
        last_shown_s_ = now_s;
        Show(std::move(*set));
        if (playing_) pump_->Request(frame_index_ + 1 >= frame_count() ? 0 : frame_index_ + 1);
      }
    }
    if (!playing_) next_due_s_ = -1;
    if (playing_ && last_shown_s_ >= 0 && now_s - last_shown_s_ > 2.0) {
      pump_->Request(frame_index_ + 1);  // recover if a request was lost (end of a session)
      last_shown_s_ = now_s;
    }
  } else if (playing_) {
    if (last_shown_s_ < 0 || now_s - last_shown_s_ >= period) {
      last_shown_s_ = now_s;
      Seek(frame_index_ + 1);
    }
  }
}

void AppState::Show(FrameSet set) {
  current_ = std::move(set);
  frame_index_ = current_.index;
  for (size_t c = 0; c < current_.frames.size() && c < textures_.size(); ++c) {
    const cv::Mat& img = current_.frames[c].image;
    if (img.empty() || img.depth() != CV_8U) continue;
    textures_[c].Upload(img.data, img.cols, img.rows, img.channels(), static_cast<int>(img.step));
  }
  ComputeMarks();
  for (const auto& t : tips_) AppendTrail(trails_[t.id], {t.x_mm, t.y_mm, t.z_mm});
  Detect(false);
}

void AppState::Detect(bool rerun) {
  for (size_t c = 0; c < detectors_.size() && c < current_.frames.size(); ++c) {
    const cv::Mat& img = current_.frames[c].image;
    if (img.empty()) {
      stages_[c] = mirror::DetectorStages{};
      continue;
    }
    stages_[c] = rerun ? detectors_[c]->Rerun(img, detector_options_) : detectors_[c]->Process(img);
  }
  // The 3D stages on what the panes show (a re-run of a paused frame does not
  // advance the tracks).
  if (!calibration_ || rerun) return;
  if (!tracker_) {
    try {
      pipeline::MirrorPipelineOptions po;
      po.correspondence = correspondence_options_;
      po.tracker = tracker_options_;
      tracker_ = std::make_unique<pipeline::MirrorPipeline>(*calibration_, camera_names_, po);
    } catch (const std::exception&) {
      return;  // a camera without calibration: no 3D
    }
  }
  std::vector<std::vector<mirror::Detection>> det;
  for (const auto& st : stages_) det.push_back(st.detections);
  tracks_ = tracker_->ProcessDetections(frame_index_, frame_index_ / std::max(1.0, fps()), std::move(det)).tracks;
  for (const auto& t : tracks_) AppendTrail(track_trails_[t.id], {t.position.x, t.position.y, t.position.z});
}

void AppState::SetDetectorOptions(const mirror::DetectorOptions& o) {
  o.Check();
  detector_options_ = o;
  for (auto& d : detectors_) d->SetOptions(o);
  Detect(true);
}

void AppState::SetTrackingOptions(const stereo::CorrespondenceOptions& c, const track::TrackerOptions& t) {
  c.Check();
  t.Check();
  correspondence_options_ = c;
  tracker_options_ = t;
  tracker_.reset();  // made again with them on the next frame
  tracks_.clear();
  track_trails_.clear();
}

mirror::DetectionScore AppState::FrameScore(std::map<std::string, int>* missed) const {
  mirror::DetectionScore total;
  if (missed) missed->clear();
  for (size_t c = 0; c < stages_.size() && c < marks_.size(); ++c) {
    std::vector<cv::Point2d> truth;
    for (const auto& m : marks_[c])
      if (!m.hidden) truth.push_back({m.u, m.v});
    total.Add(mirror::ScoreFrame(stages_[c], truth, missed));
  }
  return total;
}

const cv::Mat& AppState::image(int cam) const {
  static const cv::Mat empty;
  return cam < static_cast<int>(current_.frames.size()) ? current_.frames[cam].image : empty;
}

std::unique_ptr<sim::SimSource> AppState::MakeSim(int placement) const {
  sim::SimSourceOptions so;
  so.seed = options_.seed;
  if (options_.calibration_scene) {
    so.scene.hands = 0;
    so.scene.person = false;
    const DisplayGeometry d = sim::MakeRig(so.rig).display;
    so.render.calibration_box = placement == 0 ? sim::MakeSimBox48(d) : sim::MakeSimBox48Second(d);
  }
  return std::make_unique<sim::SimSource>(so);
}

bool AppState::HasPlacement(int k) const {
  if (k == 0 || (k == 1 && sim_)) return true;
  return k == 1 && session_ && std::filesystem::exists(options_.session_dir + "/box48_b.json");
}

CalibrationBox AppState::PlacementBox(int k) const {
  if (sim_) return k == 0 ? sim::MakeSimBox48(display_).box : sim::MakeSimBox48Second(display_).box;
  if (session_) {
    const std::string p = options_.session_dir + (k == 0 ? "/box48.json" : "/box48_b.json");
    if (std::filesystem::exists(p)) return ReadBoxFile(p);
  }
  return DefaultBox48(display_);
}

std::string AppState::PlacementClicksPath(int k) const {
  const std::string& p = options_.clicks_path;
  if (k == 0 || p.empty()) return p;
  const auto dot = p.rfind('.');
  const auto slash = p.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return p + "_b";
  return p.substr(0, dot) + "_b" + p.substr(dot);
}

void AppState::SetCalibrationPlacement(int k) {
  if (k == placement_ || !HasPlacement(k)) return;
  placement_ = k;
  calib_.reset();  // the other placement's clicks resume from its file
  if (sim_ && options_.calibration_scene) {
    // the simulated rig shows the box where this placement stands
    auto s = MakeSim(k);
    sim_ = s.get();
    pump_.reset();
    source_ = std::move(s);
    if (options_.background_fetch) pump_ = std::make_unique<FramePump>(source_.get());
    const int f = std::max(0, frame_index_);
    frame_index_ = -1;
    Seek(f);
  }
}

const calib::RigCalibrationResult& AppState::SolveCalibration() {
  CalibrationSession& s = calibration_session();
  std::vector<calib::BoxPlacement> placements;
  for (int k = 0; k < 2; ++k) {
    if (k == placement_) {
      placements.push_back(s.AsPlacement());
      continue;
    }
    const std::string path = PlacementClicksPath(k);
    if (!HasPlacement(k) || path.empty() || !std::filesystem::exists(path)) continue;
    calib::BoxPlacement pl{PlacementBox(k), {}};
    pl.clicks = ReadClicksFile(path, static_cast<int>(pl.box.points_in_display.size()));
    placements.push_back(std::move(pl));
  }
  return s.Solve(options_.calibration_path, placements.size() > 1 ? placements : std::vector<calib::BoxPlacement>{});
}

CalibrationSession& AppState::calibration_session() {
  if (!calib_) {
    const CalibrationBox box = PlacementBox(placement_);
    std::vector<cv::Size> sizes;
    for (size_t c = 0; c < camera_names_.size(); ++c) {
      const cv::Mat& img = image(static_cast<int>(c));
      sizes.push_back(img.empty() ? cv::Size(640, 480) : img.size());
    }
    calib_ = std::make_unique<CalibrationSession>(box, display_, camera_names_, sizes, PlacementClicksPath(placement_));
  }
  return *calib_;
}

void AppState::ComputeMarks() {
  for (auto& m : marks_) m.clear();
  tips_.clear();
  if (sim_) {
    const sim::SceneState s = sim_->StateAt(frame_index_);
    for (const auto& f : s.fingers) {
      const cv::Vec3d t = f.TipPoint();
      tips_.push_back({f.id, t[0], t[1], t[2], f.YawDeg(), f.Touching()});
    }
    for (size_t c = 0; c < camera_names_.size(); ++c)
      for (const auto& v : sim_->renderer().Views(static_cast<int>(c), s)) {
        bool touching = false;
        for (const auto& f : s.fingers)
          if (f.id == v.id) touching = f.Touching();
        marks_[c].push_back({v.id, v.pixel.x, v.pixel.y, v.hidden, touching});
      }
    return;
  }
  if (!session_) return;
  for (const auto& g : session_->groundtruth)
    if (g.frame == frame_index_) tips_.push_back({g.id, g.x_mm, g.y_mm, g.z_mm, g.yaw_deg, g.touching});
  for (const auto& v : session_->groundtruth_views) {
    if (v.frame != frame_index_) continue;
    for (size_t c = 0; c < camera_names_.size(); ++c)
      if (camera_names_[c] == v.camera) {
        bool touching = false;
        for (const auto& g : session_->groundtruth)
          if (g.frame == v.frame && g.id == v.id) touching = g.touching;
        marks_[c].push_back({v.id, v.u, v.v, v.hidden, touching});
      }
  }
}

}  // namespace mt::gui
