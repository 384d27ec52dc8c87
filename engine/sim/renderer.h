#pragma once
// CPU ray tracer for the simulated mirror rig. The static world (glass with
// the display's picture, bezel, table, clutter with vertical edges, a room)
// is traced once per camera, including its reflection in the glass. Each
// frame then traces only the screen rectangles that moving objects (hands,
// a passer-by) and their mirror images can cover, and adds exposure change,
// optical blur and sensor noise. Rays come from undistorting every pixel
// through the camera's own model, so the images obey its distortion exactly.

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include <optional>

#include "engine/sim/box_clicks.h"
#include "engine/sim/rig.h"
#include "engine/sim/scene.h"

namespace mt::sim {

struct RenderOptions {
  double noise_sigma_dn = 2.0;  // sensor noise, 8-bit digital numbers
  double blur_sigma_px = 0.7;   // optics; 0 = none
  int clutter_items = 7;        // boxes standing on the table around the display
  uint64_t seed = 1;
  // The calibration box standing on the display (white, a black dot at each
  // mark), for the calibration workflow; none by default.
  std::optional<SimBox> calibration_box;
  double mark_radius_mm = 3.0;
  void Check() const;
};

// Where a camera sees a fingertip, and whether it can.
struct TipView {
  int id = 0;
  cv::Point2d pixel;
  bool hidden = false;  // outside the image, behind the camera, or occluded by another object
};

class MirrorRenderer {
 public:
  MirrorRenderer(const Rig& rig, const RenderOptions& options);

  // 8-bit BGR image of the scene as camera `cam` sees it at frame `frame`
  // (frame only seeds the noise).
  cv::Mat Render(int cam, const SceneState& scene, int frame) const;

  std::vector<TipView> Views(int cam, const SceneState& scene) const;

  const Rig& rig() const { return rig_; }
  const std::vector<Aabb>& clutter() const { return clutter_; }

 private:
  struct CameraCache {
    cv::Vec3d centre;
    cv::Mat ray_dir;      // CV_32FC3 unit rays in the display frame
    cv::Mat static_bgr;   // CV_32FC3 0..1, the static world
    cv::Mat static_t;     // CV_32F distance to the first static hit
    cv::Mat glass_t;      // CV_32F distance to the glass, or <= 0 where the ray does not meet glass first
    cv::Mat emission;     // CV_32FC3 display light at the glass point
    cv::Mat reflectance;  // CV_32F Fresnel reflectance at the glass point
    cv::Mat refl_t;       // CV_32F distance along the reflected ray to the static world
    cv::Mat noise_pos, noise_neg;  // CV_8UC3 2x-size noise tables
  };

  cv::Vec3f TraceStatic(const Ray& ray, int depth, double* t_hit, double* glass_t, cv::Vec3f* emission,
                        float* reflectance, double* refl_t) const;
  // Marks, in `masks` (CV_16U, one bit per capsule), the pixels that capsule
  // `bit` (mirrored = false) or its mirror image in the glass (mirrored =
  // true) can cover: the union of projected discs along the capsule's axis,
  // conservative by a margin. Returns the rows touched.
  cv::Range MarkCoverage(int cam, const Capsule& c, bool mirrored, int bit, cv::Mat& masks) const;

  Rig rig_;
  RenderOptions options_;
  Aabb room_, table_;
  std::vector<Aabb> clutter_;
  std::vector<cv::Vec3f> clutter_albedo_;
  std::vector<CameraCache> cache_;
};

// Lambert shading of a moving object under the room's light.
cv::Vec3f ShadeCapsule(const Capsule& c, const cv::Vec3d& normal);

}  // namespace mt::sim
