#include "app/gui/hand_state.h"

#include <algorithm>

#include <opencv2/imgproc.hpp>

#include "engine/core/error.h"

namespace mt::gui {

namespace {
// The water surface spans this much of the camera's view at its depth (mm).
constexpr double kSurfaceHalfWidthMm = 260, kSurfaceHalfHeightMm = 195;
}  // namespace

HandState::HandState(const std::string& session_dir, uint64_t seed, bool playing)
    : dir_(session_dir), playing_(playing) {
  if (session_dir.empty()) {
    sim::DepthHandOptions o;
    o.seed = seed;
    scene_.emplace(o);
    intr_ = scene_->Intrinsics();
    frames_ = static_cast<int>(o.duration_s * fps_);
    label_ = "simulated depth hand (seed " + std::to_string(seed) + ")";
  } else {
    session_ = OpenSession(session_dir);
    if (session_->info.kind != SessionKind::kDepth)
      throw InputError(session_dir + "/session.json", "kind", "expected a depth session");
    intr_ = session_->info.intrinsics;
    units_mm_ = session_->info.depth_units_mm;
    frames_ = session_->info.frames;
    fps_ = session_->info.fps > 0 ? session_->info.fps : 30;
    label_ = "depth session " + session_dir;
  }
  tracker_ = std::make_unique<hand::HandTracker>(hand::HandOptions{}, intr_, units_mm_);
}

void HandState::Load(int index) {
  if (scene_) {
    const sim::DepthHandState s = scene_->At(index / fps_);
    scene_->Render(s, index, &color_, &depth_);
  } else {
    DepthFrame f = LoadDepthFrame(dir_, index);
    color_ = f.color;
    depth_ = f.depth;
  }
}

void HandState::Seek(int index) {
  if (frames_ <= 0) return;
  index = ((index % frames_) + frames_) % frames_;
  if (index != frame_ + 1) tracker_->ResetTracks();  // a jump: no motion to smooth across
  frame_ = index;
  Load(index);
  Track();
  RefreshTexture();
}

void HandState::Track() {
  if (depth_.empty()) {
    result_ = hand::HandResult{};
    return;
  }
  result_ = tracker_->Process(color_, depth_);
  if (result_.palm_px) {
    const double z = result_.near_mm + 30;  // the palm lies a little behind the nearest surface
    palm_mm_ = {(result_.palm_px->x - intr_.cx) * z / intr_.fx, (result_.palm_px->y - intr_.cy) * z / intr_.fy, z};
    palm_radius_mm_ = result_.palm_radius_px * z / intr_.fx;
  }
  // Touch by depth: a tip going through the surface (either way) drops a ripple there.
  for (const auto& t : result_.tips) {
    const double z = t.point_mm.z, last = last_tip_z_[t.finger];
    if (last > 0 && (last - surface_depth_mm) * (z - surface_depth_mm) < 0) {
      const double x = t.point_mm.x * surface_depth_mm / z, y = t.point_mm.y * surface_depth_mm / z;
      water_.Drop(0.5 + 0.5 * x / kSurfaceHalfWidthMm, 0.5 + 0.5 * y / kSurfaceHalfHeightMm, 6.0);
      ++crossings_;
    }
    last_tip_z_[t.finger] = z;
  }
}

void HandState::Update(double now_s) {
  if (last_update_s_ >= 0) water_.Step(std::clamp(now_s - last_update_s_, 0.0, 0.1));
  last_update_s_ = now_s;
  if (!playing_) return;
  if (next_due_s_ < 0 || now_s >= next_due_s_) {
    Seek(frame_ + 1);
    next_due_s_ = (next_due_s_ < 0 ? now_s : next_due_s_) + 1.0 / fps_;
    if (now_s - next_due_s_ > 0.5) next_due_s_ = now_s;  // fell far behind: do not race to catch up
  }
}

void HandState::CalibrateSkinFromBox(const cv::Rect& box_px) {
  if (color_.empty()) return;
  const cv::Rect box = box_px & cv::Rect(0, 0, color_.cols, color_.rows);
  if (box.area() < 16) return;
  std::vector<cv::Vec3b> skin, background;
  for (int y = 0; y < color_.rows; ++y)
    for (int x = 0; x < color_.cols; ++x) (box.contains({x, y}) ? skin : background).push_back(color_.at<cv::Vec3b>(y, x));
  tracker_->SetSkinModel(hand::HistogramSkinModel(skin, background));
  skin_from_user_ = true;
  Track();
  RefreshTexture();
}

void HandState::RefreshTexture() {
  cv::Mat img;
  if (!color_.empty()) {
    img = color_.clone();
  } else if (!depth_.empty()) {
    cv::Mat d8;
    depth_.convertTo(d8, CV_8U, 255.0 / (1500.0 / units_mm_));
    cv::applyColorMap(255 - d8, img, cv::COLORMAP_BONE);
  } else {
    return;
  }
  auto tint = [&](const cv::Mat& mask, cv::Scalar colour) {
    if (mask.empty()) return;
    cv::Mat layer(img.size(), img.type(), colour);
    cv::Mat blended;
    cv::addWeighted(img, 0.6, layer, 0.4, 0, blended);
    blended.copyTo(img, mask);
  };
  if (overlays.depth_mask) tint(result_.depth_mask, cv::Scalar(255, 140, 40));
  if (overlays.skin_mask) tint(result_.skin_mask, cv::Scalar(40, 140, 255));
  texture_.Upload(img.data, img.cols, img.rows, 3, static_cast<int>(img.step));
}

}  // namespace mt::gui
