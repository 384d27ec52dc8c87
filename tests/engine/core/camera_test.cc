#include "engine/core/camera.h"

#include <gtest/gtest.h>

namespace mt {
namespace {

CameraModel TestCamera() {
  CameraModel c;
  c.image_size = {640, 480};
  c.camera_matrix = cv::Matx33d(520, 0, 321.5, 0, 518, 238.2, 0, 0, 1);
  c.distortion = cv::Vec<double, 5>(-0.08, 0.02, 3e-4, -2e-4, 0);
  const cv::Vec3d eye(-60, -50, 30), target(260, 160, 0);
  c.cam_from_display_R = LookAtRotation(eye, target, {0, 0, 1});
  c.cam_from_display_t = -(c.cam_from_display_R * eye);
  return c;
}

TEST(LookAtRotation, IsARotationLookingAtTheTarget) {
  const cv::Vec3d eye(-60, -50, 30), target(260, 160, 0);
  const cv::Matx33d R = LookAtRotation(eye, target, {0, 0, 1});
  EXPECT_LT(cv::norm(R.t() * R - cv::Matx33d::eye()), 1e-12);
  EXPECT_NEAR(cv::determinant(R), 1.0, 1e-12);
  // the target lies on the optical axis, in front
  const cv::Vec3d q = R * (target - eye);
  EXPECT_NEAR(q[0], 0, 1e-9);
  EXPECT_NEAR(q[1], 0, 1e-9);
  EXPECT_GT(q[2], 0);
  // a point above the target appears higher in the image (smaller y)
  const cv::Vec3d up = R * (target + cv::Vec3d(0, 0, 50) - eye);
  EXPECT_LT(up[1], 0);
}

TEST(CameraModel, RayThroughProjectionPassesThroughThePoint) {
  const CameraModel c = TestCamera();
  for (const cv::Point3d& p : {cv::Point3d(100, 80, 0), cv::Point3d(400, 250, 35), cv::Point3d(260, 20, 12)}) {
    const cv::Point2d px = c.Project(p);
    ASSERT_TRUE(c.InImage(px));
    const cv::Vec3d d = c.RayInDisplay(px);
    const cv::Vec3d o = c.CenterInDisplay();
    const cv::Vec3d op = cv::Vec3d(p.x, p.y, p.z) - o;
    // distance of p from the ray: |op x d|; undistortion converges to ~1e-6 px
    EXPECT_LT(cv::norm(op.cross(d)), 1e-3) << p;
  }
}

TEST(CameraModel, CentreMapsToCameraOrigin) {
  const CameraModel c = TestCamera();
  const cv::Vec3d o = c.CenterInDisplay();
  EXPECT_NEAR(o[0], -60, 1e-9);
  EXPECT_NEAR(o[2], 30, 1e-9);
  EXPECT_LT(cv::norm(c.ToCamera(cv::Point3d(o[0], o[1], o[2]))), 1e-9);
}

}  // namespace
}  // namespace mt
