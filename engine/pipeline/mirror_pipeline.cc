#include "engine/pipeline/mirror_pipeline.h"

#include <chrono>
#include <future>

#include "engine/core/error.h"

namespace mt::pipeline {

namespace {
using Clock = std::chrono::steady_clock;
double Ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }
}  // namespace

MirrorPipeline::MirrorPipeline(const Calibration& cal, std::vector<std::string> cameras, MirrorPipelineOptions o)
    : cameras_(std::move(cameras)), display_(cal.display), options_(o), tracker_(o.tracker) {
  options_.correspondence.Check();
  for (const auto& name : cameras_) {
    const CameraCalibration* c = cal.Find(name);
    if (!c) throw InputError("calibration", name, "camera missing from the calibration");
    models_.push_back(c->model);
    detectors_.push_back(std::make_unique<mirror::CameraDetector>(o.detector, mirror::MirrorGeometry(c->model, display_),
                                                                  o.low_res_factor));
  }
}

MirrorPipeline::~MirrorPipeline() = default;

const mirror::DetectorStages& MirrorPipeline::stages(size_t c) const { return detectors_.at(c)->stages(); }

const MirrorFrameResult& MirrorPipeline::Process(const FrameSet& set) {
  const auto t0 = Clock::now();
  MirrorFrameResult& r = result_;
  r = MirrorFrameResult{};
  r.frame = set.index;
  r.time_s = set.time_s;
  const size_t n = cameras_.size();
  r.detections.assign(n, {});
  r.camera_errors.assign(n, "");
  auto run = [&](size_t c) {
    if (c >= set.frames.size() || !set.frames[c].ok()) {
      r.camera_errors[c] = c < set.frames.size() ? set.frames[c].error : "no frame";
      return;
    }
    r.detections[c] = detectors_[c]->Process(set.frames[c].image).detections;
  };
  if (options_.parallel && n > 1) {
    std::vector<std::future<void>> jobs;
    for (size_t c = 1; c < n; ++c) jobs.push_back(std::async(std::launch::async, run, c));
    run(0);
    for (auto& j : jobs) j.get();
  } else {
    for (size_t c = 0; c < n; ++c) run(c);
  }
  const auto t1 = Clock::now();
  Finish(r, t0, t1, &set);
  return r;
}

const MirrorFrameResult& MirrorPipeline::ProcessDetections(int frame, double time_s,
                                                          std::vector<std::vector<mirror::Detection>> detections) {
  const auto t0 = Clock::now();
  MirrorFrameResult& r = result_;
  r = MirrorFrameResult{};
  r.frame = frame;
  r.time_s = time_s;
  detections.resize(cameras_.size());
  r.detections = std::move(detections);
  r.camera_errors.assign(cameras_.size(), "");
  Finish(r, t0, Clock::now(), nullptr);
  return r;
}

void MirrorPipeline::Finish(MirrorFrameResult& r, std::chrono::steady_clock::time_point t0,
                            std::chrono::steady_clock::time_point t1, const FrameSet* set) {
  const size_t n = cameras_.size();
  std::vector<const CameraModel*> cams;
  std::vector<std::vector<stereo::ViewDetection>> views(n);
  for (size_t c = 0; c < n; ++c) {
    cams.push_back(&models_[c]);
    for (const auto& d : r.detections[c]) views[c].push_back({d.tip_px, d.yaw_deg, d.score, d.width_px});
  }
  // Where a camera's detector found nothing, its pixels still say whether a
  // finger is there: skin (the detector's own test) in the 3x3 around a
  // point, and (evidence_change_grey) not the scene behind, unchanged from
  // the camera's background: skin's colour there counts three quarters. No colour
  // image: no word (taken as a finger).
  stereo::FingerEvidence evidence;
  if (set)
    evidence = [&](int c, const cv::Point2d& px) -> double {
      if (c >= static_cast<int>(set->frames.size()) || !set->frames[c].ok()) return 1.0;
      const cv::Mat& im = set->frames[c].image;
      if (im.type() != CV_8UC3) return 1.0;
      if (!mirror::SkinNear(im, {cvRound(px.x), cvRound(px.y)}, options_.detector)) return 0.0;
      const double min_change = options_.correspondence.evidence_change_grey;
      return min_change <= 0 || detectors_[c]->ChangeNear(px) >= min_change ? 1.0 : 0.75;
    };
  r.fingertips =
      stereo::Correspond(cams, views, display_, tracker_.Predict(r.time_s), options_.correspondence, evidence);
  const auto t2 = Clock::now();
  // The tips only one camera sees (no 3D fingertip used them): their sight
  // lines can carry a track on while the other cameras miss it.
  // Each line's knuckle side is where the line through a point a little up
  // the tip's image direction lies; a lone tip within 8 px of one last frame
  // continues its run of frames.
  std::vector<track::SightLine> rays;
  lone_.resize(n);
  for (size_t c = 0; c < n; ++c) {
    std::vector<char> used(views[c].size(), 0);
    for (const auto& f : r.fingertips)
      if (f.detection[c] >= 0) used[f.detection[c]] = 1;
    const cv::Vec3d centre = models_[c].CenterInDisplay();
    std::vector<std::pair<cv::Point2d, int>> lone;
    for (size_t k = 0; k < views[c].size(); ++k) {
      if (used[k]) continue;
      const stereo::ViewDetection& d = views[c][k];
      const double a = d.yaw_deg * CV_PI / 180;
      const cv::Vec3d dir = models_[c].RayInDisplay(d.px),
                      up = models_[c].RayInDisplay(d.px - 10 * cv::Point2d(std::cos(a), std::sin(a)));
      const cv::Vec3d side = up - up.dot(dir) * dir;
      int frames = 1;
      for (const auto& [px, run] : lone_[c])
        if (cv::norm(px - d.px) <= 8) frames = std::max(frames, run + 1);
      lone.emplace_back(d.px, frames);
      const double norm = cv::norm(side);
      rays.push_back({centre, dir, norm > 1e-12 ? side / norm : cv::Vec3d(0, 0, 0), frames});
    }
    lone_[c] = std::move(lone);
  }
  r.tracks = tracker_.Update(r.time_s, r.fingertips, rays);
  r.lone_tips = std::move(rays);
  const auto t3 = Clock::now();
  r.detect_ms = Ms(t0, t1);
  r.correspond_ms = Ms(t1, t2);
  r.track_ms = Ms(t2, t3);
  r.total_ms = Ms(t0, t3);
}

}  // namespace mt::pipeline
