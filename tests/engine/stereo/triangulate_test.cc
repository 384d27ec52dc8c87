#include "engine/stereo/triangulate.h"

#include <gtest/gtest.h>

#include "engine/sim/rig.h"

namespace mt::stereo {
namespace {

TEST(Triangulate, RecoversPointsExactlyThroughTrueCameras) {
  const sim::Rig rig = sim::MakeRig(sim::RigOptions{});
  for (const cv::Point3d& p : {cv::Point3d(260, 160, 0), cv::Point3d(120, 90, 25), cv::Point3d(400, 250, 40)}) {
    std::vector<Observation> obs;
    for (const auto& c : rig.cameras) obs.push_back({&c, c.Project(p)});
    const auto t = Triangulate(obs);
    ASSERT_TRUE(t.has_value());
    EXPECT_LT(cv::norm(t->point_in_display - p), 1e-6) << p;
    EXPECT_LT(t->rms_px, 1e-6);
  }
}

TEST(Triangulate, NeedsTwoViewsThatDisagreeInDirection) {
  const sim::Rig rig = sim::MakeRig(sim::RigOptions{});
  const cv::Point3d p(260, 160, 10);
  EXPECT_FALSE(Triangulate({{&rig.cameras[0], rig.cameras[0].Project(p)}}).has_value());
  // the same camera twice: parallel rays
  EXPECT_FALSE(Triangulate({{&rig.cameras[0], rig.cameras[0].Project(p)}, {&rig.cameras[0], rig.cameras[0].Project(p)}})
                   .has_value());
}

}  // namespace
}  // namespace mt::stereo
