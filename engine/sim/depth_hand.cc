#include "engine/sim/depth_hand.h"

#include <cmath>
#include <random>
#include <stdexcept>

namespace mt::sim {

void DepthHandOptions::Check() const {
  if (image_size.width < 64 || image_size.height < 48) throw std::invalid_argument("depth sim: image too small");
  if (near_mm < 200 || far_mm <= near_mm || far_mm > 2000) throw std::invalid_argument("depth sim: need 200 <= near < far <= 2000 mm");
  if (hfov_deg < 30 || hfov_deg > 100) throw std::invalid_argument("depth sim: hfov 30..100 deg");
}

DepthHandScene::DepthHandScene(const DepthHandOptions& o) : options_(o) {
  o.Check();
  const double fx = (o.image_size.width / 2.0) / std::tan(o.hfov_deg * CV_PI / 360);
  intr_ = {fx, fx, (o.image_size.width - 1) / 2.0, (o.image_size.height - 1) / 2.0};
  std::mt19937_64 rng(o.seed * 131 + 5);
  std::uniform_real_distribution<double> u(0, 2 * CV_PI);
  for (double& p : phase_) p = u(rng);
}

DepthHandState DepthHandScene::At(double t) const {
  const auto& o = options_;
  DepthHandState s;
  const double mid = (o.near_mm + o.far_mm) / 2, amp = (o.far_mm - o.near_mm) / 2;
  const double z = mid + amp * std::sin(2 * CV_PI * t / 6.1 + phase_[0]);
  const double roll = o.roll_deg * CV_PI / 180 * std::sin(2 * CV_PI * t / 4.3 + phase_[1]);
  const double yaw = o.yaw_deg * CV_PI / 180 * std::sin(2 * CV_PI * t / 5.7 + phase_[2]);
  // keep the hand in view: its lateral offset shrinks with nearness
  const double x = 0.12 * z * std::sin(2 * CV_PI * t / 7.9 + phase_[3]);
  const double y = 0.05 * z * std::cos(2 * CV_PI * t / 6.7 + phase_[3]) + 0.02 * z;
  const cv::Vec3d P(x, y, z);
  // Hand axes in the camera frame (y down): fingers point up = -y, rolled in
  // the image plane, then yawed about the finger axis.
  cv::Vec3d up(std::sin(roll), -std::cos(roll), 0);
  cv::Vec3d side(std::cos(roll), std::sin(roll), 0);  // towards the thumb (image right for a right palm facing the camera)
  const cv::Vec3d normal(0, 0, -1);                   // palm faces the camera
  side = side * std::cos(yaw) + normal * std::sin(yaw);
  const cv::Vec3d fwd = up.cross(side);  // completes the frame
  (void)fwd;
  s.palm_centre = P;
  const cv::Vec3f skin(0.42f, 0.52f, 0.78f);
  s.capsules.push_back(Capsule{P - 28.0 * up - 14.0 * side, P + 28.0 * up - 14.0 * side, 24, skin, 0, 1});
  s.capsules.push_back(Capsule{P - 28.0 * up + 12.0 * side, P + 24.0 * up + 12.0 * side, 24, skin, 0, 1});
  struct F {
    double base_side, base_up, angle_deg, length, radius;
  };
  // thumb, index, middle, ring, little: spread around the palm
  const F fingers[5] = {{40, -8, 58, 58, 10}, {27, 44, 14, 72, 8.5}, {8, 50, 3, 80, 8.5}, {-11, 47, -7, 74, 8}, {-29, 38, -20, 60, 7.5}};
  for (int i = 0; i < 5; ++i) {
    const F& f = fingers[i];
    const double a = f.angle_deg * CV_PI / 180;
    const cv::Vec3d dir = up * std::cos(a) + side * std::sin(a);
    const cv::Vec3d base = P + f.base_up * up + f.base_side * side;
    const cv::Vec3d end = base + (f.length - f.radius) * dir;
    s.capsules.push_back(Capsule{base, end, f.radius, skin, 0, 0});
    s.tips[i] = end + f.radius * dir;  // the finger's far end
  }
  s.capsules.push_back(Capsule{P - 40.0 * up, P - 320.0 * up + cv::Vec3d(0, 0, 80), 30, skin * 0.95f, 0, 2});
  // the person behind the hand: torso in a shirt, and the face (skin!) above
  const double body_z = z + 300;
  s.capsules.push_back(Capsule{{0, 150, body_z + 120}, {0, 900, body_z + 120}, 230, cv::Vec3f(0.25f, 0.45f, 0.3f), -1, 3});
  s.capsules.push_back(Capsule{{-40, -250, body_z + 150}, {-40, -170, body_z + 150}, 95, skin, -1, 4});
  return s;
}

void DepthHandScene::Render(const DepthHandState& s, int frame, cv::Mat* color, cv::Mat* depth) const {
  const int w = options_.image_size.width, h = options_.image_size.height;
  color->create(h, w, CV_8UC3);
  depth->create(h, w, CV_16UC1);
  cv::Mat zbuf(h, w, CV_64F);
  const cv::Vec3d light = cv::normalize(cv::Vec3d(0.3, -0.6, -1.0));
  cv::RNG rng(options_.seed * 7777 + static_cast<uint64_t>(frame));
  const double wall_z = 2600;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const cv::Vec3d d = cv::normalize(cv::Vec3d((x - intr_.cx) / intr_.fx, (y - intr_.cy) / intr_.fy, 1.0));
      const Ray r{{0, 0, 0}, d};
      double best = wall_z / d[2];
      cv::Vec3d n(0, 0, -1), nt;
      cv::Vec3f albedo(0.6f, 0.62f, 0.6f);
      for (const auto& c : s.capsules) {
        const double t = IntersectCapsule(r, c, 1e-3, best, &nt);
        if (t < best) {
          best = t;
          n = nt;
          albedo = c.albedo_bgr;
        }
      }
      const double zc = best * d[2];
      zbuf.at<double>(y, x) = zc;
      const float k = static_cast<float>(0.35 + 0.65 * std::max(0.0, n.dot(-light)));
      const cv::Vec3f c = albedo * k * 255.0f;
      color->at<cv::Vec3b>(y, x) = cv::Vec3b(cv::saturate_cast<uchar>(c[0] + rng.gaussian(2.0)),
                                              cv::saturate_cast<uchar>(c[1] + rng.gaussian(2.0)),
                                              cv::saturate_cast<uchar>(c[2] + rng.gaussian(2.0)));
    }
  }
  // Depth sensors lose pixels at depth edges and add noise that grows with distance.
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double zc = zbuf.at<double>(y, x);
      double jump = 0;
      if (x + 1 < w) jump = std::max(jump, std::abs(zbuf.at<double>(y, x + 1) - zc));
      if (y + 1 < h) jump = std::max(jump, std::abs(zbuf.at<double>(y + 1, x) - zc));
      const bool lost = (jump > 60 && rng.uniform(0.0, 1.0) < 0.35) || zc > 2500;
      const double sigma = options_.depth_noise_mm * (zc / 500) * (zc / 500);
      depth->at<uint16_t>(y, x) = lost ? 0 : cv::saturate_cast<uint16_t>(std::lround(zc + rng.gaussian(sigma)));
    }
  }
}

}  // namespace mt::sim
