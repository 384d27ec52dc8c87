#include "engine/sim/renderer.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace mt::sim {

namespace {
const cv::Vec3d kLight = cv::normalize(cv::Vec3d(0.3, -0.5, 1.0));

double Fract(double v) { return v - std::floor(v); }

// The display's picture: a dark desktop with a few windows.
cv::Vec3f DisplayEmission(double x, double y, const DisplayGeometry& d) {
  const double u = x / d.width_mm, v = y / d.height_mm;
  cv::Vec3f c(static_cast<float>(0.16 + 0.06 * v), static_cast<float>(0.10 + 0.03 * u), 0.06f);
  struct Win {
    double u0, v0, u1, v1;
  };
  static const Win wins[] = {{0.08, 0.45, 0.42, 0.88}, {0.55, 0.15, 0.92, 0.62}, {0.3, 0.08, 0.5, 0.3}};
  for (const auto& w : wins) {
    if (u > w.u0 && u < w.u1 && v > w.v0 && v < w.v1) {
      c = (v > w.v1 - 0.05) ? cv::Vec3f(0.45f, 0.3f, 0.2f) : cv::Vec3f(0.3f, 0.3f, 0.3f);
    }
  }
  return c;
}

cv::Vec3f Lambert(const cv::Vec3f& albedo, const cv::Vec3d& n) {
  const float k = static_cast<float>(0.35 + 0.65 * std::max(0.0, n.dot(kLight)));
  return albedo * k;
}
}  // namespace

void RenderOptions::Check() const {
  if (noise_sigma_dn < 0 || noise_sigma_dn > 30) throw std::invalid_argument("render: noise 0..30 DN");
  if (blur_sigma_px < 0 || blur_sigma_px > 5) throw std::invalid_argument("render: blur 0..5 px");
  if (clutter_items < 0 || clutter_items > 40) throw std::invalid_argument("render: clutter 0..40 items");
}

cv::Vec3f ShadeCapsule(const Capsule& c, const cv::Vec3d& normal) { return Lambert(c.albedo_bgr, normal); }

MirrorRenderer::MirrorRenderer(const Rig& rig, const RenderOptions& options) : rig_(rig), options_(options) {
  options.Check();
  const double W = rig.display.width_mm, H = rig.display.height_mm;
  room_ = Aabb{{-2200, -2200, -760}, {W + 2200, H + 2200, 2300}};
  table_ = Aabb{{-750, -600, -760}, {W + 750, H + 750, 0}};

  // Clutter: boxes on the table outside the display, placed where no camera
  // looks across the display through them.
  std::mt19937_64 rng(options.seed * 31 + 7);
  std::uniform_real_distribution<double> u01(0, 1);
  int tries = 0;
  while (static_cast<int>(clutter_.size()) < options.clutter_items && tries++ < 2000) {
    const double bw = 30 + 90 * u01(rng), bd = 30 + 90 * u01(rng), bh = 60 + 260 * u01(rng);
    const double x = -650 + (W + 1300) * u01(rng), y = -500 + (H + 1150) * u01(rng);
    Aabb b{{x, y, 0}, {x + bw, y + bd, bh}};
    // keep 220 mm clear of the display and of the cameras
    if (x + bw > -220 && x < W + 220 && y + bd > -220 && y < H + 220) continue;
    bool blocks = false;
    for (const auto& cam : rig.cameras) {
      const cv::Vec3d c = cam.CenterInDisplay();
      if (c[0] > x - 150 && c[0] < x + bw + 150 && c[1] > y - 150 && c[1] < y + bd + 150) blocks = true;
      for (int gx = 0; gx <= 4 && !blocks; ++gx)
        for (int gy = 0; gy <= 4 && !blocks; ++gy)
          for (double z : {0.0, 120.0}) {
            const cv::Vec3d p(W * gx / 4, H * gy / 4, z);
            Ray r{c, cv::normalize(p - c)};
            if (IntersectAabb(r, b, 0, cv::norm(p - c), nullptr) != kNoHit) blocks = true;
          }
    }
    if (blocks) continue;
    clutter_.push_back(b);
    clutter_albedo_.push_back(cv::Vec3f(static_cast<float>(0.15 + 0.7 * u01(rng)), static_cast<float>(0.15 + 0.7 * u01(rng)),
                                        static_cast<float>(0.15 + 0.7 * u01(rng))));
  }

  // Per-camera static images.
  for (size_t ci = 0; ci < rig.cameras.size(); ++ci) {
    const CameraModel& cam = rig.cameras[ci];
    CameraCache cc;
    cc.centre = cam.CenterInDisplay();
    const int w = cam.image_size.width, h = cam.image_size.height;
    std::vector<cv::Point2d> px;
    px.reserve(static_cast<size_t>(w) * h);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) px.emplace_back(x, y);
    std::vector<cv::Point2d> norm;
    cv::undistortPoints(px, norm, cam.camera_matrix, cam.distortion, cv::noArray(), cv::noArray(),
                        cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 40, 1e-10));
    cc.ray_dir.create(h, w, CV_32FC3);
    cc.static_bgr.create(h, w, CV_32FC3);
    cc.static_t.create(h, w, CV_32F);
    cc.glass_t.create(h, w, CV_32F);
    cc.emission.create(h, w, CV_32FC3);
    cc.reflectance.create(h, w, CV_32F);
    cc.refl_t.create(h, w, CV_32F);
    const cv::Matx33d Rt = cam.cam_from_display_R.t();
    cv::parallel_for_(cv::Range(0, h), [&](const cv::Range& rows) {
      for (int y = rows.start; y < rows.end; ++y) {
        for (int x = 0; x < w; ++x) {
          const cv::Point2d& n = norm[static_cast<size_t>(y) * w + x];
          cv::Vec3d d = Rt * cv::Vec3d(n.x, n.y, 1.0);
          d /= cv::norm(d);
          cc.ray_dir.at<cv::Vec3f>(y, x) = cv::Vec3f(d);
          double t = 0, gt = 0, rt = 0;
          cv::Vec3f em(0, 0, 0);
          float refl = 0;
          cc.static_bgr.at<cv::Vec3f>(y, x) = TraceStatic(Ray{cc.centre, d}, 0, &t, &gt, &em, &refl, &rt);
          cc.static_t.at<float>(y, x) = static_cast<float>(t);
          cc.glass_t.at<float>(y, x) = static_cast<float>(gt);
          cc.emission.at<cv::Vec3f>(y, x) = em;
          cc.reflectance.at<float>(y, x) = refl;
          cc.refl_t.at<float>(y, x) = static_cast<float>(rt);
        }
      }
    });
    // Noise tables twice the image size; each frame reads them at a seeded offset.
    cv::Mat noise(2 * h, 2 * w, CV_32FC3);
    cv::RNG rng_noise(options.seed * 1000003ULL + ci);
    rng_noise.fill(noise, cv::RNG::NORMAL, 0.0, options.noise_sigma_dn);
    cv::Mat pos = cv::max(noise, 0.0), neg = cv::max(-noise, 0.0);
    pos.convertTo(cc.noise_pos, CV_8UC3);
    neg.convertTo(cc.noise_neg, CV_8UC3);
    cache_.push_back(std::move(cc));
  }
}

cv::Vec3f MirrorRenderer::TraceStatic(const Ray& ray, int depth, double* t_hit, double* glass_t, cv::Vec3f* emission,
                                      float* reflectance, double* refl_t) const {
  const DisplayGeometry& d = rig_.display;
  cv::Vec3d n_room;
  double t = ExitAabb(ray, room_, &n_room);
  int what = 0;  // 0 room, 1 table, 2+ clutter
  cv::Vec3d n = n_room, n_tmp;
  double tt = IntersectAabb(ray, table_, 1e-6, t, &n_tmp);
  if (tt < t) {
    t = tt;
    n = n_tmp;
    what = 1;
  }
  for (size_t i = 0; i < clutter_.size(); ++i) {
    tt = IntersectAabb(ray, clutter_[i], 1e-6, t, &n_tmp);
    if (tt < t) {
      t = tt;
      n = n_tmp;
      what = 2 + static_cast<int>(i);
    }
  }
  bool on_box = false;
  if (const auto& box = options_.calibration_box) {
    // The box in its own frame (turned by yaw about its centre): same ray parameter.
    const cv::Vec3d o = box->ToBoxFrame(ray.origin);
    const Ray local{o, box->ToBoxFrame(ray.origin + ray.dir) - o};
    tt = IntersectAabb(local, box->solid, 1e-6, t, &n_tmp);
    if (tt < t) {
      t = tt;
      const double a = box->yaw_deg * CV_PI / 180;
      n = cv::Vec3d(std::cos(a) * n_tmp[0] - std::sin(a) * n_tmp[1], std::sin(a) * n_tmp[0] + std::cos(a) * n_tmp[1], n_tmp[2]);
      on_box = true;
    }
  }
  *t_hit = t;
  if (glass_t) *glass_t = -1;
  const cv::Vec3d p = ray.origin + t * ray.dir;
  if (on_box) {
    // White card with a black dot at each mark.
    const double r2 = options_.mark_radius_mm * options_.mark_radius_mm;
    for (const auto& m : options_.calibration_box->box.points_in_display) {
      const cv::Vec3d d = p - cv::Vec3d(m.x, m.y, m.z);
      if (d.dot(d) <= r2) return Lambert(cv::Vec3f(0.04f, 0.04f, 0.04f), n);
    }
    return Lambert(cv::Vec3f(0.85f, 0.85f, 0.82f), n);
  }
  if (what == 0) {
    // Walls: plaster with shelves, doors and posters give long vertical edges.
    cv::Vec3f c(0.55f, 0.6f, 0.62f);
    if (n[2] > 0.5) c = cv::Vec3f(0.25f, 0.3f, 0.35f);       // floor
    else if (n[2] < -0.5) c = cv::Vec3f(0.8f, 0.8f, 0.8f);   // ceiling
    else {
      const double along = std::abs(n[0]) > 0.5 ? p[1] : p[0];
      const double k = Fract(along / 700.0);
      if (k < 0.18 && p[2] < 1400) c = cv::Vec3f(0.2f, 0.3f, 0.45f);        // shelves
      else if (k > 0.55 && k < 0.7 && p[2] > 300 && p[2] < 900) c = cv::Vec3f(0.7f, 0.5f, 0.3f);  // posters
      if (Fract(along / 140.0) < 0.06 && p[2] < 1400 && k < 0.18) c *= 0.5f;  // book spines
    }
    return Lambert(c, n) * 0.9f;
  }
  if (what >= 2) return Lambert(clutter_albedo_[what - 2], n);
  // The table top (z = 0): glass over the display, a bezel around it, wood beyond.
  if (d.Contains(p[0], p[1])) {
    if (depth > 0) return cv::Vec3f(0.1f, 0.1f, 0.1f);
    const cv::Vec3f em = DisplayEmission(p[0], p[1], d);
    const float R = static_cast<float>(FresnelGlass(std::abs(ray.dir[2])));
    Ray refl{p, cv::Vec3d(ray.dir[0], ray.dir[1], -ray.dir[2])};
    double rt = 0;
    const cv::Vec3f mirrored = TraceStatic(refl, 1, &rt, nullptr, nullptr, nullptr, nullptr);
    if (glass_t) {
      *glass_t = t;
      *emission = em;
      *reflectance = R;
      *refl_t = rt;
    }
    return em * (1 - R) + mirrored * R;
  }
  if (d.Contains(p[0], p[1], 18.0)) return Lambert(cv::Vec3f(0.07f, 0.07f, 0.08f), n);  // bezel
  const float grain = static_cast<float>(0.9 + 0.1 * std::sin(p[0] / 9.0 + std::sin(p[1] / 40.0)));
  return Lambert(cv::Vec3f(0.22f, 0.35f, 0.5f) * grain, n);
}

cv::Range MirrorRenderer::MarkCoverage(int cam, const Capsule& c, bool mirrored, int bit, cv::Mat& masks) const {
  const CameraModel& m = rig_.cameras[cam];
  const int w = m.image_size.width, h = m.image_size.height;
  const uint16_t flag = static_cast<uint16_t>(1u << bit);
  cv::Vec3d a = c.a, b = c.b;
  if (mirrored) {
    a = Mirror(a);
    b = Mirror(b);
  }
  // Spheres of radius 1.03 r every r/2 along the axis cover the capsule; the
  // discs they project to, widened by 15% and 3 px for distortion and
  // rounding, cover its image.
  // Clip the axis to where it is safely in front of the camera. What lies
  // nearer can cover any part of the image: then mark everything.
  const double z_min = c.radius_mm * 1.5 + 5;
  auto depth = [&](const cv::Vec3d& p) { return m.ToCamera(cv::Point3d(p[0], p[1], p[2]))[2]; };
  const double za = depth(a), zb = depth(b);
  if (za < z_min && zb < z_min) {
    if (za > -c.radius_mm || zb > -c.radius_mm) {  // beside the camera
      masks.forEach<uint16_t>([flag](uint16_t& v, const int*) { v |= flag; });
      return cv::Range(0, h);
    }
    return cv::Range(0, 0);  // wholly behind it
  }
  if (za < z_min || zb < z_min) {
    if (std::min(za, zb) > -c.radius_mm) {
      masks.forEach<uint16_t>([flag](uint16_t& v, const int*) { v |= flag; });
      return cv::Range(0, h);
    }
    // the part behind the camera plane is invisible; keep the front part
    const double t = (z_min - za) / (zb - za);
    if (za < z_min) a = a + t * (b - a);
    else b = a + t * (b - a);
  }
  const double len = cv::norm(b - a);
  const int n = static_cast<int>(std::ceil(len / (0.5 * c.radius_mm))) + 1;
  std::vector<cv::Point3d> centres;
  std::vector<double> radius_px;
  const double f = std::max(m.camera_matrix(0, 0), m.camera_matrix(1, 1));
  for (int k = 0; k < n; ++k) {
    const cv::Vec3d p = a + (n == 1 ? 0.0 : static_cast<double>(k) / (n - 1)) * (b - a);
    centres.emplace_back(p[0], p[1], p[2]);
    radius_px.push_back(f * c.radius_mm * 1.03 / std::max(depth(p), z_min) * 1.15 + 3);
  }
  const std::vector<cv::Point2d> px = m.Project(centres);
  int y_lo = h, y_hi = 0;
  for (size_t k = 0; k < px.size(); ++k) {
    const double r = radius_px[k];
    const int y0 = std::max(0, static_cast<int>(std::floor(px[k].y - r)));
    const int y1 = std::min(h - 1, static_cast<int>(std::ceil(px[k].y + r)));
    for (int y = y0; y <= y1; ++y) {
      const double dy = y - px[k].y;
      const double half = std::sqrt(std::max(0.0, r * r - dy * dy));
      const int x0 = std::max(0, static_cast<int>(std::floor(px[k].x - half)));
      const int x1 = std::min(w - 1, static_cast<int>(std::ceil(px[k].x + half)));
      uint16_t* row = masks.ptr<uint16_t>(y);
      for (int x = x0; x <= x1; ++x) row[x] |= flag;
    }
    if (y0 <= y1) {
      y_lo = std::min(y_lo, y0);
      y_hi = std::max(y_hi, y1 + 1);
    }
  }
  return y_lo < y_hi ? cv::Range(y_lo, y_hi) : cv::Range(0, 0);
}

cv::Mat MirrorRenderer::Render(int cam, const SceneState& scene, int frame) const {
  const CameraCache& cc = cache_[cam];
  cv::Mat img = cc.static_bgr.clone();
  const int w = img.cols, h = img.rows;
  const size_t n = std::min<size_t>(scene.capsules.size(), 16);  // one mask bit each
  // Which capsules each pixel's ray, and its reflection, may meet.
  cv::Mat direct = cv::Mat::zeros(h, w, CV_16U), mirrored = cv::Mat::zeros(h, w, CV_16U);
  int y_lo = h, y_hi = 0;
  for (size_t i = 0; i < n; ++i) {
    for (int mirror = 0; mirror < 2; ++mirror) {
      const cv::Range r = MarkCoverage(cam, scene.capsules[i], mirror != 0, static_cast<int>(i), mirror ? mirrored : direct);
      if (r.start < r.end) {
        y_lo = std::min(y_lo, r.start);
        y_hi = std::max(y_hi, r.end);
      }
    }
  }
  std::vector<CapsuleFromOrigin> from_camera;
  for (size_t i = 0; i < n; ++i) from_camera.emplace_back(scene.capsules[i], cc.centre);
  for (int y = y_lo; y < y_hi; ++y) {
    const uint16_t* dm = direct.ptr<uint16_t>(y);
    const uint16_t* mm = mirrored.ptr<uint16_t>(y);
    const cv::Vec3f* dirs = cc.ray_dir.ptr<cv::Vec3f>(y);
    cv::Vec3f* out_row = img.ptr<cv::Vec3f>(y);
    const float* static_t = cc.static_t.ptr<float>(y);
    const float* glass_t = cc.glass_t.ptr<float>(y);
    for (int x = 0; x < w; ++x) {
      if (!dm[x] && !mm[x]) continue;
      const Ray ray{cc.centre, cv::Vec3d(dirs[x])};
      double best = static_t[x];
      int hit = -1;
      cv::Vec3d nrm, nt;
      for (uint16_t bits = dm[x]; bits; bits &= static_cast<uint16_t>(bits - 1)) {
        const int i = __builtin_ctz(bits);
        const double t = from_camera[i].Intersect(ray.dir, 1e-3, best, &nt);
        if (t < best) {
          best = t;
          hit = i;
          nrm = nt;
        }
      }
      if (hit >= 0) {
        out_row[x] = ShadeCapsule(scene.capsules[hit], nrm);
        continue;
      }
      const float gt = glass_t[x];
      if (gt <= 0 || !mm[x]) continue;
      // The glass mirrors what stands over it: follow the reflected ray.
      const Ray refl{ray.origin + static_cast<double>(gt) * ray.dir, cv::Vec3d(ray.dir[0], ray.dir[1], -ray.dir[2])};
      double rbest = cc.refl_t.at<float>(y, x);
      int rhit = -1;
      for (uint16_t bits = mm[x]; bits; bits &= static_cast<uint16_t>(bits - 1)) {
        const int i = __builtin_ctz(bits);
        const double t = IntersectCapsule(refl, scene.capsules[i], 1e-3, rbest, &nt);
        if (t < rbest) {
          rbest = t;
          rhit = i;
          nrm = nt;
        }
      }
      if (rhit >= 0) {
        const float R = cc.reflectance.at<float>(y, x);
        out_row[x] = cc.emission.at<cv::Vec3f>(y, x) * (1 - R) + ShadeCapsule(scene.capsules[rhit], nrm) * R;
      }
    }
  }
  cv::Mat out;
  img.convertTo(out, CV_8UC3, 255.0 * scene.gain);
  if (options_.blur_sigma_px > 0) cv::GaussianBlur(out, out, cv::Size(3, 3), options_.blur_sigma_px);
  if (options_.noise_sigma_dn > 0) {
    // a cheap deterministic hash of (frame, camera) picks the noise offset
    uint64_t s = (static_cast<uint64_t>(frame) + 1) * 0x9E3779B97F4A7C15ULL ^ (static_cast<uint64_t>(cam) << 32);
    s ^= s >> 29;
    const int ox = static_cast<int>(s % static_cast<uint64_t>(w)), oy = static_cast<int>((s >> 20) % static_cast<uint64_t>(h));
    const cv::Rect roi(ox, oy, w, h);
    cv::add(out, cc.noise_pos(roi), out);
    cv::subtract(out, cc.noise_neg(roi), out);
  }
  return out;
}

std::vector<TipView> MirrorRenderer::Views(int cam, const SceneState& scene) const {
  const CameraModel& m = rig_.cameras[cam];
  const cv::Vec3d c = cache_[cam].centre;
  std::vector<TipView> out;
  for (const auto& f : scene.fingers) {
    TipView v;
    v.id = f.id;
    const cv::Vec3d tip = f.TipPoint();
    const cv::Point3d tp(tip[0], tip[1], tip[2]);
    const bool in_front = m.ToCamera(tp)[2] > 1;
    v.pixel = in_front ? m.Project(tp) : cv::Point2d(-1, -1);
    v.hidden = !in_front || !m.InImage(v.pixel);
    if (!v.hidden) {
      const double dist = cv::norm(tip - c);
      Ray r{c, (tip - c) / dist};
      for (const auto& cap : scene.capsules) {
        if (cap.owner == f.id && cap.part == 0) continue;  // the finger itself
        if (IntersectCapsule(r, cap, 1e-3, dist - 0.5, nullptr) != kNoHit) {
          v.hidden = true;
          break;
        }
      }
    }
    out.push_back(v);
  }
  return out;
}

}  // namespace mt::sim
