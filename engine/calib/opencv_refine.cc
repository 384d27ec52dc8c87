#include "engine/calib/opencv_refine.h"

#include <array>
#include <cmath>

#include <ceres/ceres.h>
#include <ceres/rotation.h>
#include <opencv2/calib3d.hpp>

#include "engine/calib/covariance.h"

namespace mt::calib {
namespace {

// Blocks: intrinsics (fx, fy, cx, cy), distortion (k1, k2, p1, p2), rotation vector, t.
struct ClickResidual {
  double w[3], u, v, inv_sigma;
  template <class T>
  bool operator()(const T* k, const T* d, const T* r, const T* t, T* res) const {
    const T pw[3] = {T(w[0]), T(w[1]), T(w[2])};
    return Project(k, d, r, t, pw, res);
  }
  // The residual of this click for the display point pw.
  template <class T>
  bool Project(const T* k, const T* d, const T* r, const T* t, const T* pw, T* res) const {
    T pc[3];
    ceres::AngleAxisRotatePoint(r, pw, pc);
    for (int i = 0; i < 3; ++i) pc[i] += t[i];
    const T x = pc[0] / pc[2], y = pc[1] / pc[2];
    const T r2 = x * x + y * y;
    const T radial = T(1.0) + d[0] * r2 + d[1] * r2 * r2;
    const T xd = x * radial + T(2.0) * d[2] * x * y + d[3] * (r2 + T(2.0) * x * x);
    const T yd = y * radial + d[2] * (r2 + T(2.0) * y * y) + T(2.0) * d[3] * x * y;
    res[0] = (k[0] * xd + k[2] - T(u)) * inv_sigma;
    res[1] = (k[1] * yd + k[3] - T(v)) * inv_sigma;
    return true;
  }
};

// A click of a point of a placement whose pose is estimated.
struct MovedClickResidual {
  ClickResidual click;
  double pivot[2];
  template <class T>
  bool operator()(const T* k, const T* d, const T* r, const T* t, const T* pose, T* res) const {
    const T c = cos(pose[2]), s = sin(pose[2]);
    const T x = T(click.w[0] - pivot[0]), y = T(click.w[1] - pivot[1]);
    const T w[3] = {T(pivot[0]) + c * x - s * y + pose[0], T(pivot[1]) + s * x + c * y + pose[1], T(click.w[2])};
    return click.Project(k, d, r, t, w, res);
  }
};

// Placed near its mark: a weak prior on a placement's pose.
struct PosePrior {
  template <class T>
  bool operator()(const T* pose, T* res) const {
    res[0] = pose[0] / 30.0;                   // mm
    res[1] = pose[1] / 30.0;
    res[2] = pose[2] / (10.0 * CV_PI / 180);   // rad
    return true;
  }
};

// The priors on the intrinsics and the extra distortion terms, one block.
struct PriorResidual {
  OpenCvRefineOptions o;
  template <class T>
  bool operator()(const T* k, const T* d, T* res) const {
    res[0] = (k[1] / k[0] - T(1.0)) / o.aspect_sigma;
    res[1] = d[1] / o.k2_sigma;
    res[2] = d[2] / o.tangential_sigma;
    res[3] = d[3] / o.tangential_sigma;
    const bool focal = o.focal_prior_sigma > 0, centre = o.center_prior_sigma_px > 0;
    res[4] = focal ? (T(0.5) * (k[0] + k[1]) - T(o.focal_prior_px)) / o.focal_prior_sigma : T(0.0);
    res[5] = centre ? (k[2] - T(o.nominal_center.x)) / o.center_prior_sigma_px : T(0.0);
    res[6] = centre ? (k[3] - T(o.nominal_center.y)) / o.center_prior_sigma_px : T(0.0);
    return true;
  }
};

// A camera's draw about the rig's means: f / width and k1.
struct SharedResidual {
  double width, inv_f_sigma, inv_k1_sigma;
  template <class T>
  bool operator()(const T* k, const T* d, const T* mean, T* res) const {
    res[0] = (T(0.5) * (k[0] + k[1]) / T(width) - mean[0]) * T(inv_f_sigma);
    res[1] = (d[0] - mean[1]) * T(inv_k1_sigma);
    return true;
  }
};

struct Blocks {
  double k[4], d[4], r[3], t[3];
};

}  // namespace

std::vector<OpenCvRefineResult> RefineOpenCvModels(const std::vector<RefineCamera>& cams,
                                                   std::vector<PlacementPose>* poses) {
  std::vector<OpenCvRefineResult> out(cams.size());
  if (cams.empty()) return out;
  std::vector<Blocks> b(cams.size());
  ceres::Problem problem;
  const OpenCvRefineOptions& shared = cams[0].options;
  const bool joint = cams.size() > 1 && shared.shared_focal_fraction > 0 && shared.shared_k1_sigma > 0;
  double mean[2] = {0, 0};
  std::vector<std::array<double, 3>> pose_blocks(poses ? poses->size() : 0);
  for (size_t k = 0; k < pose_blocks.size(); ++k)
    pose_blocks[k] = {(*poses)[k].dx_mm, (*poses)[k].dy_mm, (*poses)[k].yaw_rad};
  std::vector<char> pose_used(pose_blocks.size(), 0);
  for (size_t c = 0; c < cams.size(); ++c) {
    const CameraModel& s = cams[c].start;
    const OpenCvRefineOptions& o = cams[c].options;
    Blocks& x = b[c];
    const double k[4] = {s.camera_matrix(0, 0), s.camera_matrix(1, 1), s.camera_matrix(0, 2), s.camera_matrix(1, 2)};
    const double d[4] = {s.distortion[0], s.distortion[1], s.distortion[2], s.distortion[3]};
    std::copy(k, k + 4, x.k);
    std::copy(d, d + 4, x.d);
    cv::Vec3d rv;
    cv::Rodrigues(cv::Mat(s.cam_from_display_R), rv);
    for (int i = 0; i < 3; ++i) {
      x.r[i] = rv[i];
      x.t[i] = s.cam_from_display_t[i];
    }
    for (size_t i = 0; i < cams[c].points.size(); ++i) {
      const TsaiPoint& p = cams[c].points[i];
      const ClickResidual click{{p.world.x, p.world.y, p.world.z}, p.pixel.x, p.pixel.y, 1.0 / p.sigma_px};
      ceres::LossFunction* loss = o.robust_scale > 0 ? new ceres::HuberLoss(o.robust_scale) : nullptr;
      const int m = i < cams[c].moves_with.size() ? cams[c].moves_with[i] : -1;
      if (m >= 0 && m < static_cast<int>(pose_blocks.size())) {
        const cv::Point2d& pv = (*poses)[m].pivot;
        problem.AddResidualBlock(new ceres::AutoDiffCostFunction<MovedClickResidual, 2, 4, 4, 3, 3, 3>(
                                     new MovedClickResidual{click, {pv.x, pv.y}}),
                                 loss, x.k, x.d, x.r, x.t, pose_blocks[m].data());
        pose_used[m] = 1;
      } else {
        problem.AddResidualBlock(new ceres::AutoDiffCostFunction<ClickResidual, 2, 4, 4, 3, 3>(new ClickResidual(click)),
                                 loss, x.k, x.d, x.r, x.t);
      }
    }
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PriorResidual, 7, 4, 4>(new PriorResidual{o}), nullptr,
                             x.k, x.d);
    if (o.hold_camera)
      for (double* block : {x.k, x.d, x.r, x.t}) problem.SetParameterBlockConstant(block);
    mean[0] += 0.5 * (k[0] + k[1]) / s.image_size.width / cams.size();
    mean[1] += d[0] / cams.size();
  }
  for (size_t k = 0; k < pose_blocks.size(); ++k)
    if (pose_used[k])
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PosePrior, 3, 3>(new PosePrior), nullptr,
                               pose_blocks[k].data());
  if (joint)
    for (size_t c = 0; c < cams.size(); ++c)
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<SharedResidual, 2, 4, 4, 2>(new SharedResidual{
              static_cast<double>(cams[c].start.image_size.width), 1.0 / shared.shared_focal_fraction / mean[0],
              1.0 / shared.shared_k1_sigma}),
          nullptr, b[c].k, b[c].d, mean);
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = shared.max_iterations;
  so.function_tolerance = 1e-12;
  so.parameter_tolerance = 1e-12;
  so.gradient_tolerance = 1e-14;
  ceres::Solver::Summary sum;
  ceres::Solve(so, &problem, &sum);

  // standard deviations from the Jacobian: every free camera, the rig-wide
  // means, every estimated placement
  std::vector<double*> blocks;
  std::vector<int> camera_offset(cams.size(), -1), pose_offset(pose_blocks.size(), -1);
  int n_params = 0;
  for (size_t c = 0; c < cams.size(); ++c) {
    if (cams[c].options.hold_camera) continue;
    camera_offset[c] = n_params;
    for (double* block : {b[c].k, b[c].d, b[c].r, b[c].t}) blocks.push_back(block);
    n_params += 14;
  }
  if (joint) blocks.push_back(mean), n_params += 2;
  for (size_t k = 0; k < pose_blocks.size(); ++k)
    if (pose_used[k]) {
      pose_offset[k] = n_params;
      blocks.push_back(pose_blocks[k].data());
      n_params += 3;
    }
  const JacobianCovariance jc = CovarianceFromJacobian(problem, blocks);
  auto sd = [&](int i) { return std::sqrt(std::max(0.0, jc.covariance(i, i))); };
  for (size_t k = 0; k < pose_blocks.size(); ++k) {
    PlacementPose& pp = (*poses)[k];
    pp.dx_mm = pose_blocks[k][0];
    pp.dy_mm = pose_blocks[k][1];
    pp.yaw_rad = pose_blocks[k][2];
    if (pose_offset[k] < 0) continue;
    pp.sd_dx_mm = sd(pose_offset[k]);
    pp.sd_dy_mm = sd(pose_offset[k] + 1);
    pp.sd_yaw_rad = sd(pose_offset[k] + 2);
  }

  for (size_t c = 0; c < cams.size(); ++c) {
    OpenCvRefineResult& res = out[c];
    res.converged = sum.termination_type == ceres::CONVERGENCE;
    const Blocks& x = b[c];
    CameraModel& m = res.model;
    m = cams[c].start;
    m.camera_matrix = cv::Matx33d(x.k[0], 0, x.k[2], 0, x.k[1], x.k[3], 0, 0, 1);
    m.distortion = cv::Vec<double, 5>(x.d[0], x.d[1], x.d[2], x.d[3], 0);
    cv::Mat R;
    cv::Rodrigues(cv::Vec3d(x.r[0], x.r[1], x.r[2]), R);
    m.cam_from_display_R = cv::Matx33d(R);
    m.cam_from_display_t = cv::Vec3d(x.t[0], x.t[1], x.t[2]);
    const auto& pts = cams[c].points;
    std::vector<cv::Point3d> w;
    for (const auto& p : pts) w.push_back(p.world);
    const std::vector<cv::Point2d> px = m.Project(w);
    double s2 = 0;
    for (size_t i = 0; i < px.size(); ++i) {
      const double e = cv::norm(px[i] - pts[i].pixel);
      s2 += e * e;
      res.max_px = std::max(res.max_px, e);
    }
    res.rms_px = px.empty() ? 0 : std::sqrt(s2 / px.size());
    if (camera_offset[c] >= 0)
      for (int i = 0; i < 14; ++i) res.stddev.push_back(sd(camera_offset[c] + i));
  }
  return out;
}

}  // namespace mt::calib
