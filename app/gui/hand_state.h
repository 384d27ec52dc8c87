#pragma once
// What the hand panel shows and edits: a depth source (the simulated depth
// hand, or a recorded depth session), the hand tracker running on it, a copy
// of its last result, the overlay image, and the water surface.

#include <memory>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "app/gui/water_surface.h"
#include "engine/hand/hand_tracker.h"
#include "engine/io/session.h"
#include "engine/sim/depth_hand.h"
#include "widgets/image_view.h"
#include "widgets/texture.h"

namespace mt::gui {

struct HandOverlays {
  bool depth_mask = true;   // the depth threshold's blob, tinted blue
  bool skin_mask = false;   // the skin classifier, tinted orange
  bool contour = true;      // smoothed outline
  bool polygon = false;     // Douglas-Peucker vertices
  bool tips = true;         // named tips and the palm
};

class HandState {
 public:
  // session_dir empty: the simulated depth hand (seed). Throws InputError for
  // a broken or non-depth session.
  HandState(const std::string& session_dir, uint64_t seed, bool playing = true);

  void Update(double now_s);   // playback; re-runs the tracker on a new frame
  void Seek(int index);
  void SetPlaying(bool p) { playing_ = p; }
  bool playing() const { return playing_; }
  int frame_index() const { return frame_; }
  int frame_count() const { return frames_; }
  const std::string& source_label() const { return label_; }

  // The user dragged a box over the hand: pixels inside are skin, outside the
  // background frame; the tracker uses that model from now on.
  void CalibrateSkinFromBox(const cv::Rect& box_px);
  bool skin_from_user() const { return skin_from_user_; }

  const cv::Mat& color() const { return color_; }
  const hand::HandResult& result() const { return result_; }
  const widgets::Texture& texture() const { return texture_; }
  void RefreshTexture();  // after an overlay toggle
  HandOverlays overlays;
  widgets::ImageViewState view;
  widgets::ImageView last_view;  // where the panel drew the image last (screen mapping)
  // 3D view: orbit about the palm.
  float yaw_deg = 35, pitch_deg = 20, distance_mm = 650;
  // Touch by depth: the water surface's depth (mm from the camera).
  float surface_depth_mm = 560;
  const WaterSurface& water() const { return water_; }
  int crossings() const { return crossings_; }
  cv::Point3d palm_mm() const { return palm_mm_; }
  double palm_radius_mm() const { return palm_radius_mm_; }

 private:
  void Load(int index);
  void Track();

  std::optional<sim::DepthHandScene> scene_;
  std::optional<Session> session_;
  std::string dir_, label_;
  DepthIntrinsics intr_;
  double units_mm_ = 1.0;
  std::unique_ptr<hand::HandTracker> tracker_;
  int frame_ = -1, frames_ = 0;
  double fps_ = 30;
  bool playing_;
  double next_due_s_ = -1, last_update_s_ = -1;
  cv::Mat color_, depth_;
  hand::HandResult result_;
  widgets::Texture texture_;
  bool skin_from_user_ = false;
  WaterSurface water_;
  std::array<double, 5> last_tip_z_{};
  int crossings_ = 0;
  cv::Point3d palm_mm_;
  double palm_radius_mm_ = 40;
};

}  // namespace mt::gui
