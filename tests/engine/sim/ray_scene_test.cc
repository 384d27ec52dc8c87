#include "engine/sim/ray_scene.h"

#include <gtest/gtest.h>

namespace mt::sim {
namespace {

TEST(IntersectCapsule, HitsSideAndCapsWithOutwardNormals) {
  Capsule c{{0, 0, 0}, {0, 0, 100}, 10};
  cv::Vec3d n;
  // side: from +x towards the axis
  double t = IntersectCapsule(Ray{{50, 0, 50}, {-1, 0, 0}}, c, 0, kNoHit, &n);
  EXPECT_NEAR(t, 40, 1e-9);
  EXPECT_NEAR(n[0], 1, 1e-9);
  // top cap: from above along the axis
  t = IntersectCapsule(Ray{{0, 0, 200}, {0, 0, -1}}, c, 0, kNoHit, &n);
  EXPECT_NEAR(t, 90, 1e-9);
  EXPECT_NEAR(n[2], 1, 1e-9);
  // a miss, and a hit beyond t_max
  EXPECT_EQ(IntersectCapsule(Ray{{50, 0, 50}, {0, 1, 0}}, c, 0, kNoHit, nullptr), kNoHit);
  EXPECT_EQ(IntersectCapsule(Ray{{50, 0, 50}, {-1, 0, 0}}, c, 0, 30, nullptr), kNoHit);
}

TEST(IntersectAabb, EntersTheNearestFace) {
  Aabb b{{0, 0, 0}, {10, 20, 30}};
  cv::Vec3d n;
  const double t = IntersectAabb(Ray{{-5, 10, 15}, {1, 0, 0}}, b, 0, kNoHit, &n);
  EXPECT_NEAR(t, 5, 1e-12);
  EXPECT_EQ(n, cv::Vec3d(-1, 0, 0));
  EXPECT_EQ(IntersectAabb(Ray{{-5, 30, 15}, {1, 0, 0}}, b, 0, kNoHit, nullptr), kNoHit);
  const double te = ExitAabb(Ray{{5, 10, 15}, {0, 0, 1}}, b, &n);
  EXPECT_NEAR(te, 15, 1e-12);
  EXPECT_EQ(n, cv::Vec3d(0, 0, -1));
}

TEST(FresnelGlass, NormalIncidenceIsFourPercentAndGrazingIsAMirror) {
  EXPECT_NEAR(FresnelGlass(1.0), 0.04, 1e-12);
  EXPECT_GT(FresnelGlass(std::sin(4 * CV_PI / 180)), 0.6);
  EXPECT_NEAR(FresnelGlass(0.0), 1.0, 1e-12);
}

}  // namespace
}  // namespace mt::sim
