#include "engine/sim/box_clicks.h"

#include <cmath>
#include <random>

namespace mt::sim {

SimBox MakeSimBox(const DisplayGeometry& display, cv::Vec3d size, cv::Point2d centre, int cols, int rows,
                  const std::string& name, double yaw_deg) {
  SimBox sb;
  sb.box = MakeFaceGridBox(display, size, centre, cols, rows, name, &sb.normals, yaw_deg);
  sb.solid = Aabb{{-size[0] / 2, -size[1] / 2, 0}, {size[0] / 2, size[1] / 2, size[2]}};
  sb.centre_xy = centre;
  sb.yaw_deg = yaw_deg;
  return sb;
}

cv::Vec3d SimBox::ToBoxFrame(const cv::Vec3d& p) const {
  const double ca = std::cos(yaw_deg * CV_PI / 180), sa = std::sin(yaw_deg * CV_PI / 180);
  const double x = p[0] - centre_xy.x, y = p[1] - centre_xy.y;
  return {ca * x + sa * y, -sa * x + ca * y, p[2]};
}

SimBox MakeSimBox48(const DisplayGeometry& display) {
  // the shipped box48 of engine/io/box_file.h
  return MakeSimBox(display, {160, 100, 60}, {display.width_mm / 2, display.height_mm / 2}, 4, 3, "box48", 22.5);
}

SimBox MakeSimBox48Second(const DisplayGeometry& display) {
  return MakeSimBox(display, {160, 100, 60}, {display.width_mm / 2 + 0.15 * display.width_mm, display.height_mm / 2 - 0.1 * display.height_mm},
                    4, 3, "box48", 22.5 + 45);
}

namespace {
bool Blocked(const cv::Vec3d& from, const cv::Vec3d& to, const SimBox& box) {
  const cv::Vec3d a = box.ToBoxFrame(from), b = box.ToBoxFrame(to);
  const double d = cv::norm(b - a);
  Ray r{a, (b - a) / d};
  return IntersectAabb(r, box.solid, 1e-6, d - 0.05, nullptr) != kNoHit;
}
}  // namespace

Clicks SimulateClicks(const Rig& rig, const SimBox& sb, const ClickOptions& o) {
  std::mt19937_64 rng(o.seed * 4099 + 17);
  std::normal_distribution<double> noise(0.0, o.noise_px);
  Clicks clicks;
  clicks.box = sb.box.name;
  const auto& pts = sb.box.points_in_display;
  for (const auto& cam : rig.cameras) {
    CameraClicks cc;
    cc.image_size = cam.image_size;
    const cv::Vec3d c = cam.CenterInDisplay();
    auto click = [&](const cv::Vec3d& p) -> MaybePoint {
      if (cam.ToCamera(cv::Point3d(p[0], p[1], p[2]))[2] < 1) return std::nullopt;
      cv::Point2d px = cam.Project(cv::Point3d(p[0], p[1], p[2]));
      if (!cam.InImage(px, o.margin_px)) return std::nullopt;
      px.x += noise(rng);
      px.y += noise(rng);
      return px;
    };
    for (size_t i = 0; i < pts.size(); ++i) {
      const cv::Vec3d p(pts[i].x, pts[i].y, pts[i].z);
      const bool faces = sb.normals[i].dot(c - p) > 1e-6;
      cc.points.push_back(faces ? click(p) : std::nullopt);
    }
    if (o.reflections) {
      for (size_t i = 0; i < pts.size(); ++i) {
        const cv::Vec3d p(pts[i].x, pts[i].y, pts[i].z);
        const cv::Vec3d q = Mirror(p);
        MaybePoint m;
        if (sb.normals[i].dot(c - q) > 1e-6 && c[2] > 0) {
          // where the ray to the mirror image crosses the glass
          const double s = c[2] / (c[2] - q[2]);
          const cv::Vec3d g = c + s * (q - c);
          const bool on_glass = rig.display.Contains(g[0], g[1], -1.0);
          const cv::Vec3d gb = sb.ToBoxFrame(g);
          const bool under_box = gb[0] > sb.solid.lo[0] && gb[0] < sb.solid.hi[0] && gb[1] > sb.solid.lo[1] &&
                                 gb[1] < sb.solid.hi[1];
          if (on_glass && !under_box && !Blocked(c, g, sb)) m = click(q);
        }
        cc.reflections.push_back(m);
      }
    }
    if (o.display_corners) {
      const double W = rig.display.width_mm, H = rig.display.height_mm;
      const cv::Vec3d corners[4] = {{0, 0, 0}, {W, 0, 0}, {W, H, 0}, {0, H, 0}};
      for (const auto& k : corners) cc.display_corners.push_back(Blocked(c, k, sb) ? std::nullopt : click(k));
    }
    clicks.cameras[cam.name] = std::move(cc);
  }
  return clicks;
}

}  // namespace mt::sim
