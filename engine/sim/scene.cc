#include "engine/sim/scene.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace mt::sim {

void SceneOptions::Check() const {
  if (hands < 0 || hands > 3) throw std::invalid_argument("scene: hands must be 0..3");
  if (duration_s <= 0) throw std::invalid_argument("scene: duration must be positive");
  if (finger_radius_mm < 3 || finger_radius_mm > 15) throw std::invalid_argument("scene: finger radius 3..15 mm");
  if (finger_length_mm < 30 || finger_length_mm > 120) throw std::invalid_argument("scene: finger length 30..120 mm");
}

cv::Vec3d FingerState::TipPoint() const {
  // Lowest point of the tip hemisphere; the finger points down (pitch > 0), so
  // no other point of the finger is nearer the glass.
  return tip_centre - cv::Vec3d(0, 0, radius_mm);
}

double FingerState::YawDeg() const { return std::atan2(direction[1], direction[0]) * 180 / CV_PI; }
double FingerState::PitchDeg() const { return std::asin(std::clamp(-direction[2], -1.0, 1.0)) * 180 / CV_PI; }

MirrorScene::MirrorScene(const SceneOptions& o, const DisplayGeometry& d) : options_(o), display_(d) {
  o.Check();
  std::mt19937_64 rng(o.seed * 7919 + 13);
  std::uniform_real_distribution<double> u01(0, 1);
  auto U = [&](double a, double b) { return a + (b - a) * u01(rng); };
  for (int h = 0; h < o.hands; ++h) {
    // Each hand keeps to its own strip of the display so hands do not pass
    // through each other; strips overlap a little.
    const double x0 = d.width_mm * h / o.hands + 35, x1 = d.width_mm * (h + 1) / o.hands - 35;
    const double y0 = 45, y1 = d.height_mm - 110;  // the hand comes from the user's side (y < 0)
    std::vector<Key> keys;
    double t = -U(0, 0.5);
    Key k{t, U(x0, x1), U(y0, y1), U(12, 35), 90 + U(-30, 30), U(35, 60)};
    keys.push_back(k);
    while (t < o.duration_s + 2) {
      const int move = static_cast<int>(U(0, 3));  // 0 press, 1 slide, 2 hover
      Key n = keys.back();
      if (move == 0) {  // press: down, hold, up
        n.t += U(0.5, 0.9);
        n.z = 0;
        keys.push_back(n);
        n.t += U(0.3, 0.8);
        keys.push_back(n);
        n.t += U(0.5, 0.9);
        n.z = U(10, 35);
        keys.push_back(n);
      } else if (move == 1) {  // touch down, slide, lift
        n.t += U(0.5, 0.9);
        n.z = 0;
        keys.push_back(n);
        n.t += U(0.8, 1.6);
        n.x = U(x0, x1);
        n.y = U(y0, y1);
        n.yaw_deg = std::clamp(n.yaw_deg + U(-15, 15), 55.0, 125.0);
        keys.push_back(n);
        n.t += U(0.5, 0.9);
        n.z = U(10, 35);
        keys.push_back(n);
      } else {  // hover to a new place
        n.t += U(0.8, 1.6);
        n.x = U(x0, x1);
        n.y = U(y0, y1);
        n.z = U(8, 40);
        n.yaw_deg = 90 + U(-30, 30);
        n.pitch_deg = U(35, 60);
        keys.push_back(n);
      }
      t = keys.back().t;
    }
    keys_.push_back(std::move(keys));
    skin_.push_back(cv::Vec3f(static_cast<float>(U(0.36, 0.48)), static_cast<float>(U(0.48, 0.58)),
                              static_cast<float>(U(0.72, 0.86))));
  }
}

SceneState MirrorScene::At(double time_s) const {
  SceneState s;
  s.time_s = time_s;
  s.gain = 1.0 + options_.exposure_swing * std::sin(2 * CV_PI * time_s / 7.3) +
           0.5 * options_.exposure_swing * std::sin(2 * CV_PI * time_s / 2.9 + 1.0);
  const double r = options_.finger_radius_mm, L = options_.finger_length_mm;
  for (size_t h = 0; h < keys_.size(); ++h) {
    const auto& keys = keys_[h];
    size_t i = 0;
    while (i + 2 < keys.size() && keys[i + 1].t <= time_s) ++i;
    const Key& a = keys[i];
    const Key& b = keys[i + 1];
    double w = std::clamp((time_s - a.t) / std::max(1e-9, b.t - a.t), 0.0, 1.0);
    w = w * w * (3 - 2 * w);  // smoothstep: hands ease in and out
    auto mix = [&](double p, double q) { return p + (q - p) * w; };
    const double yaw = mix(a.yaw_deg, b.yaw_deg) * CV_PI / 180;
    const double pitch = mix(a.pitch_deg, b.pitch_deg) * CV_PI / 180;
    FingerState f;
    f.id = static_cast<int>(h);
    f.radius_mm = r;
    f.direction = cv::Vec3d(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), -std::sin(pitch));
    f.tip_centre = cv::Vec3d(mix(a.x, b.x), mix(a.y, b.y), mix(a.z, b.z) + r);
    s.fingers.push_back(f);

    const cv::Vec3f skin = skin_[h];
    const cv::Vec3d knuckle = f.tip_centre - L * f.direction;
    const cv::Vec3d fwd(std::cos(yaw), std::sin(yaw), 0);
    const cv::Vec3d side(-std::sin(yaw), std::cos(yaw), 0);
    Capsule finger{knuckle, f.tip_centre, r, skin, static_cast<int>(h), 0};
    // The other fingers curled into a fist behind the knuckle, then the forearm
    // rising back towards the user.
    const cv::Vec3d fist_c = knuckle - 18.0 * fwd + cv::Vec3d(0, 0, -2);
    Capsule fist{fist_c - 20.0 * side, fist_c + 20.0 * side, 19, skin * 0.95f, static_cast<int>(h), 1};
    const cv::Vec3d wrist = fist_c - 40.0 * fwd + cv::Vec3d(0, 0, 18);
    // the forearm rises steeply: the hand is raised to point down at the glass
    Capsule arm{wrist, wrist + 230.0 * (-0.5 * fwd + cv::Vec3d(0, 0, 0.87)), 27, skin * 0.9f, static_cast<int>(h), 2};
    s.capsules.push_back(finger);
    s.capsules.push_back(fist);
    s.capsules.push_back(arm);
  }
  if (options_.person) {
    // walks to and fro far behind the top edge of the display
    const double phase = std::sin(2 * CV_PI * time_s / 11.0);
    const double x = display_.width_mm / 2 + phase * (display_.width_mm / 2 + 700);
    const double y = display_.height_mm + 1200;
    const cv::Vec3f shirt(0.55f, 0.3f, 0.2f);
    s.capsules.push_back(Capsule{{x, y, -600}, {x, y, 450}, 190, shirt, -1, 3});
    s.capsules.push_back(Capsule{{x, y, 640}, {x, y, 720}, 95, cv::Vec3f(0.45f, 0.55f, 0.75f), -1, 4});
  }
  return s;
}

}  // namespace mt::sim
