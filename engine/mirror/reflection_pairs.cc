#include "engine/mirror/reflection_pairs.h"

#include <algorithm>
#include <cmath>

namespace mt::mirror {

std::vector<ReflectionPair> PairReflections(const std::vector<EdgeLine>& lines, const MirrorGeometry* geometry,
                                            const LineFrame& frame, const PairOptions& o) {
  const int n = static_cast<int>(lines.size());
  // Per line, once (not per pair): its angle, its ends in full resolution
  // and the mirror direction at its lower end.
  std::vector<double> mirror_deg(n, 0.0), angle_deg(n);
  std::vector<cv::Point2d> bottom(n), top(n);
  for (int i = 0; i < n; ++i) {
    angle_deg[i] = lines[i].AngleDeg();
    bottom[i] = frame.ToFull(lines[i].Bottom());
    top[i] = frame.ToFull(lines[i].Top());
    if (geometry) mirror_deg[i] = geometry->MirrorDirectionDegFast(bottom[i]);
  }
  std::vector<ReflectionPair> candidates;
  for (int i = 0; i < n; ++i) {
    const EdgeLine& f = lines[i];
    const double tan_md = std::tan(mirror_deg[i] * CV_PI / 180.0);
    for (int j = 0; j < n; ++j) {
      if (i == j) continue;
      const EdgeLine& r = lines[j];
      if (f.open_bottom || r.open_top) continue;
      const cv::Point2d fe = bottom[i], re = top[j];
      double gap = re.y - fe.y;
      // A touching finger's edge may run a little past its reflection's start.
      if (gap < -2 * frame.scale || gap > o.max_gap_px) continue;
      double md = mirror_deg[i];
      double angle_error = std::abs((angle_deg[i] - md) + (angle_deg[j] - md));
      if (angle_error > o.angle_deg) continue;
      // Across the mirror line: compare at the middle row, each line extended.
      double mid = 0.5 * (f.y1 + r.y0);
      double dx = std::abs((f.X(mid) - r.X(mid)) * frame.scale);
      double dx_ends = std::abs((re.x - fe.x) - tan_md * gap);
      dx = std::min(dx, dx_ends);
      if (dx > o.dx_px) continue;
      ReflectionPair p;
      p.finger = i;
      p.reflection = j;
      p.finger_end_px = fe;
      p.reflection_end_px = re;
      p.mirror_deg = md;
      p.angle_error_deg = angle_error;
      p.dx_px = dx;
      p.cost = angle_error / std::max(1e-9, o.angle_deg) + dx / std::max(1e-9, o.dx_px);
      if (geometry) {
        p.mirror = geometry->Triangulate(fe, re);
        if (!p.mirror) continue;
        const cv::Point3d& m = p.mirror->point_in_display;
        if (m.z < o.min_height_mm || m.z > o.max_height_mm) continue;
        if (!geometry->display().Contains(m.x, m.y, o.display_margin_mm)) continue;
      }
      candidates.push_back(p);
    }
  }
  std::sort(candidates.begin(), candidates.end(),
            [](const ReflectionPair& a, const ReflectionPair& b) { return a.cost < b.cost; });
  std::vector<char> used(n, 0);
  std::vector<ReflectionPair> out;
  for (const auto& p : candidates) {
    if (used[p.finger] || used[p.reflection]) continue;
    used[p.finger] = used[p.reflection] = 1;
    out.push_back(p);
  }
  return out;
}

}  // namespace mt::mirror
