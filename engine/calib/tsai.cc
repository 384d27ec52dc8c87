#include "engine/calib/tsai.h"

#include "engine/core/plane_fit.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>

#include <Eigen/Dense>
#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include "engine/calib/covariance.h"
#include <unsupported/Eigen/NonLinearOptimization>
#include <unsupported/Eigen/NumericalDiff>

namespace mt::calib {

void TsaiOptions::Check() const {
  if (max_iterations < 1) throw std::invalid_argument("tsai: max_iterations must be positive");
  if (focal_prior_sigma < 0 || center_prior_sigma_px < 0) throw std::invalid_argument("tsai: prior sigmas must be >= 0");
  if (focal_prior_sigma > 0 && !(focal_prior_px > 0)) throw std::invalid_argument("tsai: focal prior needs a mean");
  if (suspect_px <= 0) throw std::invalid_argument("tsai: suspect_px must be positive");
}

namespace {

// ------------------------------------------------------------------ residuals

// Undistorted sensor-plane point (Xu, Yu) of world point p: Pc = R p + T
// with Willson's R = Rz Ry Rx, then the pinhole.
template <class T>
void ProjectUndistorted(const T* a, const T* txy, const T* tz, const T* f, const double* p, T* xu, T* yu) {
  using std::cos;
  using std::sin;
  const T sa = sin(a[0]), ca = cos(a[0]), sb = sin(a[1]), cb = cos(a[1]), sg = sin(a[2]), cg = cos(a[2]);
  const T x = cb * cg * p[0] + (cg * sa * sb - ca * sg) * p[1] + (sa * sg + ca * cg * sb) * p[2] + txy[0];
  const T y = cb * sg * p[0] + (sa * sb * sg + ca * cg) * p[1] + (ca * sb * sg - cg * sa) * p[2] + txy[1];
  const T z = -sb * p[0] + cb * sa * p[1] + ca * cb * p[2] + tz[0];
  *xu = f[0] * x / z;
  *yu = f[0] * y / z;
}

// Willson's objective: undistorted sensor-plane error.
struct SensorResidual {
  double w[3], Xf, Yf, dpx, dpy;
  template <class T>
  bool operator()(const T* ang, const T* txy, const T* tz, const T* kappa, const T* f, const T* sx, const T* c,
                  T* r) const {
    T xu1, yu1;
    ProjectUndistorted(ang, txy, tz, f, w, &xu1, &yu1);
    const T xd = dpx * (Xf - c[0]) / sx[0], yd = dpy * (Yf - c[1]);
    const T k = 1.0 + kappa[0] * (xd * xd + yd * yd);
    r[0] = xu1 - xd * k;
    r[1] = yu1 - yd * k;
    return true;
  }
};

// Pixel error through the forward model: the distorted radius solved from
// ru = rd (1 + kappa1 rd^2) by Newton's method on s = rd / ru.
struct PixelResidual {
  double w[3], Xf, Yf, dpx, dpy, inv_sigma;
  template <class T>
  bool operator()(const T* ang, const T* txy, const T* tz, const T* kappa, const T* f, const T* sx, const T* c,
                  T* r) const {
    T xu, yu;
    ProjectUndistorted(ang, txy, tz, f, w, &xu, &yu);
    const T ru2 = xu * xu + yu * yu;
    T s(1.0);
    for (int i = 0; i < 12; ++i) {
      const T g = s + kappa[0] * ru2 * s * s * s - 1.0;
      const T dg = 1.0 + 3.0 * kappa[0] * ru2 * s * s;
      s = s - g / dg;
    }
    r[0] = (sx[0] * xu * s / dpx + c[0] - Xf) * inv_sigma;
    r[1] = (yu * s / dpy + c[1] - Yf) * inv_sigma;
    return true;
  }
};

// Parameter blocks of the optimisation.
struct Blocks {
  double ang[3], txy[2], tz[1], kappa[1], f[1], sx[1], c[2];
  explicit Blocks(const TsaiCamera& cam)
      : ang{cam.rx_rad, cam.ry_rad, cam.rz_rad},
        txy{cam.tx_mm, cam.ty_mm},
        tz{cam.tz_mm},
        kappa{cam.kappa1},
        f{cam.f},
        sx{cam.sx},
        c{cam.cx_px, cam.cy_px} {}
  void Store(TsaiCamera* cam) const {
    cam->rx_rad = ang[0];
    cam->ry_rad = ang[1];
    cam->rz_rad = ang[2];
    cam->tx_mm = txy[0];
    cam->ty_mm = txy[1];
    cam->tz_mm = tz[0];
    cam->kappa1 = kappa[0];
    cam->f = f[0];
    cam->sx = sx[0];
    cam->cx_px = c[0];
    cam->cy_px = c[1];
  }
};

enum Free : unsigned { kAng = 1, kTxy = 2, kTz = 4, kKappa = 8, kF = 16, kSx = 32, kC = 64 };

struct Stage {
  unsigned free;
  bool pixel_objective;
  double robust_scale;  // 0: none
  // priors (0 = none): f ~ N(focal_mean, focal_sigma), C ~ N(nominal, center_sigma)
  double focal_mean = 0, focal_sigma = 0, center_sigma = 0;
};

// A Gaussian prior on one or two parameters.
struct PriorResidual {
  double mean[2], inv_sigma;
  int n;
  template <class T>
  bool operator()(const T* p, T* r) const {
    for (int k = 0; k < 2; ++k) r[k] = k < n ? (p[k] - mean[k]) * inv_sigma : T(0.0);
    return true;
  }
};

// The least-squares problem over *b (which it refers to) with the stage's
// free blocks; the others are held constant.
std::unique_ptr<ceres::Problem> BuildProblem(const std::vector<TsaiPoint>& pts, const std::vector<cv::Point3d>& world,
                                             const TsaiCamera& constants, Blocks* bp, const Stage& st) {
  Blocks& b = *bp;
  auto problem = std::make_unique<ceres::Problem>();
  for (size_t i = 0; i < pts.size(); ++i) {
    const double w[3] = {world[i].x, world[i].y, world[i].z};
    ceres::CostFunction* cost;
    ceres::LossFunction* loss = nullptr;
    if (st.pixel_objective) {
      cost = new ceres::AutoDiffCostFunction<PixelResidual, 2, 3, 2, 1, 1, 1, 1, 2>(new PixelResidual{
          {w[0], w[1], w[2]}, pts[i].pixel.x, pts[i].pixel.y, constants.dpx(), constants.dpy(), 1.0 / pts[i].sigma_px});
      if (st.robust_scale > 0) loss = new ceres::HuberLoss(st.robust_scale);
    } else {
      cost = new ceres::AutoDiffCostFunction<SensorResidual, 2, 3, 2, 1, 1, 1, 1, 2>(
          new SensorResidual{{w[0], w[1], w[2]}, pts[i].pixel.x, pts[i].pixel.y, constants.dpx(), constants.dpy()});
    }
    problem->AddResidualBlock(cost, loss, b.ang, b.txy, b.tz, b.kappa, b.f, b.sx, b.c);
  }
  if ((st.free & kF) && st.focal_sigma > 0)
    problem->AddResidualBlock(new ceres::AutoDiffCostFunction<PriorResidual, 2, 1>(
                                  new PriorResidual{{st.focal_mean, 0}, 1.0 / st.focal_sigma, 1}),
                              nullptr, b.f);
  if ((st.free & kC) && st.center_sigma > 0)
    problem->AddResidualBlock(new ceres::AutoDiffCostFunction<PriorResidual, 2, 2>(new PriorResidual{
                                  {constants.cx_px, constants.cy_px}, 1.0 / st.center_sigma, 2}),
                              nullptr, b.c);
  const std::pair<unsigned, double*> blocks[] = {{kAng, b.ang}, {kTxy, b.txy}, {kTz, b.tz}, {kKappa, b.kappa},
                                                 {kF, b.f},     {kSx, b.sx},   {kC, b.c}};
  for (const auto& [bit, block] : blocks)
    if (!(st.free & bit)) problem->SetParameterBlockConstant(block);
  return problem;
}

// Optimises the free blocks of *b in place.
int RunStage(const std::vector<TsaiPoint>& pts, const std::vector<cv::Point3d>& world, const TsaiCamera& constants,
             Blocks* b, const Stage& st, int max_iterations, bool* converged) {
  std::unique_ptr<ceres::Problem> problem = BuildProblem(pts, world, constants, b, st);
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = max_iterations;
  // run to the minimum: stop only when nothing moves any more
  so.function_tolerance = 1e-16;
  so.parameter_tolerance = 1e-16;
  so.gradient_tolerance = 1e-20;
  so.num_threads = 1;
  ceres::Solver::Summary sum;
  ceres::Solve(so, problem.get(), &sum);
  *converged = sum.termination_type == ceres::CONVERGENCE;
  return static_cast<int>(sum.iterations.size());
}

// ------------------------------------------------------------------ closed form

// Sensor coordinates the linear steps work on: distorted, then undistorted
// by the current kappa1 guess (0 in Tsai's own derivation).
std::vector<cv::Point2d> DistortedSensor(const std::vector<TsaiPoint>& pts, const TsaiCamera& c) {
  std::vector<cv::Point2d> d;
  for (const auto& p : pts) {
    const double xd = c.dpx() * (p.pixel.x - c.cx_px) / c.sx, yd = c.dpy() * (p.pixel.y - c.cy_px);
    const double k = 1 + c.kappa1 * (xd * xd + yd * yd);
    d.emplace_back(xd * k, yd * k);
  }
  return d;
}

// Least-squares solution of M x = b, or nullopt when M is rank deficient
// (the linear steps' sign that the geometry cannot determine their unknowns).
std::optional<Eigen::VectorXd> SolveFullRank(const Eigen::MatrixXd& M, const Eigen::VectorXd& b) {
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(M);
  qr.setThreshold(1e-10);
  if (qr.rank() < M.cols()) return std::nullopt;
  return Eigen::VectorXd(qr.solve(b));
}

// f and Tz from the y equations (Tsai eq. 15), given R, Tx, Ty.
bool ApproximateFTz(const std::vector<cv::Point3d>& w, const std::vector<cv::Point2d>& d, TsaiCamera* c) {
  const cv::Matx33d R = c->R();
  Eigen::MatrixXd M(w.size(), 2);
  Eigen::VectorXd b(w.size());
  for (size_t i = 0; i < w.size(); ++i) {
    const double yi = R(1, 0) * w[i].x + R(1, 1) * w[i].y + R(1, 2) * w[i].z + c->ty_mm;
    const double wi = R(2, 0) * w[i].x + R(2, 1) * w[i].y + R(2, 2) * w[i].z;
    M(i, 0) = yi;
    M(i, 1) = -d[i].y;
    b(i) = wi * d[i].y;
  }
  const Eigen::Vector2d x = M.colPivHouseholderQr().solve(b);
  if (!x.allFinite()) return false;
  c->f = x(0);
  c->tz_mm = x(1);
  return true;
}

// The sign of Ty: the far point's camera x, y must have the signs of its
// distorted sensor coordinates (Tsai, Section III-A, step ii).
double TySign(const std::vector<cv::Point3d>& w, const std::vector<cv::Point2d>& d, const Eigen::VectorXd& U, double ty,
              bool coplanar) {
  size_t far = 0;
  for (size_t i = 1; i < d.size(); ++i)
    if (d[i].dot(d[i]) > d[far].dot(d[far])) far = i;
  double x, y;
  if (coplanar) {
    x = U(0) * ty * w[far].x + U(1) * ty * w[far].y + U(2) * ty;
    y = U(3) * ty * w[far].x + U(4) * ty * w[far].y + ty;
  } else {
    x = (U(0) * w[far].x + U(1) * w[far].y + U(2) * w[far].z + U(3)) * ty;
    y = (U(4) * w[far].x + U(5) * w[far].y + U(6) * w[far].z) * ty + ty;
  }
  return (std::signbit(x) != std::signbit(d[far].x) || std::signbit(y) != std::signbit(d[far].y)) ? -1.0 : 1.0;
}

// Flip to the other solution of the orthonormal matrix (r3, r6, r7, r8
// change sign) when f came out negative; then re-solve f and Tz.
bool FixHandedness(const std::vector<cv::Point3d>& w, const std::vector<cv::Point2d>& d, TsaiCamera* c) {
  if (!ApproximateFTz(w, d, c)) return false;
  if (c->f >= 0) return true;
  cv::Matx33d R = c->R();
  R(0, 2) = -R(0, 2);
  R(1, 2) = -R(1, 2);
  R(2, 0) = -R(2, 0);
  R(2, 1) = -R(2, 1);
  c->SetR(R);
  return ApproximateFTz(w, d, c) && c->f > 0;
}

// R from its first two rows, made orthonormal through Willson's angles.
void SetRFromRows(const cv::Vec3d& row1, const cv::Vec3d& row2, TsaiCamera* c) {
  const cv::Vec3d row3 = row1.cross(row2);
  cv::Matx33d R(row1[0], row1[1], row1[2], row2[0], row2[1], row2[2], row3[0], row3[1], row3[2]);
  c->SetR(R);
}

bool NonCoplanarInit(const std::vector<TsaiPoint>& pts, const std::vector<cv::Point3d>& w, TsaiCamera* c,
                     std::string* why, bool willson_tx) {
  c->sx = 1.0;
  std::vector<cv::Point2d> d = DistortedSensor(pts, *c);
  Eigen::MatrixXd M(pts.size(), 7);
  Eigen::VectorXd b(pts.size());
  for (size_t i = 0; i < pts.size(); ++i) {
    M.row(i) << d[i].y * w[i].x, d[i].y * w[i].y, d[i].y * w[i].z, d[i].y, -d[i].x * w[i].x, -d[i].x * w[i].y,
        -d[i].x * w[i].z;
    b(i) = d[i].x;
  }
  const std::optional<Eigen::VectorXd> solved = SolveFullRank(M, b);
  if (!solved) {
    *why = "the 3D points are (nearly) coplanar or degenerate: the non-coplanar method needs points off one plane";
    return false;
  }
  const Eigen::VectorXd& U = *solved;
  const double ty_abs = 1.0 / std::sqrt(U(4) * U(4) + U(5) * U(5) + U(6) * U(6));
  const double ty = ty_abs * TySign(w, d, U, ty_abs, false);
  c->sx = std::sqrt(U(0) * U(0) + U(1) * U(1) + U(2) * U(2)) * ty_abs;
  c->ty_mm = ty;
  // U(3) = sx Tx / Ty. Willson's code drops the 1/sx (cc.Tx = U[3] Ty); his
  // path is followed where his numbers are to be reproduced.
  c->tx_mm = willson_tx ? U(3) * ty : U(3) * ty / c->sx;
  SetRFromRows(cv::Vec3d(U(0), U(1), U(2)) * (ty / c->sx), cv::Vec3d(U(4), U(5), U(6)) * ty, c);
  d = DistortedSensor(pts, *c);
  if (!FixHandedness(w, d, c)) {
    *why = "no camera in front of the points fits them (handedness problem: check the points' order and units)";
    return false;
  }
  return true;
}

bool CoplanarInit(const std::vector<TsaiPoint>& pts, const std::vector<cv::Point3d>& w, TsaiCamera* c,
                  std::string* why) {
  const std::vector<cv::Point2d> d = DistortedSensor(pts, *c);
  Eigen::MatrixXd M(pts.size(), 5);
  Eigen::VectorXd b(pts.size());
  for (size_t i = 0; i < pts.size(); ++i) {
    M.row(i) << d[i].y * w[i].x, d[i].y * w[i].y, d[i].y, -d[i].x * w[i].x, -d[i].x * w[i].y;
    b(i) = d[i].x;
  }
  const std::optional<Eigen::VectorXd> solved = SolveFullRank(M, b);
  if (!solved) {
    *why = "the planar points are degenerate (collinear, or the camera looks along the plane)";
    return false;
  }
  const Eigen::VectorXd& U = *solved;
  // Tsai eq. (12): Ty^2 from the 2x2 submatrix C of the rotation.
  const double r1 = U(0), r2 = U(1), r4 = U(3), r5 = U(4);
  const double sr = r1 * r1 + r2 * r2 + r4 * r4 + r5 * r5;
  const double det = r1 * r5 - r4 * r2;
  double ty2;
  if (std::abs(det) > 1e-12 * sr) {
    ty2 = (sr - std::sqrt(std::max(0.0, sr * sr - 4 * det * det))) / (2 * det * det);
  } else {
    // a vanishing row or column of C
    const double row1 = r1 * r1 + r2 * r2, row2 = r4 * r4 + r5 * r5;
    const double col1 = r1 * r1 + r4 * r4, col2 = r2 * r2 + r5 * r5;
    ty2 = 1.0 / std::max({row1, row2, col1, col2});
  }
  const double ty_abs = std::sqrt(ty2);
  const double ty = ty_abs * TySign(w, d, U, ty_abs, true);
  c->ty_mm = ty;
  c->tx_mm = U(2) * ty;
  const double a1 = r1 * ty, a2 = r2 * ty, a4 = r4 * ty, a5 = r5 * ty;
  const double a3 = std::sqrt(std::max(0.0, 1 - a1 * a1 - a2 * a2));
  const double a6 = (a1 * a4 + a2 * a5 >= 0 ? -1.0 : 1.0) * std::sqrt(std::max(0.0, 1 - a4 * a4 - a5 * a5));
  SetRFromRows(cv::Vec3d(a1, a2, a3), cv::Vec3d(a4, a5, a6), c);
  if (!FixHandedness(w, d, c)) {
    *why = "no camera in front of the plane fits the points (handedness problem: check the points' order and units)";
    return false;
  }
  return true;
}

// ------------------------------------------------------------------ Willson's MINPACK path

// One lmdif residual per point, hypot of the sensor-plane error, as Willson.
struct WillsonFunctor {
  using Scalar = double;
  enum { InputsAtCompileTime = Eigen::Dynamic, ValuesAtCompileTime = Eigen::Dynamic };
  using InputType = Eigen::VectorXd;
  using ValueType = Eigen::VectorXd;
  using JacobianType = Eigen::MatrixXd;
  const std::vector<TsaiPoint>* pts;
  const std::vector<cv::Point3d>* w;
  TsaiCamera base;   // values of the parameters not being optimised
  unsigned free;     // which of angles, T, kappa, f, sx, C are in x, in that order
  int n;
  int inputs() const { return n; }
  int values() const { return static_cast<int>(pts->size()); }
  TsaiCamera Unpack(const Eigen::VectorXd& x) const {
    TsaiCamera c = base;
    int k = 0;
    if (free & kAng) {
      c.rx_rad = x(k++);
      c.ry_rad = x(k++);
      c.rz_rad = x(k++);
    }
    if (free & kTxy) {
      c.tx_mm = x(k++);
      c.ty_mm = x(k++);
    }
    if (free & kTz) c.tz_mm = x(k++);
    if (free & kKappa) c.kappa1 = x(k++);
    if (free & kF) c.f = x(k++);
    if (free & kSx) c.sx = x(k++);
    if (free & kC) {
      c.cx_px = x(k++);
      c.cy_px = x(k++);
    }
    return c;
  }
  Eigen::VectorXd Pack(const TsaiCamera& c) const {
    std::vector<double> v;
    if (free & kAng) v.insert(v.end(), {c.rx_rad, c.ry_rad, c.rz_rad});
    if (free & kTxy) v.insert(v.end(), {c.tx_mm, c.ty_mm});
    if (free & kTz) v.push_back(c.tz_mm);
    if (free & kKappa) v.push_back(c.kappa1);
    if (free & kF) v.push_back(c.f);
    if (free & kSx) v.push_back(c.sx);
    if (free & kC) v.insert(v.end(), {c.cx_px, c.cy_px});
    return Eigen::Map<Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
  }
  int operator()(const Eigen::VectorXd& x, Eigen::VectorXd& fvec) const {
    const TsaiCamera c = Unpack(x);
    const cv::Matx33d R = c.R();
    for (size_t i = 0; i < pts->size(); ++i) {
      const cv::Point3d& p = (*w)[i];
      const cv::Vec3d pc = R * cv::Vec3d(p.x, p.y, p.z) + c.T();
      const cv::Point2d u = c.Undistort((*pts)[i].pixel);
      fvec(static_cast<Eigen::Index>(i)) = std::hypot(c.f * pc[0] / pc[2] - u.x, c.f * pc[1] / pc[2] - u.y);
    }
    return 0;
  }
};

int Lmdif(const std::vector<TsaiPoint>& pts, const std::vector<cv::Point3d>& w, TsaiCamera* cam, unsigned free,
          bool* converged) {
  WillsonFunctor fn{&pts, &w, *cam, free, 0};
  Eigen::VectorXd x = fn.Pack(*cam);
  fn.n = static_cast<int>(x.size());
  // Willson's cal_main.h: ftol 1e-5, xtol 1e-7, gtol 0, maxfev 1000 n,
  // epsfcn 1e-16 (forward differences of sqrt(machine epsilon)), mode 1, factor 100.
  Eigen::NumericalDiff<WillsonFunctor> diff(fn, 1e-16);
  Eigen::LevenbergMarquardt<Eigen::NumericalDiff<WillsonFunctor>> lm(diff);
  lm.parameters.ftol = 1e-5;
  lm.parameters.xtol = 1e-7;
  lm.parameters.gtol = 0;
  lm.parameters.maxfev = 1000 * fn.n;
  lm.parameters.factor = 100;
  const Eigen::LevenbergMarquardtSpace::Status st = lm.minimize(x);
  *converged = st == Eigen::LevenbergMarquardtSpace::RelativeReductionTooSmall ||
               st == Eigen::LevenbergMarquardtSpace::RelativeErrorTooSmall ||
               st == Eigen::LevenbergMarquardtSpace::RelativeErrorAndReductionTooSmall;
  *cam = fn.Unpack(x);
  return static_cast<int>(lm.iter);
}

// ncc_compute_exact_f_and_Tz, ncc_nic_optimization, ncc_full_optimization.
int WillsonMinpackStages(const std::vector<TsaiPoint>& pts, const std::vector<cv::Point3d>& w, TsaiCamera* cam,
                         bool* converged) {
  cam->kappa1 = 0;
  int it = Lmdif(pts, w, cam, kF | kTz | kKappa, converged);
  it += Lmdif(pts, w, cam, kAng | kTxy | kTz | kKappa | kF | kSx, converged);
  it += Lmdif(pts, w, cam, kAng | kTxy | kTz | kKappa | kF | kSx | kC, converged);
  return it;
}

// ------------------------------------------------------------------ driver

// Fills the result: the camera, residuals by forward
// projection, suspects, and parameter standard deviations from the
// objective's Jacobian at the solution, scaled by the residual variance seen.
void Finish(const std::vector<TsaiPoint>& pts, const std::vector<cv::Point3d>& w, const TsaiCamera& cam,
            const TsaiOptions& o, const Stage& st, TsaiResult* res) {
  Blocks b(cam);
  std::unique_ptr<ceres::Problem> problem = BuildProblem(pts, w, cam, &b, st);
  res->camera = cam;
  double sum2 = 0, sum2_sensor = 0;
  std::vector<double> norms;
  for (size_t i = 0; i < pts.size(); ++i) {
    cv::Point2d px;
    if (!cam.Project(pts[i].world, &px)) px = cv::Point2d(NAN, NAN);
    res->residuals_px.push_back(px - pts[i].pixel);
    const double n = cv::norm(res->residuals_px.back());
    norms.push_back(std::isfinite(n) ? n : 1e9);
    sum2 += n * n;
    res->max_px = std::max(res->max_px, n);
    const cv::Vec3d pc = cam.R() * cv::Vec3d(pts[i].world.x, pts[i].world.y, pts[i].world.z) + cam.T();
    const cv::Point2d e = cv::Point2d(cam.f * pc[0] / pc[2], cam.f * pc[1] / pc[2]) - cam.Undistort(pts[i].pixel);
    sum2_sensor += e.dot(e);
  }
  res->rms_px = std::sqrt(sum2 / pts.size());
  res->rms_sensor = std::sqrt(sum2_sensor / pts.size());
  std::vector<double> sorted = norms;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double sigma_hat = sorted[sorted.size() / 2] / 1.1774;  // median of a 2D Gaussian's norm = 1.1774 sigma
  for (size_t i = 0; i < norms.size(); ++i)
    if (norms[i] > std::max(o.suspect_px, 5 * sigma_hat)) res->suspects.push_back(static_cast<int>(i));

  struct Named {
    const char* name;
    double* block;
    int index;
    unsigned bit;
  };
  const Named named[] = {{"rx_rad", b.ang, 0, kAng},     {"ry_rad", b.ang, 1, kAng}, {"rz_rad", b.ang, 2, kAng},
                         {"tx_mm", b.txy, 0, kTxy},      {"ty_mm", b.txy, 1, kTxy},  {"tz_mm", b.tz, 0, kTz},
                         {"kappa1", b.kappa, 0, kKappa}, {"f", b.f, 0, kF},          {"sx", b.sx, 0, kSx},
                         {"cx_px", b.c, 0, kC},          {"cy_px", b.c, 1, kC}};
  std::vector<double*> blocks;
  for (double* blk : {b.ang, b.txy, b.tz, b.kappa, b.f, b.sx, b.c})
    if (!problem->IsParameterBlockConstant(blk)) blocks.push_back(blk);
  // Covariance (J^T J)^-1 of the free parameters, from the Jacobian at the
  // solution, scaled by the residual variance.
  const JacobianCovariance jc = CovarianceFromJacobian(*problem, blocks);
  std::vector<const Named*> free_params;
  for (const auto& nm : named)
    if (st.free & nm.bit) free_params.push_back(&nm);
  const int n_free = static_cast<int>(free_params.size());
  const double dof = std::max(1.0, 2.0 * pts.size() - n_free);
  res->covariance = jc.covariance * (2 * jc.cost / dof);
  const bool have_cov = !jc.singular && jc.covariance.cols() == n_free;
  const std::map<std::string, double> value = {
      {"rx_rad", cam.rx_rad}, {"ry_rad", cam.ry_rad}, {"rz_rad", cam.rz_rad}, {"tx_mm", cam.tx_mm},
      {"ty_mm", cam.ty_mm},   {"tz_mm", cam.tz_mm},   {"kappa1", cam.kappa1}, {"f", cam.f},
      {"sx", cam.sx},         {"cx_px", cam.cx_px},   {"cy_px", cam.cy_px}};
  for (int k = 0; k < n_free; ++k) {
    res->param_names.push_back(free_params[k]->name);
    res->params.push_back(value.at(free_params[k]->name));
    res->stddev.push_back(have_cov ? std::sqrt(std::max(0.0, res->covariance(k, k)))
                                   : std::numeric_limits<double>::infinity());
  }
  res->ok = true;
}

// Points within tol_mm of the plane through the most points (RANSAC over
// seeded triples; exact for data that is all on one plane).
std::vector<int> DominantPlane(const std::vector<cv::Point3d>& w, double tol_mm) {
  std::vector<int> best;
  const int n = static_cast<int>(w.size());
  uint64_t state = 0x9E3779B97F4A7C15ULL;
  auto next = [&] {
    state ^= state << 13;
    state ^= state >> 7;
    state ^= state << 17;
    return static_cast<int>(state % static_cast<uint64_t>(n));
  };
  for (int trial = 0; trial < 400; ++trial) {
    const int a = next(), b = next(), c = next();
    const cv::Vec3d pa(w[a].x, w[a].y, w[a].z), pb(w[b].x, w[b].y, w[b].z), pc(w[c].x, w[c].y, w[c].z);
    cv::Vec3d nrm = (pb - pa).cross(pc - pa);
    const double len = cv::norm(nrm);
    if (len < 1e-6) continue;
    nrm /= len;
    std::vector<int> in;
    for (int i = 0; i < n; ++i)
      if (std::abs(nrm.dot(cv::Vec3d(w[i].x, w[i].y, w[i].z) - pa)) <= tol_mm) in.push_back(i);
    if (in.size() > best.size()) best = std::move(in);
  }
  return best;
}

// Coplanar initialisation from a subset on one plane, returned in the
// caller's frame.
bool CoplanarInitOnSubset(const std::vector<TsaiPoint>& pts, const std::vector<int>& subset, TsaiCamera* cam,
                          std::string* why) {
  std::vector<TsaiPoint> sub;
  std::vector<cv::Point3d> world;
  for (int i : subset) {
    sub.push_back(pts[i]);
    world.push_back(pts[i].world);
  }
  const PlaneFit plane = FitPlane(world);
  const cv::Matx33d& plane_R = plane.plane_from_world;
  const cv::Vec3d& plane_o = plane.centroid;
  std::vector<cv::Point3d> local;
  for (const auto& p : world) {
    const cv::Vec3d q = plane_R * (cv::Vec3d(p.x, p.y, p.z) - plane_o);
    local.emplace_back(q[0], q[1], 0.0);
  }
  if (!CoplanarInit(sub, local, cam, why)) return false;
  Blocks b(*cam);
  bool conv = false;
  RunStage(sub, local, *cam, &b, {kF | kTz | kKappa, false, 0}, 200, &conv);
  b.Store(cam);
  const cv::Matx33d R = cam->R() * plane_R;
  const cv::Vec3d T = cam->T() - R * plane_o;
  cam->SetR(R);
  cam->tx_mm = T[0];
  cam->ty_mm = T[1];
  cam->tz_mm = T[2];
  return true;
}

enum class Method { kAuto, kNonCoplanar, kCoplanar };

TsaiResult Solve(const std::vector<TsaiPoint>& pts, const TsaiCamera& constants, const TsaiOptions& o, Method method,
                 bool mirror_tried = false) {
  o.Check();
  TsaiResult res;
  std::vector<cv::Point3d> world;
  for (const auto& p : pts) {
    if (!std::isfinite(p.world.x) || !std::isfinite(p.world.y) || !std::isfinite(p.world.z) ||
        !std::isfinite(p.pixel.x) || !std::isfinite(p.pixel.y) || !(p.sigma_px > 0)) {
      res.reason = "non-finite point" + (p.label.empty() ? std::string() : " (" + p.label + ")");
      return res;
    }
    world.push_back(p.world);
  }
  double extent = 0;
  for (const auto& p : world) extent = std::max(extent, cv::norm(p - world[0]));
  const bool all_coplanar = FitPlane(world).rms_mm < 1e-6 * std::max(1.0, extent);
  const bool coplanar = method == Method::kCoplanar || (method == Method::kAuto && all_coplanar);
  res.coplanar = coplanar;
  const size_t min_points = coplanar ? 5 : 11;
  if (pts.size() < min_points) {
    res.reason = std::string(coplanar ? "the coplanar" : "the non-coplanar") + " method needs at least " +
                 std::to_string(min_points) + " points, got " + std::to_string(pts.size());
    return res;
  }
  if (method == Method::kNonCoplanar && all_coplanar) {
    res.reason = "the points are coplanar: the non-coplanar method needs points off one plane (use the coplanar method)";
    return res;
  }
  if (method == Method::kCoplanar && !all_coplanar) {
    res.reason = "the points are not on one plane (plane RMS " + std::to_string(FitPlane(world).rms_mm) + " mm)";
    return res;
  }

  // sx is estimable only from points off one plane, and is 1 for the square
  // pixels of any camera without a data sheet (dx = dy = 1).
  const bool sx_free = !all_coplanar && o.estimate_sx && !(constants.dx_mm == 1 && constants.dy_mm == 1 &&
                                                            constants.ncx == constants.nfx);
  const unsigned sx_bit = sx_free ? static_cast<unsigned>(kSx) : 0u;
  const unsigned c_bit = o.estimate_center ? static_cast<unsigned>(kC) : 0u;
  const unsigned all = kAng | kTxy | kTz | kKappa | kF | sx_bit | c_bit;
  const bool willson = !all_coplanar && o.solver == TsaiSolver::kWillsonMinpack;
  const bool pixel = o.objective == TsaiObjective::kImagePixels && !willson;
  const Stage final_stage{all, pixel, pixel ? o.robust_scale : 0, o.focal_prior_px, o.focal_prior_sigma,
                          o.center_prior_sigma_px};
  Stage s1{kF | kTz | kKappa, false, 0, o.focal_prior_px, 0, 0};
  Stage s2{all & ~static_cast<unsigned>(kC), false, 0, o.focal_prior_px, 0, 0};
  // the sensor-plane stages take the focal prior in their own units
  if (o.focal_prior_sigma > 0) s1.focal_sigma = s2.focal_sigma = o.focal_prior_sigma;
  TsaiCamera start = constants;
  start.kappa1 = 0;
  start.sx = 1;

  if (willson) {
    // Willson's exact path (his closed form, then his lmdif stages)
    TsaiCamera cam = start;
    if (!NonCoplanarInit(pts, world, &cam, &res.reason, true)) return res;
    res.iterations = WillsonMinpackStages(pts, world, &cam, &res.converged);
    Finish(pts, world, cam, o, {all, false, 0}, &res);
    return res;
  }

  // Every start that the data allows: the non-coplanar linear solution, and
  // the coplanar one on the plane holding most points (a box face seen
  // squarely, with its mirror image, is one plane). Each is refined with all
  // points; the lowest cost wins.
  // Strong lens distortion throws the linear steps far off; they also run on
  // pixels undistorted by a few guesses of kappa1 (as a share of the largest
  // radius seen), and each start is refined.
  double r2_max = 0;
  for (const auto& p : pts) {
    const double xd = start.dpx() * (p.pixel.x - start.cx_px), yd = start.dpy() * (p.pixel.y - start.cy_px);
    r2_max = std::max(r2_max, xd * xd + yd * yd);
  }
  std::vector<TsaiCamera> starts;
  std::string why_nc, why_cc;
  const std::vector<int> plane = all_coplanar ? [&] {
    std::vector<int> v(pts.size());
    for (size_t i = 0; i < v.size(); ++i) v[i] = static_cast<int>(i);
    return v;
  }()
                                              : DominantPlane(world, 1e-3 * std::max(1.0, extent));
  for (double share : {0.0, -0.2, 0.25, 0.5, 1.0}) {
    TsaiCamera guess = start;
    guess.kappa1 = r2_max > 0 ? share / r2_max : 0;
    if (!all_coplanar) {
      TsaiCamera c = guess;
      if (NonCoplanarInit(pts, world, &c, share == 0 ? &why_nc : &why_cc, false)) {
        c.kappa1 = guess.kappa1;
        starts.push_back(c);
      }
    }
    if (plane.size() >= 5) {
      TsaiCamera c = guess;
      std::string why;
      if (CoplanarInitOnSubset(pts, plane, &c, share == 0 ? &why_cc : &why)) starts.push_back(c);
    }
  }
  if (starts.empty()) {
    res.reason = !why_nc.empty() ? why_nc : !why_cc.empty() ? why_cc : "no plausible camera fits the points";
    return res;
  }
  double best_cost = std::numeric_limits<double>::infinity();
  TsaiCamera best;
  for (const TsaiCamera& s0 : starts) {
    TsaiCamera cam = s0;
    Blocks b(cam);
    bool conv = false;
    int it = RunStage(pts, world, cam, &b, s1, o.max_iterations, &conv);
    it += RunStage(pts, world, cam, &b, s2, o.max_iterations, &conv);
    it += RunStage(pts, world, cam, &b, final_stage, o.max_iterations, &conv);
    b.Store(&cam);
    double cost = 0;
    Blocks eval(cam);
    BuildProblem(pts, world, cam, &eval, final_stage)
        ->Evaluate(ceres::Problem::EvaluateOptions(), &cost, nullptr, nullptr, nullptr);
    if (std::isfinite(cost) && cam.f > 0 && cost < best_cost) {
      best_cost = cost;
      best = cam;
      res.iterations = it;
      res.converged = conv;
    }
  }
  if (!std::isfinite(best_cost)) {
    res.reason = "no plausible camera fits the points";
    return res;
  }
  Finish(pts, world, best, o, final_stage, &res);
  // a fit whose typical point is pixels off is not a calibration
  std::vector<double> norms;
  for (const auto& r : res.residuals_px) norms.push_back(std::isfinite(cv::norm(r)) ? cv::norm(r) : 1e9);
  std::nth_element(norms.begin(), norms.begin() + norms.size() / 2, norms.end());
  if (norms[norms.size() / 2] > 5.0) {
    res.ok = false;
    res.reason = "the points do not fit one camera (median residual " + std::to_string(norms[norms.size() / 2]) +
                 " px): check the box file and the order of the clicks";
    // A left-handed world frame fits no rotation (a DLT would absorb it):
    // say so when the mirrored points fit.
    std::vector<TsaiPoint> mirrored = pts;
    for (auto& p : mirrored) p.world.z = -p.world.z;
    if (!mirror_tried) {
      const TsaiResult m = Solve(mirrored, constants, o, method, true);
      if (m.ok)
        res.reason = "the points form a left-handed frame: they fit a camera (RMS " + std::to_string(m.rms_px) +
                     " px) only with one axis mirrored; mirror one axis of the box file (e.g. negate z)";
    }
  }
  return res;
}

}  // namespace

TsaiResult CalibrateTsaiNonCoplanar(const std::vector<TsaiPoint>& pts, const TsaiCamera& constants, const TsaiOptions& o) {
  return Solve(pts, constants, o, Method::kNonCoplanar);
}

TsaiResult CalibrateTsaiCoplanar(const std::vector<TsaiPoint>& pts, const TsaiCamera& constants, const TsaiOptions& o) {
  return Solve(pts, constants, o, Method::kCoplanar);
}

TsaiResult CalibrateTsai(const std::vector<TsaiPoint>& pts, const TsaiCamera& constants, const TsaiOptions& o) {
  return Solve(pts, constants, o, Method::kAuto);
}

}  // namespace mt::calib
