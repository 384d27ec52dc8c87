#pragma once
// Ray-casting primitives for the simulated scenes: capsules (fingers, palms,
// arms, people), axis-aligned boxes (clutter, the calibration box, the room)
// and the glass plane. Plain geometry in double precision; mm.

#include <limits>

#include <opencv2/core.hpp>

namespace mt::sim {

constexpr double kNoHit = std::numeric_limits<double>::infinity();

struct Ray {
  cv::Vec3d origin;
  cv::Vec3d dir;  // unit
};

// A cylinder with hemispherical caps from a to b.
struct Capsule {
  cv::Vec3d a, b;
  double radius_mm = 8;
  cv::Vec3f albedo_bgr{0.45f, 0.55f, 0.8f};  // 0..1
  int owner = -1;  // which object it belongs to (hand index, or -1 for the person)
  int part = 0;    // 0 = pointing finger, 1 = fist, 2 = forearm, 3 = body, 4 = head
};

struct Aabb {
  cv::Vec3d lo, hi;
  bool Contains(const cv::Vec3d& p, double eps = 0) const {
    return p[0] >= lo[0] - eps && p[1] >= lo[1] - eps && p[2] >= lo[2] - eps && p[0] <= hi[0] + eps &&
           p[1] <= hi[1] + eps && p[2] <= hi[2] + eps;
  }
};

// Nearest t in (t_min, t_max) where the ray enters the capsule, or kNoHit.
// On a hit, *normal is the outward unit normal.
double IntersectCapsule(const Ray& ray, const Capsule& c, double t_min, double t_max, cv::Vec3d* normal);

// IntersectCapsule for many rays from one origin (a camera centre): the terms
// that depend only on the origin are computed once. Same results.
class CapsuleFromOrigin {
 public:
  CapsuleFromOrigin(const Capsule& c, const cv::Vec3d& origin);
  double Intersect(const cv::Vec3d& dir, double t_min, double t_max, cv::Vec3d* normal) const;

 private:
  const Capsule* c_;
  cv::Vec3d origin_, ba_, oa_;
  double baba_, baoa_, oaoa_, r2_, C_;
};

// Nearest entering t in (t_min, t_max) for the box seen from outside, or
// kNoHit. *normal is the face normal.
double IntersectAabb(const Ray& ray, const Aabb& box, double t_min, double t_max, cv::Vec3d* normal);

// Exit t for a ray starting inside the box (the room), with the inward normal.
double ExitAabb(const Ray& ray, const Aabb& box, cv::Vec3d* normal);

// The capsule's bounding box.
Aabb BoundsOf(const Capsule& c);

// The mirror image through the glass plane z = 0.
inline cv::Vec3d Mirror(const cv::Vec3d& p) { return {p[0], p[1], -p[2]}; }

// Schlick's approximation of Fresnel reflectance of glass (n = 1.5) for a ray
// meeting the plane with cos_incidence = |dir . normal|. At the grazing
// angles of the mirror tracker's cameras this is 0.6-0.8: the reason the
// reflection is so clear.
double FresnelGlass(double cos_incidence);

}  // namespace mt::sim
