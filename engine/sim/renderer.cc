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
  *t_hit = t;
  if (glass_t) *glass_t = -1;
  const cv::Vec3d p = ray.origin + t * ray.dir;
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

cv::Rect MirrorRenderer::ScreenRect(int cam, const Capsule& c, bool mirrored) const {
  const CameraModel& m = rig_.cameras[cam];
  const cv::Rect full(0, 0, m.image_size.width, m.image_size.height);
  const Aabb b = BoundsOf(c);
  std::vector<cv::Point3d> corners;
  for (int k = 0; k < 8; ++k) {
    cv::Point3d p(k & 1 ? b.hi[0] : b.lo[0], k & 2 ? b.hi[1] : b.lo[1], k & 4 ? b.hi[2] : b.lo[2]);
    if (mirrored) p.z = -p.z;
    if (m.ToCamera(p)[2] < 5) return full;  // reaches behind the camera: trace everything
    corners.push_back(p);
  }
  // Project without distortion, then pad.
  double x0 = 1e18, y0 = 1e18, x1 = -1e18, y1 = -1e18;
  for (const auto& p : corners) {
    const cv::Vec3d q = m.ToCamera(p);
    const double u = m.camera_matrix(0, 0) * q[0] / q[2] + m.camera_matrix(0, 2);
    const double v = m.camera_matrix(1, 1) * q[1] / q[2] + m.camera_matrix(1, 2);
    x0 = std::min(x0, u);
    y0 = std::min(y0, v);
    x1 = std::max(x1, u);
    y1 = std::max(y1, v);
  }
  // Distortion moves points by a few pixels at these coefficients.
  const double pad = 0.02 * std::max(m.image_size.width, m.image_size.height) + 3;
  cv::Rect r(cv::Point(static_cast<int>(std::floor(std::max(-1e6, x0 - pad))), static_cast<int>(std::floor(std::max(-1e6, y0 - pad)))),
             cv::Point(static_cast<int>(std::ceil(std::min(1e6, x1 + pad))), static_cast<int>(std::ceil(std::min(1e6, y1 + pad)))));
  return r & full;
}

cv::Mat MirrorRenderer::Render(int cam, const SceneState& scene, int frame) const {
  const CameraCache& cc = cache_[cam];
  cv::Mat img = cc.static_bgr.clone();
  const int w = img.cols, h = img.rows;
  // rects[i] for the capsule itself, mirror_rects[i] for its image in the glass
  std::vector<cv::Rect> rects, mirror_rects, all;
  for (const auto& c : scene.capsules) {
    rects.push_back(ScreenRect(cam, c, false));
    mirror_rects.push_back(ScreenRect(cam, c, true));
  }
  all = rects;
  all.insert(all.end(), mirror_rects.begin(), mirror_rects.end());
  // Bounding spheres reject most capsules per ray with a dot and a cross product.
  struct Bound {
    cv::Vec3d centre;
    double radius2;
  };
  std::vector<Bound> bounds;
  for (const auto& c : scene.capsules) {
    const double r = 0.5 * cv::norm(c.b - c.a) + c.radius_mm + 0.5;
    bounds.push_back({0.5 * (c.a + c.b), r * r});
  }
  auto may_hit = [&](const Ray& r, size_t i) {
    const cv::Vec3d oc = bounds[i].centre - r.origin;
    const double along = oc.dot(r.dir);
    return oc.dot(oc) - along * along <= bounds[i].radius2 && (along > 0 || oc.dot(oc) <= bounds[i].radius2);
  };
  cv::Mat visited = cv::Mat::zeros(h, w, CV_8U);
  const Ray base{cc.centre, {}};
  for (const cv::Rect& r : all) {
    for (int y = r.y; y < r.y + r.height; ++y) {
      uchar* vis = visited.ptr<uchar>(y);
      const cv::Vec3f* dirs = cc.ray_dir.ptr<cv::Vec3f>(y);
      for (int x = r.x; x < r.x + r.width; ++x) {
        if (vis[x]) continue;
        vis[x] = 1;
        Ray ray = base;
        ray.dir = cv::Vec3d(dirs[x]);
        double best = cc.static_t.at<float>(y, x);
        int hit = -1;
        cv::Vec3d n, nt;
        for (size_t i = 0; i < scene.capsules.size(); ++i) {
          if (!rects[i].contains(cv::Point(x, y)) || !may_hit(ray, i)) continue;
          const double t = IntersectCapsule(ray, scene.capsules[i], 1e-3, best, &nt);
          if (t < best) {
            best = t;
            hit = static_cast<int>(i);
            n = nt;
          }
        }
        if (hit >= 0) {
          img.at<cv::Vec3f>(y, x) = ShadeCapsule(scene.capsules[hit], n);
          continue;
        }
        const float gt = cc.glass_t.at<float>(y, x);
        if (gt <= 0) continue;
        // The glass mirrors what stands over it: follow the reflected ray.
        Ray refl{ray.origin + static_cast<double>(gt) * ray.dir, cv::Vec3d(ray.dir[0], ray.dir[1], -ray.dir[2])};
        double rbest = cc.refl_t.at<float>(y, x);
        int rhit = -1;
        for (size_t i = 0; i < scene.capsules.size(); ++i) {
          if (!mirror_rects[i].contains(cv::Point(x, y)) || !may_hit(refl, i)) continue;
          const double t = IntersectCapsule(refl, scene.capsules[i], 1e-3, rbest, &nt);
          if (t < rbest) {
            rbest = t;
            rhit = static_cast<int>(i);
            n = nt;
          }
        }
        if (rhit >= 0) {
          const float R = cc.reflectance.at<float>(y, x);
          img.at<cv::Vec3f>(y, x) = cc.emission.at<cv::Vec3f>(y, x) * (1 - R) + ShadeCapsule(scene.capsules[rhit], n) * R;
        }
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
