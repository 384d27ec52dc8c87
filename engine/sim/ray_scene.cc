#include "engine/sim/ray_scene.h"

#include <algorithm>
#include <cmath>

namespace mt::sim {

namespace {
// Ray against a sphere; nearest t in (t_min, t_max) or kNoHit.
double SphereT(const Ray& r, const cv::Vec3d& c, double radius, double t_min, double t_max) {
  const cv::Vec3d oc = r.origin - c;
  const double b = oc.dot(r.dir);
  const double cc = oc.dot(oc) - radius * radius;
  const double disc = b * b - cc;
  if (disc < 0) return kNoHit;
  const double s = std::sqrt(disc);
  double t = -b - s;
  if (t <= t_min) t = -b + s;
  return (t > t_min && t < t_max) ? t : kNoHit;
}
}  // namespace

double IntersectCapsule(const Ray& ray, const Capsule& c, double t_min, double t_max, cv::Vec3d* normal) {
  // The capsule lies inside the infinite cylinder around its axis, so a ray
  // that misses that cylinder misses the capsule, and where the ray enters
  // the cylinder within the segment is its first hit; otherwise only the cap
  // on that side can be hit.
  const cv::Vec3d ba = c.b - c.a;
  const cv::Vec3d oa = ray.origin - c.a;
  const double baba = ba.dot(ba);
  const double bard = ba.dot(ray.dir);
  const double baoa = ba.dot(oa);
  const double rdoa = ray.dir.dot(oa);
  const double oaoa = oa.dot(oa);
  const double r2 = c.radius_mm * c.radius_mm;
  double t = kNoHit;
  const double A = baba - bard * bard;
  if (A > 1e-12 * baba) {
    const double B = baba * rdoa - baoa * bard;
    const double C = baba * oaoa - baoa * baoa - r2 * baba;
    const double disc = B * B - A * C;
    if (disc < 0) return kNoHit;
    const double tc = (-B - std::sqrt(disc)) / A;
    const double y = baoa + tc * bard;
    if (y > 0 && y < baba) {
      t = tc;
    } else {
      t = SphereT(ray, y <= 0 ? c.a : c.b, c.radius_mm, t_min, t_max);
    }
  } else {
    // the ray runs along the axis: only the caps can be met
    t = std::min(SphereT(ray, c.a, c.radius_mm, t_min, t_max), SphereT(ray, c.b, c.radius_mm, t_min, t_max));
  }
  if (!(t > t_min && t < t_max)) return kNoHit;
  if (normal) {
    const cv::Vec3d p = ray.origin + t * ray.dir;
    const double h = std::clamp((p - c.a).dot(ba) / baba, 0.0, 1.0);
    cv::Vec3d n = p - (c.a + h * ba);
    *normal = n / std::max(1e-12, cv::norm(n));
  }
  return t;
}

CapsuleFromOrigin::CapsuleFromOrigin(const Capsule& c, const cv::Vec3d& origin)
    : c_(&c), origin_(origin), ba_(c.b - c.a), oa_(origin - c.a) {
  baba_ = ba_.dot(ba_);
  baoa_ = ba_.dot(oa_);
  oaoa_ = oa_.dot(oa_);
  r2_ = c.radius_mm * c.radius_mm;
  C_ = baba_ * oaoa_ - baoa_ * baoa_ - r2_ * baba_;
}

double CapsuleFromOrigin::Intersect(const cv::Vec3d& dir, double t_min, double t_max, cv::Vec3d* normal) const {
  const double bard = ba_.dot(dir);
  const double A = baba_ - bard * bard;
  if (A <= 1e-12 * baba_) return IntersectCapsule(Ray{origin_, dir}, *c_, t_min, t_max, normal);
  const double B = baba_ * oa_.dot(dir) - baoa_ * bard;
  const double disc = B * B - A * C_;
  if (disc < 0) return kNoHit;
  const double tc = (-B - std::sqrt(disc)) / A;
  const double y = baoa_ + tc * bard;
  if (y <= 0 || y >= baba_) return IntersectCapsule(Ray{origin_, dir}, *c_, t_min, t_max, normal);
  if (!(tc > t_min && tc < t_max)) return kNoHit;
  if (normal) {
    const cv::Vec3d p = origin_ + tc * dir;
    cv::Vec3d n = p - (c_->a + (y / baba_) * ba_);
    *normal = n / std::max(1e-12, cv::norm(n));
  }
  return tc;
}

double IntersectAabb(const Ray& ray, const Aabb& box, double t_min, double t_max, cv::Vec3d* normal) {
  double t0 = t_min, t1 = t_max;
  int axis = -1;
  double sign = 0;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(ray.dir[k]) < 1e-15) {
      if (ray.origin[k] < box.lo[k] || ray.origin[k] > box.hi[k]) return kNoHit;
      continue;
    }
    const double inv = 1.0 / ray.dir[k];
    double tn = (box.lo[k] - ray.origin[k]) * inv;
    double tf = (box.hi[k] - ray.origin[k]) * inv;
    double s = -1;
    if (tn > tf) {
      std::swap(tn, tf);
      s = 1;
    }
    if (tn > t0) {
      t0 = tn;
      axis = k;
      sign = s;
    }
    t1 = std::min(t1, tf);
    if (t0 > t1) return kNoHit;
  }
  if (axis < 0) return kNoHit;  // started inside
  if (normal) {
    *normal = cv::Vec3d(0, 0, 0);
    (*normal)[axis] = sign;
  }
  return t0;
}

double ExitAabb(const Ray& ray, const Aabb& box, cv::Vec3d* normal) {
  double t1 = kNoHit;
  int axis = 0;
  double sign = 1;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(ray.dir[k]) < 1e-15) continue;
    const double bound = ray.dir[k] > 0 ? box.hi[k] : box.lo[k];
    const double t = (bound - ray.origin[k]) / ray.dir[k];
    if (t < t1) {
      t1 = t;
      axis = k;
      sign = ray.dir[k] > 0 ? -1 : 1;
    }
  }
  if (normal) {
    *normal = cv::Vec3d(0, 0, 0);
    (*normal)[axis] = sign;
  }
  return t1;
}

Aabb BoundsOf(const Capsule& c) {
  Aabb b;
  for (int k = 0; k < 3; ++k) {
    b.lo[k] = std::min(c.a[k], c.b[k]) - c.radius_mm;
    b.hi[k] = std::max(c.a[k], c.b[k]) + c.radius_mm;
  }
  return b;
}

double FresnelGlass(double cos_incidence) {
  constexpr double kR0 = 0.04;  // ((1.5 - 1) / (1.5 + 1))^2
  const double m = 1.0 - std::clamp(cos_incidence, 0.0, 1.0);
  return kR0 + (1 - kR0) * m * m * m * m * m;
}

}  // namespace mt::sim
