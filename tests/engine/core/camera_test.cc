#include "engine/core/camera.h"

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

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

// The test camera with random intrinsics; every fifth without distortion,
// the others with strong distortion.
CameraModel RandomCamera(cv::RNG& rng, int index) {
  CameraModel c = TestCamera();
  c.camera_matrix = cv::Matx33d(rng.uniform(300.0, 900.0), 0, rng.uniform(280.0, 360.0), 0, rng.uniform(300.0, 900.0),
                                rng.uniform(200.0, 280.0), 0, 0, 1);
  if (index % 5 == 0)
    c.distortion = cv::Vec<double, 5>(0, 0, 0, 0, 0);
  else
    c.distortion = cv::Vec<double, 5>(rng.uniform(-0.4, 0.2), rng.uniform(-0.2, 0.2), rng.uniform(-2e-3, 2e-3),
                                      rng.uniform(-2e-3, 2e-3), rng.uniform(-0.05, 0.05));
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

// The per-point undistortion the detector uses is cv::undistortPoints'
// iteration, bit for bit, over the image and beyond it, for strong and
// zero distortion.
TEST(CameraModel, UndistortIsOpenCvsUndistortPointsExactly) {
  cv::RNG rng(3);
  long compared = 0;
  for (int cam = 0; cam < 20; ++cam) {
    const CameraModel c = RandomCamera(rng, cam);
    std::vector<cv::Point2d> px, theirs;
    for (int i = 0; i < 500; ++i) px.emplace_back(rng.uniform(-50.0, 690.0), rng.uniform(-50.0, 530.0));
    cv::undistortPoints(px, theirs, c.camera_matrix, c.distortion);
    for (size_t i = 0; i < px.size(); ++i) {
      const cv::Point2d ours = c.Undistort(px[i]);
      ASSERT_EQ(ours.x, theirs[i].x) << "camera " << cam << " pixel " << px[i];
      ASSERT_EQ(ours.y, theirs[i].y) << "camera " << cam << " pixel " << px[i];
      ++compared;
    }
  }
  EXPECT_EQ(compared, 10000);
}

// The one-point projection correspondence uses is cv::projectPoints' model
// (to rounding: OpenCV goes through a Rodrigues vector), in front of the
// camera, beside it and for zero distortion.
TEST(CameraModel, OnePointProjectionIsOpenCvsProjectPoints) {
  cv::RNG rng(5);
  for (int cam = 0; cam < 20; ++cam) {
    const CameraModel c = RandomCamera(rng, cam);
    std::vector<cv::Point3d> pts;
    for (int i = 0; i < 200; ++i) pts.emplace_back(rng.uniform(-100.0, 600.0), rng.uniform(-100.0, 400.0), rng.uniform(-10.0, 80.0));
    std::vector<cv::Point2d> theirs;
    cv::Vec3d rvec;
    cv::Rodrigues(cv::Mat(c.cam_from_display_R), rvec);
    cv::projectPoints(pts, rvec, c.cam_from_display_t, c.camera_matrix, c.distortion, theirs);
    for (size_t i = 0; i < pts.size(); ++i) {
      const cv::Point2d ours = c.Project(pts[i]);
      const double scale = 1e-9 * std::max(1.0, cv::norm(theirs[i]));
      ASSERT_NEAR(ours.x, theirs[i].x, scale) << "camera " << cam << " point " << pts[i];
      ASSERT_NEAR(ours.y, theirs[i].y, scale) << "camera " << cam << " point " << pts[i];
    }
  }
}

}  // namespace
}  // namespace mt
