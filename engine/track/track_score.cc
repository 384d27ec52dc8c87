#include "engine/track/track_score.h"

#include <algorithm>
#include <cmath>

namespace mt::track {

double TrackScore::Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  const size_t k = static_cast<size_t>(std::clamp(q, 0.0, 1.0) * static_cast<double>(v.size() - 1) + 0.5);
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

int TrackScore::HeightBandOf(double z_mm) {
  int k = 0;
  while (k < kHeightBands - 1 && z_mm > kHeightBandTopMm[k]) ++k;
  return k;
}

TrackScorer::TrackScorer(std::vector<GroundTruthTipRow> truth, std::vector<GroundTruthViewRow> views, int cameras_needed,
                         double match_mm, double touch_mm, double margin_mm)
    : cameras_needed_(cameras_needed), match_mm_(match_mm), touch_mm_(touch_mm), margin_mm_(margin_mm) {
  for (auto& t : truth) truth_[t.frame].push_back(t);
  for (const auto& v : views)
    if (!v.hidden) ++views_[v.frame][v.id];
}

void TrackScorer::Add(int frame, double frame_seconds, const std::vector<TrackedTip>& tracks) {
  score_.seconds += frame_seconds;
  score_.reported += static_cast<int>(tracks.size());
  std::vector<char> used(tracks.size(), 0);
  for (const auto& g : truth_[frame]) {
    if (views_[frame][g.id] < cameras_needed_) continue;
    ++score_.truths;
    HeightBand& band = score_.by_height[static_cast<size_t>(TrackScore::HeightBandOf(g.z_mm))];
    ++band.truths;
    int best = -1;
    double bd = match_mm_;
    for (size_t k = 0; k < tracks.size(); ++k) {
      const double d = cv::norm(cv::Vec3d(tracks[k].position - cv::Point3d(g.x_mm, g.y_mm, g.z_mm)));
      if (!used[k] && d <= bd) bd = d, best = static_cast<int>(k);
    }
    if (best < 0) continue;
    used[best] = 1;
    ++score_.matched;
    score_.sum_sq_mm += bd * bd;
    ++band.matched;
    band.sum_sq_mm += bd * bd;
    if (tracks[best].has_direction) {
      score_.yaw_errors_deg.push_back(std::abs(std::remainder(tracks[best].yaw_deg - g.yaw_deg, 360.0)));
      score_.pitch_errors_deg.push_back(std::abs(tracks[best].pitch_deg - g.pitch_deg));
    }
    if (std::abs(g.z_mm - touch_mm_) > margin_mm_) {
      ++score_.touch_scored;
      score_.touch_right += tracks[best].touching == (g.z_mm <= touch_mm_);
    }
    auto it = last_track_.find(g.id);
    if (it != last_track_.end() && it->second != tracks[best].id) {
      ++score_.id_switches;
      score_.switches.push_back({frame, g.id, it->second, tracks[best].id});
    }
    last_track_[g.id] = tracks[best].id;
  }
  // Reports matched to no truth that needs two views may still be real tips
  // seen by one camera: count as wrong only those far from every truth.
  for (size_t k = 0; k < tracks.size(); ++k) {
    if (used[k]) continue;
    for (const auto& g : truth_[frame])
      if (cv::norm(cv::Vec3d(tracks[k].position - cv::Point3d(g.x_mm, g.y_mm, g.z_mm))) <= match_mm_) {
        --score_.reported;  // a real tip the scoring does not require
        break;
      }
  }
}

}  // namespace mt::track
