#include "engine/stereo/correspondence.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <set>
#include <tuple>
#include <stdexcept>

#include "engine/stereo/triangulate.h"

namespace mt::stereo {

namespace {
using O = CorrespondenceOptions;
const CorrespondenceOptionInfo kTable[] = {
    {"cell_mm", "mm", "Display grid cell: a tip in one camera matches one in another only if both can lie over the same cell", &O::cell_mm, 1, 500},
    {"max_height_mm", "mm", "The display volume's top: a hypothesis higher above the glass is out of bounds", &O::max_height_mm, 1, 500},
    {"min_height_mm", "mm", "... and its bottom (below the glass: noise allows a little)", &O::min_height_mm, -100, 0},
    {"display_margin_mm", "mm", "... and a hypothesis may lie this far beyond the display's edges", &O::display_margin_mm, 0, 500},
    {"max_ray_gap_mm", "mm", "Two cameras' rays that miss each other by more do not meet in a fingertip", &O::max_ray_gap_mm, 0.1, 100},
    {"max_reprojection_px", "px", "A 3D tip whose projections lie further from its detections is not one", &O::max_reprojection_px, 0.1, 50},
    {"history_gate_mm", "mm", "A track's predicted position within this pulls a hypothesis (trajectory history)", &O::history_gate_mm, 0, 500},
    {"occlusion_px", "px", "A camera that sees no tip where a hypothesis projects, but one this near it, may just not see it (hidden)", &O::occlusion_px, 0, 640},
    {"occluder_ahead_px", "px", "... but not one its point lies further than this beyond, the way that finger points: a finger hides only what lies behind its tip (640: any near tip may hide it)", &O::occluder_ahead_px, -40, 640},
    {"own_tip_px", "px", "... though a tip this near may be the point's own, seen off: that camera is not silent either way", &O::own_tip_px, 0, 640},
    {"silent_penalty", "cost", "A camera that should see a hypothesis but has no tip near it counts this much against it (a new two-view tip needs a cost under 1.5)", &O::silent_penalty, 0, 5},
    {"no_finger_penalty", "cost", "A camera that should see a hypothesis and shows no finger colour along its last 8 mm counts this much against it (1.5: never taken; 0: off)", &O::no_finger_penalty, 0, 5},
    {"evidence_change_grey", "grey", "... and a finger's colour there counts fully only where the camera's image differs at least this much from its learned background, else three quarters: the scene behind (a wooden bezel, a post) is often of skin's colour, but it does not move; a finger of the background's brightness does not differ either (0: colour alone)", &O::evidence_change_grey, 0, 128},
    {"max_width_mm", "mm", "A hypothesis whose every view sees the finger wider than this across its tip (each view's width in pixels at the point's distance from that camera) is not a fingertip but the round end of a fist or a palm, which two cameras see as tips and whose rays meet as well (0: off)", &O::max_width_mm, 0, 200},
};
}  // namespace

std::span<const CorrespondenceOptionInfo> CorrespondenceOptionTable() { return kTable; }

void CorrespondenceOptions::Check() const {
  // The ranges keep the volume's top (>= 1 mm) above its bottom (<= 0).
  CheckOptionRanges(*this, CorrespondenceOptionTable());
}

namespace {

struct Ray {
  cv::Vec3d origin, dir;
  std::set<long> cells;  // grid cells it crosses inside the display volume
};

long CellKey(int ix, int iy) { return (static_cast<long>(ix) << 20) ^ (iy & 0xFFFFF); }

// The cells a ray passes through between the volume's floor and ceiling.
std::set<long> CellsOf(const Ray& r, const DisplayGeometry& d, const CorrespondenceOptions& o) {
  std::set<long> out;
  if (std::abs(r.dir[2]) < 1e-9) return out;
  const double t0 = (o.max_height_mm - r.origin[2]) / r.dir[2], t1 = (o.min_height_mm - r.origin[2]) / r.dir[2];
  const double ta = std::max(0.0, std::min(t0, t1)), tb = std::max(t0, t1);
  if (tb <= ta) return out;
  const double step = 0.5 * o.cell_mm;
  const double len = (tb - ta);  // dir is unit
  for (double t = ta; t <= tb + 1e-9; t += std::max(step, len / 400)) {
    const cv::Vec3d p = r.origin + t * r.dir;
    if (!d.Contains(p[0], p[1], o.display_margin_mm)) continue;
    // With the neighbouring cells: samples half a cell apart can step over a
    // cell's corner, and a tip right on a corner must not fall between.
    const int ix = static_cast<int>(std::floor(p[0] / o.cell_mm)), iy = static_cast<int>(std::floor(p[1] / o.cell_mm));
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy) out.insert(CellKey(ix + dx, iy + dy));
  }
  return out;
}

bool Closest(const Ray& a, const Ray& b, cv::Vec3d* mid, double* gap) {
  const double A = a.dir.dot(a.dir), B = a.dir.dot(b.dir), C = b.dir.dot(b.dir);
  const cv::Vec3d w = a.origin - b.origin;
  const double D = a.dir.dot(w), E = b.dir.dot(w), den = A * C - B * B;
  if (den < 1e-12) return false;
  const double s = (B * E - C * D) / den, t = (A * E - B * D) / den;
  if (s <= 0 || t <= 0) return false;
  const cv::Vec3d p = a.origin + s * a.dir, q = b.origin + t * b.dir;
  *mid = 0.5 * (p + q);
  *gap = cv::norm(p - q);
  return true;
}

// The finger's 3D direction: each view's image direction spans a plane with
// its camera centre; the planes cross along the finger. Oriented knuckle to
// tip by the first view.
std::optional<cv::Vec3d> DirectionOf(const std::vector<const CameraModel*>& cams,
                                     const std::vector<std::vector<ViewDetection>>& det, const Fingertip3d& f) {
  const int nc = static_cast<int>(cams.size());
  std::vector<cv::Vec3d> normals;
  for (int c = 0; c < nc; ++c) {
    if (f.detection[c] < 0) continue;
    const ViewDetection& d = det[c][f.detection[c]];
    const double a = d.yaw_deg * CV_PI / 180;
    const cv::Vec3d r1 = cams[c]->RayInDisplay(d.px);
    const cv::Vec3d r0 = cams[c]->RayInDisplay(d.px - 20.0 * cv::Point2d(std::cos(a), std::sin(a)));
    cv::Vec3d n = r0.cross(r1);
    if (cv::norm(n) > 1e-9) normals.push_back(n / cv::norm(n));
  }
  if (normals.size() < 2) return std::nullopt;
  // The line closest to lying in every plane: the eigenvector of the least
  // eigenvalue of the sum of n n^T (two planes: their crossing). Every view
  // counts: from the first two alone, one bad image direction decided (on
  // seeds 1, 7, 22 and 62 three-view tips' yaw was off by 11.8 deg median,
  // 67.7 p90; now 10.2, 45.4).
  cv::Matx33d scatter = cv::Matx33d::zeros();
  for (const cv::Vec3d& n : normals) scatter += n * n.t();
  cv::Matx31d values;
  cv::Matx33d vectors;
  cv::eigen(scatter, values, vectors);  // descending
  // Planes nearly parallel (for two, crossing at under 3 degrees): no direction.
  if (values(1) < 1 - std::sqrt(1 - 0.05 * 0.05)) return std::nullopt;
  cv::Vec3d dir(vectors(2, 0), vectors(2, 1), vectors(2, 2));
  for (int c = 0; c < nc; ++c) {
    if (f.detection[c] < 0) continue;
    const ViewDetection& d = det[c][f.detection[c]];
    const cv::Point3d& p = f.point_in_display;
    const cv::Point2d k = cams[c]->Project(cv::Point3d(p.x - 30 * dir[0], p.y - 30 * dir[1], p.z - 30 * dir[2]));
    const cv::Point2d back = k - d.px;
    const double a = d.yaw_deg * CV_PI / 180;
    if (back.x * std::cos(a) + back.y * std::sin(a) > 0) dir = -dir;  // the knuckle lay ahead of the tip: flip
    break;
  }
  return dir;
}

}  // namespace

std::vector<Fingertip3d> Correspond(const std::vector<const CameraModel*>& cams,
                                    const std::vector<std::vector<ViewDetection>>& det, const DisplayGeometry& display,
                                    const std::vector<cv::Point3d>& predicted, const CorrespondenceOptions& o,
                                    const FingerEvidence& evidence) {
  const int nc = static_cast<int>(cams.size());
  std::vector<std::vector<Ray>> rays(nc);
  for (int c = 0; c < nc; ++c)
    for (const auto& d : det[c]) {
      Ray r{cams[c]->CenterInDisplay(), cams[c]->RayInDisplay(d.px), {}};
      r.cells = CellsOf(r, display, o);
      rays[c].push_back(std::move(r));
    }
  auto in_volume = [&](const cv::Vec3d& p) {
    return p[2] >= o.min_height_mm && p[2] <= o.max_height_mm && display.Contains(p[0], p[1], o.display_margin_mm);
  };
  // Pair hypotheses, extended by every other camera that sees the point.
  std::vector<Fingertip3d> hyps;
  std::set<std::vector<int>> seen;
  for (int a = 0; a < nc; ++a)
    for (int b = a + 1; b < nc; ++b)
      for (size_t i = 0; i < rays[a].size(); ++i)
        for (size_t j = 0; j < rays[b].size(); ++j) {
          // Grid cells: no common cell, no meeting.
          bool common = false;
          for (long k : rays[a][i].cells)
            if (rays[b][j].cells.count(k)) {
              common = true;
              break;
            }
          if (!common) continue;
          cv::Vec3d mid;
          double gap;
          if (!Closest(rays[a][i], rays[b][j], &mid, &gap) || gap > o.max_ray_gap_mm || !in_volume(mid)) continue;
          std::vector<int> idx(nc, -1);
          idx[a] = static_cast<int>(i);
          idx[b] = static_cast<int>(j);
          // Agreement of all pairs: add the other cameras' nearest detection.
          for (int c = 0; c < nc; ++c) {
            if (c == a || c == b || cams[c]->ToCamera({mid[0], mid[1], mid[2]})[2] <= 0) continue;
            const cv::Point2d q = cams[c]->Project(cv::Point3d(mid[0], mid[1], mid[2]));
            double best = o.max_reprojection_px;
            for (size_t k = 0; k < det[c].size(); ++k)
              if (cv::norm(det[c][k].px - q) < best) best = cv::norm(det[c][k].px - q), idx[c] = static_cast<int>(k);
          }
          auto fit = [&](const std::vector<int>& use) {
            std::vector<Observation> obs;
            for (int c = 0; c < nc; ++c)
              if (use[c] >= 0) obs.push_back({cams[c], det[c][use[c]].px});
            return std::make_pair(Triangulate(obs, 2), static_cast<int>(obs.size()));
          };
          auto [t, nviews] = fit(idx);
          if (nviews > 2 && (!t || t->rms_px > o.max_reprojection_px)) {
            // The other cameras' detections near the projection were someone
            // else's: keep the pair alone.
            for (int c = 0; c < nc; ++c)
              if (c != a && c != b) idx[c] = -1;
            std::tie(t, nviews) = fit(idx);
          }
          if (!seen.insert(idx).second) continue;
          if (!t || t->rms_px > o.max_reprojection_px) continue;
          const cv::Point3d& p = t->point_in_display;
          if (!in_volume({p.x, p.y, p.z})) continue;  // out-of-bounds depth
          // Too wide in every view, at the distance the point lies from each
          // camera: a hand's broad round end, not a finger's.
          // A view whose width is unknown (0) keeps the hypothesis.
          if (o.max_width_mm > 0) {
            bool narrow = false;
            for (int c = 0; c < nc && !narrow; ++c) {
              if (idx[c] < 0) continue;
              const double px_per_mm = cams[c]->PxPerMm(p), width_px = det[c][idx[c]].width_px;
              narrow = width_px <= 0 || px_per_mm <= 0 || width_px <= o.max_width_mm * px_per_mm;
            }
            if (!narrow) continue;
          }
          Fingertip3d h;
          h.point_in_display = p;
          h.detection = idx;
          h.views = nviews;
          h.rms_px = t->rms_px;
          h.direction = DirectionOf(cams, det, h);
          // A camera that should see the point (in front, inside its image) but
          // has nothing near it speaks against it. Near another of its tips the
          // point may be hidden behind that finger, if it lies behind the tip
          // (on its knuckle side): no penalty there. Beyond a tip nothing of its
          // finger can hide it (two cameras' views of two different fingers
          // made such points, on the scene behind, and tracks kept them). A tip
          // very near may be the point's own, seen off: no penalty. One that
          // shows no finger colour at all where the finger's last 8 mm would
          // be (up the finger's direction, or straight up without one) sees
          // the scene behind: the point is not a finger.
          int silent = 0;
          double no_finger = 0;
          const cv::Vec3d up = h.direction ? -*h.direction : cv::Vec3d(0, 0, 1);
          for (int c = 0; c < nc; ++c) {
            if (idx[c] >= 0 || cams[c]->ToCamera(p)[2] <= 0) continue;
            const cv::Point2d q = cams[c]->Project(p);
            if (!cams[c]->InImage(q, 5)) continue;
            bool near_other = false;
            for (const auto& d : det[c]) {
              const double dist = cv::norm(d.px - q);
              if (dist >= o.occlusion_px) continue;
              const double a = d.yaw_deg * CV_PI / 180;
              const double ahead = (q - d.px).dot(cv::Point2d(std::cos(a), std::sin(a)));
              near_other |= dist <= o.own_tip_px || ahead <= o.occluder_ahead_px;
            }
            if (!near_other) ++silent;
            if (evidence && o.no_finger_penalty > 0) {
              bool looked = false;
              double finger = 0;
              for (double mm : {2.0, 5.0, 8.0}) {
                const cv::Point3d a = p + cv::Point3d(up * mm);
                if (cams[c]->ToCamera(a)[2] <= 0) continue;
                const cv::Point2d qa = cams[c]->Project(a);
                if (!cams[c]->InImage(qa, 2)) continue;
                looked = true;
                if ((finger = std::max(finger, std::clamp(evidence(c, qa), 0.0, 1.0))) >= 1) break;
              }
              if (looked) no_finger += 1 - finger;
            }
          }
          double history = 1.0;
          for (const auto& pr : predicted) history = std::min(history, cv::norm(cv::Vec3d(p - pr)) / std::max(1e-9, o.history_gate_mm));
          // Lower is better: reprojection, fewer views, far from every track.
          // A finger points down into the glass or along it, never up out of it:
          // two views of different fingers give directions that often do.
          const double implausible = h.direction && (*h.direction)[2] > std::sin(15 * CV_PI / 180) ? 1 : 0;
          h.cost = t->rms_px / o.max_reprojection_px - 0.6 * (h.views - 2) + 0.5 * history + o.silent_penalty * silent +
                   0.7 * implausible + o.no_finger_penalty * no_finger;
          hyps.push_back(std::move(h));
        }
  // One assignment: the set of hypotheses sharing no detection that
  // maximises the total benefit (1.5 - cost), by branch and bound over the
  // cheapest ones.
  std::sort(hyps.begin(), hyps.end(), [](const Fingertip3d& x, const Fingertip3d& y) { return x.cost < y.cost; });
  if (hyps.size() > 28) hyps.resize(28);
  const int nh = static_cast<int>(hyps.size());
  std::vector<double> benefit(nh);
  for (int h = 0; h < nh; ++h) benefit[h] = std::max(0.0, 1.5 - hyps[h].cost);
  std::vector<double> suffix(nh + 1, 0.0);
  for (int h = nh - 1; h >= 0; --h) suffix[h] = suffix[h + 1] + benefit[h];
  std::vector<std::vector<char>> used(nc);
  for (int c = 0; c < nc; ++c) used[c].assign(det[c].size(), 0);
  std::vector<int> chosen, best_set;
  double best_total = -1;
  std::function<void(int, double)> search = [&](int h, double total) {
    if (total > best_total) best_total = total, best_set = chosen;
    if (h >= nh || total + suffix[h] <= best_total) return;
    // Take h if it conflicts with nothing taken.
    bool free = benefit[h] > 0;
    for (int c = 0; c < nc && free; ++c)
      if (hyps[h].detection[c] >= 0 && used[c][hyps[h].detection[c]]) free = false;
    if (free) {
      for (int c = 0; c < nc; ++c)
        if (hyps[h].detection[c] >= 0) used[c][hyps[h].detection[c]] = 1;
      chosen.push_back(h);
      search(h + 1, total + benefit[h]);
      chosen.pop_back();
      for (int c = 0; c < nc; ++c)
        if (hyps[h].detection[c] >= 0) used[c][hyps[h].detection[c]] = 0;
    }
    search(h + 1, total);
  };
  search(0, 0.0);
  std::vector<Fingertip3d> out;
  for (int h : best_set) out.push_back(hyps[h]);
  return out;
}

}  // namespace mt::stereo
