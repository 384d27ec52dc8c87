#include "engine/sim/rig.h"

#include <cmath>
#include <random>
#include <stdexcept>

namespace mt::sim {

void RigOptions::Check() const {
  if (display.width_mm <= 0 || display.height_mm <= 0) throw std::invalid_argument("rig: display size must be positive");
  if (cameras < 2 || cameras > 12) throw std::invalid_argument("rig: cameras must be 2..12");
  if (image_size.width < 64 || image_size.height < 48) throw std::invalid_argument("rig: image too small");
  if (height_mm <= 2 || height_mm > 300) throw std::invalid_argument("rig: camera height must be 2..300 mm");
  if (hfov_deg < 20 || hfov_deg > 120) throw std::invalid_argument("rig: hfov must be 20..120 deg");
}

Rig MakeRig(const RigOptions& o) {
  o.Check();
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto jit = [&](double amount) { return o.jitter * amount * u(rng); };

  Rig rig;
  rig.display = o.display;
  const double W = o.display.width_mm, H = o.display.height_mm;
  const cv::Vec3d centre(W / 2, H / 2, 0);
  // Cameras on a rounded rectangle outside the display. Three cameras go
  // bottom-left, bottom-right and top-middle (the published layout); more
  // are spread evenly by angle around the centre.
  for (int i = 0; i < o.cameras; ++i) {
    double ang;
    if (o.cameras == 3) {
      const double a3[3] = {-135, -45, 90};
      ang = a3[i];
    } else {
      ang = -135 + 360.0 * i / o.cameras;
    }
    ang = (ang + jit(6)) * CV_PI / 180;
    const double dx = std::cos(ang), dy = std::sin(ang);
    // push out from the centre until outside_mm past the display's edge
    const double tx = std::abs(dx) > 1e-9 ? (W / 2) / std::abs(dx) : 1e18;
    const double ty = std::abs(dy) > 1e-9 ? (H / 2) / std::abs(dy) : 1e18;
    const double s = std::min(tx, ty) + o.outside_mm + jit(15);
    const cv::Vec3d eye(centre[0] + s * dx, centre[1] + s * dy, o.height_mm + jit(5));
    // aim at a point on the glass beyond the centre, so the whole far half is in view
    const cv::Vec3d target(centre[0] + jit(30), centre[1] + jit(30), jit(3));
    CameraModel cam;
    cam.name = "cam" + std::to_string(i);
    cam.image_size = o.image_size;
    const double fx = (o.image_size.width / 2.0) / std::tan(o.hfov_deg * CV_PI / 360) * (1 + jit(0.04));
    const double fy = fx * (1 + jit(0.003));
    const double cx = (o.image_size.width - 1) / 2.0 + jit(8), cy = (o.image_size.height - 1) / 2.0 + jit(6);
    cam.camera_matrix = cv::Matx33d(fx, 0, cx, 0, fy, cy, 0, 0, 1);
    cam.distortion = cv::Vec<double, 5>(o.k1 * (1 + jit(0.3)), o.k2 * (1 + jit(0.3)), jit(4e-4), jit(4e-4), 0);
    // roll the camera slightly, as a hand-placed webcam would be
    const cv::Vec3d up = cv::Vec3d(jit(0.03), jit(0.03), 1.0);
    cam.cam_from_display_R = LookAtRotation(eye, target, up / cv::norm(up));
    cam.cam_from_display_t = -(cam.cam_from_display_R * eye);
    rig.cameras.push_back(cam);
  }
  return rig;
}

Calibration Rig::ToCalibration() const {
  Calibration cal;
  cal.display = display;
  for (const auto& c : cameras) {
    CameraCalibration cc;
    cc.model = c;
    cc.reprojection_rms_px = 0.0;  // exact: these are the models the frames were rendered with
    cal.cameras.push_back(cc);
  }
  return cal;
}

}  // namespace mt::sim
