#include "engine/track/tracker.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <tuple>

namespace mt::track {

namespace {
using O = TrackerOptions;
const TrackerOptionInfo kTable[] = {
    {"touch_mm", "mm", "A fingertip at or below this height above the glass touches (the spec's default 3 mm)", &O::touch_mm, 0, 50},
    {"hysteresis_mm", "mm", "... and a touch ends only above touch_mm + this, so it does not flicker", &O::hysteresis_mm, 0, 20},
    {"gate_mm", "mm", "A 3D fingertip further than this from a track's prediction is not that track's", &O::gate_mm, 1, 200},
    {"angle_weight_mm_per_deg", "mm/deg", "A finger's direction disagreeing with a track's counts like this much distance per degree (ranks candidates, never vetoes)", &O::angle_weight_mm_per_deg, 0, 5},
    {"max_missed_frames", "frames", "A track not seen for longer ends; until then a tip that comes back keeps its id", &O::max_missed_frames, 0, 300},
    {"report_missed_frames", "frames", "A track not seen is reported, by its prediction, for at most this many frames", &O::report_missed_frames, 0, 300},
    {"coast_min_hits", "frames", "... and only once it has been seen this many frames (a ghost of two detections that met by chance flashes for two or three)", &O::coast_min_hits, 0, 300},
    {"confirm_frames", "frames", "A new track is reported once seen this many frames in a row", &O::confirm_frames, 1, 30},
    {"confirm_views", "cameras", "... or at once when this many cameras agree on it (false tips are two-view ones; 0: off)", &O::confirm_views, 0, 16},
    {"confirm_cost", "cost", "... or at once when its correspondence cost is below this: no camera silent about it, its views a close fit (a new two-view tip costs 0.5 and more; 0: off)", &O::confirm_cost, 0, 5},
    {"confirm_clear_mm", "mm", "... and no other track is this near it (a second tip near a tracked one is more often a ghost of it)", &O::confirm_clear_mm, 0, 500},
    {"smoothing", "0..1", "Weight of each measurement in a track's position, velocity and angles (1: no smoothing)", &O::smoothing, 0.01, 1},
    {"direction_outlier_deg", "deg", "A measured 3D direction further than this from a track's (a view's wrong image direction, more often than the finger turning) ...", &O::direction_outlier_deg, 0, 180},
    {"direction_outlier_weight", "0..1", "... moves the track's yaw and pitch by only this fraction of smoothing (1: as any other)", &O::direction_outlier_weight, 0, 1},
    {"coast_decay", "0..1", "A track not seen keeps this fraction of its velocity each frame (a finger that vanished has more often stopped than flown on)", &O::coast_decay, 0, 1},
    {"single_view_gate_mm", "mm", "A track no 3D fingertip continues follows the sight line of a tip only one camera sees, if it passes this near the track's prediction (0: off)", &O::single_view_gate_mm, 0, 50},
    {"single_view_min_hits", "frames", "... if the track was seen in 3D this many frames (a ghost must not live on in one camera)", &O::single_view_min_hits, 0, 1000},
    {"single_view_max_frames", "frames", "... and for at most this many frames in a row (the depth along the line is the prediction's guess)", &O::single_view_max_frames, 0, 300},
    {"single_view_over_mm", "mm", "A steady track (below) whose 3D match lies further than this from its prediction follows instead a one-camera sight line within half that distance of the prediction: a hand's ghost where the finger was, not the finger moving on (0: off)", &O::single_view_over_mm, 0, 100},
    {"single_view_steady", "ratio", "... steady: its velocity changed last frame by at most this fraction of it (a prediction thrown by a wrong match is not trusted over a 3D tip)", &O::single_view_steady, 0, 10},
    {"single_view_drift_mm", "mm", "A track follows a sight line only while its speed along it, times how long since it was last seen in 3D, stays within this: motion along a camera's line of sight does not show in that camera (0: off)", &O::single_view_drift_mm, 0, 1000},
    {"min_separation_mm", "mm", "Two fingertips closer than this are one tip seen twice (a finger is about 16 mm thick; correspondence offers a second hypothesis of one tip up to about 12 mm off)", &O::min_separation_mm, 0, 50},
    {"min_stack_mm", "mm", "... and a fingertip right above another is this much higher: two cameras' detections up a finger's shaft meet in a ghost 15-20 mm over its tip (0: min_separation_mm alone)", &O::min_stack_mm, 0, 100},
    {"hand_behind_min_mm", "mm", "No new track is started, and a young one ends, where a tracked finger's hand is (the fist or palm behind its knuckle: its round lower end, which two cameras see, is no fingertip): from this far behind the finger's tip, along its yaw over the glass,", &O::hand_behind_min_mm, 0, 500},
    {"hand_behind_max_mm", "mm", "... to this far (0: off),", &O::hand_behind_max_mm, 0, 500},
    {"hand_side_mm", "mm", "... within this far to either side of the finger's line,", &O::hand_side_mm, 0, 200},
    {"hand_rise_mm", "mm", "... and at least this much higher than its tip (a hand stands over the glass where its finger touches or hovers)", &O::hand_rise_mm, -100, 100},
    {"hand_min_hits", "frames", "... behind a track seen in 3D this many frames and this frame (its yaw settled),", &O::hand_min_hits, 0, 1000},
    {"hand_max_pitch_deg", "deg", "... whose finger points down into the glass at most this steeply (a steeper finger's hand stands above its tip, and its yaw says little)", &O::hand_max_pitch_deg, 0, 90},
    {"lone_hand_side_mm", "mm", "No new track either, and a young one ends, where the hand of a tip only one camera sees may be. That tip lies somewhere on its sight line, and its finger in the plane of that line and the tip's image direction: the hand is within this of that plane, on the knuckle side, hand_behind_min_mm..hand_behind_max_mm over the glass from some point of the line and hand_rise_mm above it (0: off)", &O::lone_hand_side_mm, 0, 200},
    {"lone_hand_frames", "frames", "... where the camera has shown that tip this many frames in a row (a false detection seldom stays)", &O::lone_hand_frames, 1, 100},
    {"lone_hand_max_hits", "frames", "... and a young track is one seen in 3D fewer frames than this", &O::lone_hand_max_hits, 0, 1000},
    {"revive_max_s", "s", "A finger lost (hidden, missed) and found again within this long near where it was keeps its id: a new track, when first reported, takes the id of the nearest such lost track (0: off)", &O::revive_max_s, 0, 60},
    {"revive_gate_mm", "mm", "... if it appears within this distance of where that track was last seen, plus", &O::revive_gate_mm, 0, 200},
    {"revive_speed_mm_s", "mm/s", "... this much for each second it was gone (it moved while hidden),", &O::revive_speed_mm_s, 0, 2000},
    {"revive_max_mm", "mm", "... but never further than this", &O::revive_max_mm, 0, 500},
    {"revive_min_hits", "frames", "... and only the id of a track seen in 3D this many frames (not a ghost's)", &O::revive_min_hits, 0, 1000},
};
}  // namespace

std::span<const TrackerOptionInfo> TrackerOptionTable() { return kTable; }

void TrackerOptions::Check() const {
  CheckOptionRanges(*this, TrackerOptionTable());
  if (report_missed_frames > max_missed_frames)
    throw std::invalid_argument("report_missed_frames: must not exceed max_missed_frames");
}

void DirectionAngles(const cv::Vec3d& d, double* yaw_deg, double* pitch_deg) {
  *yaw_deg = std::atan2(d[1], d[0]) * 180 / CV_PI;
  *pitch_deg = std::asin(std::clamp(-d[2], -1.0, 1.0)) * 180 / CV_PI;
}

cv::Vec3d DirectionFromAngles(double yaw_deg, double pitch_deg) {
  const double yaw = yaw_deg * CV_PI / 180, pitch = pitch_deg * CV_PI / 180;
  return {std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), -std::sin(pitch)};
}

namespace {
// The angle (deg) between a measured 3D direction and a track's, not their
// yaws: a steep finger's yaw is ill-defined (a few degrees of tilt swing it
// by tens).
double DegreesOff(const cv::Vec3d& dir, const TrackedTip& tip) {
  const double cosine = std::clamp(dir.dot(DirectionFromAngles(tip.yaw_deg, tip.pitch_deg)), -1.0, 1.0);
  return std::acos(cosine) * 180 / CV_PI;
}
}  // namespace

double ImageYawDeg(const CameraModel& camera, const cv::Point3d& tip, const cv::Vec3d& dir) {
  const cv::Point2d k = camera.Project(tip - 20 * cv::Point3d(dir[0], dir[1], dir[2])), t = camera.Project(tip);
  return std::atan2(t.y - k.y, t.x - k.x) * 180 / CV_PI;
}

FingertipTracker::FingertipTracker(TrackerOptions options) : options_(options) { options_.Check(); }

bool FingertipTracker::Confirms(int frames_in_a_row, int views) const {
  return frames_in_a_row >= options_.confirm_frames || (options_.confirm_views > 0 && views >= options_.confirm_views);
}

std::vector<cv::Point3d> FingertipTracker::Predict(double time_s) const {
  std::vector<cv::Point3d> out;
  for (const auto& t : tracks_) {
    const double dt = time_s - t.last_time_s;
    out.push_back(t.tip.position + cv::Point3d(t.tip.velocity_mm_s * dt));
  }
  return out;
}

std::vector<TrackedTip> FingertipTracker::Update(double time_s, const std::vector<stereo::Fingertip3d>& meas,
                                                 const std::vector<SightLine>& rays) {
  const int nt = static_cast<int>(tracks_.size()), nm = static_cast<int>(meas.size());
  // Cost of each track-measurement pairing: distance to the prediction, plus
  // direction disagreement; beyond the gate, no pairing.
  std::vector<std::vector<double>> cost(nt, std::vector<double>(nm, -1));
  const auto pred = Predict(time_s);
  for (int t = 0; t < nt; ++t)
    for (int m = 0; m < nm; ++m) {
      // Near the prediction, or near where the track is: one wrong
      // measurement (a two-view hypothesis up the finger, 10 mm off) swings
      // the velocity, and the prediction runs off from the finger, which
      // the next, right measurement then misses by more than the gate.
      double d = std::min(cv::norm(cv::Vec3d(meas[m].point_in_display - pred[t])),
                          cv::norm(cv::Vec3d(meas[m].point_in_display - tracks_[t].tip.position)));
      const double distance = d;
      if (meas[m].direction && tracks_[t].tip.has_direction)
        d += options_.angle_weight_mm_per_deg * std::min(90.0, DegreesOff(*meas[m].direction, tracks_[t].tip));
      // The gate is on position alone: the direction only ranks candidates
      // (image yaw is noisy and sometimes flips; as a veto it broke tracks).
      if (distance <= options_.gate_mm) cost[t][m] = d;
    }
  // Optimal assignment (few tracks: exhaustive with pruning) maximising
  // pairs, then minimising total cost.
  std::vector<int> match(nt, -1), best(nt, -1), used(nm, 0);
  int best_pairs = -1;
  double best_cost = 1e18;
  std::function<void(int, int, double)> search = [&](int t, int pairs, double c) {
    if (t == nt) {
      if (pairs > best_pairs || (pairs == best_pairs && c < best_cost)) best_pairs = pairs, best_cost = c, best = match;
      return;
    }
    if (pairs + (nt - t) < best_pairs) return;
    for (int m = 0; m < nm; ++m) {
      if (used[m] || cost[t][m] < 0) continue;
      used[m] = 1, match[t] = m;
      search(t + 1, pairs + 1, c + cost[t][m]);
      used[m] = 0, match[t] = -1;
    }
    search(t + 1, pairs, c);
  };
  if (nt <= 10) search(0, 0, 0.0);
  else {
    // Many tracks: nearest first.
    for (int t = 0; t < nt; ++t) {
      int bm = -1;
      for (int m = 0; m < nm; ++m)
        if (!used[m] && cost[t][m] >= 0 && (bm < 0 || cost[t][m] < cost[t][bm])) bm = m;
      if (bm >= 0) best[t] = bm, used[bm] = 1;
    }
  }
  // How far sight line k passes from track t's prediction (-1: it points away).
  auto ray_offset = [&](int t, int k) {
    const cv::Vec3d p(pred[t].x, pred[t].y, pred[t].z);
    const double s = (p - rays[k].origin).dot(rays[k].dir);
    return s <= 0 ? -1.0 : cv::norm(rays[k].origin + s * rays[k].dir - p);
  };
  // Only a track with a history follows a sight line (a ghost seen once in
  // one camera must not live on), and not for long: the depth along the line
  // is a guess.
  auto may_follow_ray = [&](int t) {
    return options_.single_view_gate_mm > 0 && tracks_[t].hits >= options_.single_view_min_hits &&
           tracks_[t].single_view_frames < options_.single_view_max_frames;
  };
  // How far track t may have moved along sight line k since it was last
  // measured in 3D, unseen: a finger moving along a camera's line of sight
  // stays on that line however far it goes, while the track, slowing as a
  // coasting one does, falls behind it. Its speed then, not now: coasting
  // has slowed the track, not the finger.
  auto unseen_mm = [&](int t, int k) {
    const Track& tr = tracks_[t];
    return std::abs(tr.velocity_3d_mm_s.dot(rays[k].dir)) * std::max(0.0, time_s - tr.time_3d_s);
  };
  auto within_drift = [&](int t, int k) {
    return options_.single_view_drift_mm <= 0 || unseen_mm(t, k) <= options_.single_view_drift_mm;
  };
  // A finger moving on while its hand's ghost (a knuckle two cameras see,
  // still) stays within the gate: the track matched to the ghost stops dead
  // and the finger, found again, gets a new id (seed 31, frames 79-83). When
  // a steady track's match lies far from its prediction and a tip one camera
  // alone sees lies on a sight line much nearer it, the sight line carries
  // the track. Not when the prediction itself is new: a wrong match last
  // frame swings the velocity, and the prediction then runs off the finger.
  if (options_.single_view_over_mm > 0)
    for (int t = 0; t < nt; ++t) {
      if (best[t] < 0 || !may_follow_ray(t)) continue;
      const double off_match = cv::norm(cv::Vec3d(meas[best[t]].point_in_display - pred[t]));
      if (off_match <= options_.single_view_over_mm) continue;
      const Track& tr = tracks_[t];
      const double dt = std::max(1e-6, time_s - tr.last_time_s);
      if (cv::norm(tr.tip.acceleration_mm_s2) * dt > options_.single_view_steady * cv::norm(tr.tip.velocity_mm_s)) continue;
      for (int k = 0; k < static_cast<int>(rays.size()); ++k) {
        const double off = ray_offset(t, k);
        if (off >= 0 && off <= options_.single_view_gate_mm && off < 0.5 * off_match &&
            within_drift(t, k)) {
          best[t] = -1;  // the match may start a track of its own
          break;
        }
      }
    }
  // Tracks no 3D tip continues: the nearest one-camera sight line within the
  // gate, each line to one track, nearest pairs first.
  std::vector<int> ray_of(nt, -1);
  if (options_.single_view_gate_mm > 0 && !rays.empty()) {
    std::vector<std::tuple<double, int, int>> pairs;
    for (int t = 0; t < nt; ++t) {
      if (best[t] >= 0 || !may_follow_ray(t)) continue;
      for (int k = 0; k < static_cast<int>(rays.size()); ++k) {
        const double off = ray_offset(t, k);
        if (off >= 0 && off <= options_.single_view_gate_mm && within_drift(t, k))
          pairs.emplace_back(off, t, k);
      }
    }
    std::sort(pairs.begin(), pairs.end());
    std::vector<char> ray_used(rays.size(), 0);
    for (const auto& [off, t, k] : pairs)
      if (ray_of[t] < 0 && !ray_used[k]) ray_of[t] = k, ray_used[k] = 1;
  }
  std::vector<char> taken(nm, 0);
  const double a = options_.smoothing;
  // A track seen at `seen`: position smoothed against the prediction, and
  // velocity and acceleration from it; along `unseen` (a unit direction in
  // which nothing was measured) the velocity slows down as when coasting.
  auto move_to = [&](Track& tr, const cv::Point3d& predicted, const cv::Point3d& seen, double dt,
                     const cv::Vec3d* unseen) {
    const cv::Point3d p = predicted * (1 - a) + seen * a;
    const cv::Vec3d v_new = cv::Vec3d(p - tr.tip.position) / dt;
    cv::Vec3d v = tr.hits > 0 ? tr.tip.velocity_mm_s * (1 - a) + v_new * a : cv::Vec3d(0, 0, 0);
    if (unseen) v -= (1 - options_.coast_decay) * v.dot(*unseen) * *unseen;
    tr.tip.acceleration_mm_s2 = (v - tr.tip.velocity_mm_s) / dt;
    tr.tip.velocity_mm_s = v;
    tr.tip.position = p;
    tr.tip.predicted = false;
    tr.tip.missed_frames = 0;
    tr.seen_at = p;
    tr.seen_time_s = time_s;
  };
  for (int t = 0; t < nt; ++t) {
    Track& tr = tracks_[t];
    const double dt = std::max(1e-6, time_s - tr.last_time_s);
    tr.last_time_s = time_s;
    if (best[t] < 0 && ray_of[t] >= 0) {
      // One camera sees it: move to its sight line's point nearest the
      // prediction, keep the direction.
      const SightLine& line = rays[ray_of[t]];
      const cv::Vec3d p(pred[t].x, pred[t].y, pred[t].z);
      const cv::Vec3d q = line.origin + (p - line.origin).dot(line.dir) * line.dir;
      move_to(tr, pred[t], cv::Point3d(q[0], q[1], q[2]), dt, &line.dir);
      ++tr.single_view_frames;
      continue;
    }
    if (best[t] < 0) {
      // Bridge the gap by prediction, slowing down: a finger that vanished
      // has more often stopped (resting, hidden) than flown on.
      tr.tip.position = pred[t];
      tr.tip.velocity_mm_s *= options_.coast_decay;
      tr.tip.predicted = true;
      ++tr.tip.missed_frames;
      tr.streak = 0;
      continue;
    }
    const stereo::Fingertip3d& m = meas[best[t]];
    taken[best[t]] = 1;
    move_to(tr, pred[t], m.point_in_display, dt, nullptr);
    if (m.direction) {
      double yaw, pitch;
      DirectionAngles(*m.direction, &yaw, &pitch);
      if (!tr.tip.has_direction) {
        tr.tip.yaw_deg = yaw, tr.tip.pitch_deg = pitch, tr.tip.has_direction = true;
      } else {
        // Smooth the yaw on the circle. A measured direction far from the
        // track's is more often a view's wrong image direction than the
        // finger turning (a finger turns a few degrees a frame): it moves
        // the track's only a little.
        const double wa = DegreesOff(*m.direction, tr.tip) > options_.direction_outlier_deg ? a * options_.direction_outlier_weight : a;
        const double d = std::fmod(yaw - tr.tip.yaw_deg + 540.0, 360.0) - 180.0;
        tr.tip.yaw_deg = std::fmod(tr.tip.yaw_deg + wa * d + 540.0, 360.0) - 180.0;
        tr.tip.pitch_deg = tr.tip.pitch_deg * (1 - wa) + pitch * wa;
      }
    }
    tr.single_view_frames = 0;
    tr.velocity_3d_mm_s = tr.tip.velocity_mm_s;
    tr.time_3d_s = time_s;
    ++tr.hits;
    ++tr.streak;
    tr.confirmed |= Confirms(tr.streak, m.views);
  }
  // Two fingertips' lowest points are at least about a finger's thickness
  // apart, whichever way they point: a track or a measurement closer than
  // min_separation_mm to another is one tip seen twice (two correspondence
  // hypotheses of one finger, one often with a wrong direction), not a
  // second finger. The track with the longer history keeps the tip.
  // Over the height the limit stretches to min_stack_mm: the space right
  // above a fingertip is its own finger's, and two cameras' detections up the
  // shaft meet there in a ghost.
  auto same_tip = [&](const cv::Point3d& a, const cv::Point3d& b) {
    const double side = options_.min_separation_mm, up = std::max(side, options_.min_stack_mm);
    if (side <= 0) return false;
    const double h = std::hypot(a.x - b.x, a.y - b.y) / side, v = (a.z - b.z) / up;
    return h * h + v * v <= 1;
  };
  std::vector<char> merged(tracks_.size(), 0);
  for (size_t i = 0; i < tracks_.size(); ++i)
    for (size_t j = i + 1; j < tracks_.size(); ++j) {
      const TrackedTip &a = tracks_[i].tip, &b = tracks_[j].tip;
      if (merged[i] || merged[j] || !same_tip(a.position, b.position)) continue;
      const bool drop_j = tracks_[i].hits > tracks_[j].hits || (tracks_[i].hits == tracks_[j].hits && a.id < b.id);
      merged[drop_j ? j : i] = 1;
    }
  for (size_t i = 0; i < tracks_.size(); ++i)
    if (merged[i]) tracks_[i].tip.missed_frames = options_.max_missed_frames + 1;
  // A finger's hand lies behind its knuckle: a tracked finger's yaw says
  // where, over the glass, and the hand stands higher than the tip. No
  // track starts there, and a young one there ends (the finger's yaw is
  // noisy: a ghost born while it pointed elsewhere is caught later).
  // The same holds behind a tip only one camera sees (HandOfLoneTip), for
  // a new track and one seen in 3D fewer than lone_hand_max_hits frames.
  // self: the young track asked about (nullptr: a measurement, no track yet).
  auto in_hand = [&](const cv::Point3d& p, const Track* self) {
    if (options_.hand_behind_max_mm <= 0) return false;
    if (!self || self->hits < options_.lone_hand_max_hits)
      for (const SightLine& l : rays)
        if (HandOfLoneTip(l, p)) return true;
    if (self && self->hits >= options_.hand_min_hits) return false;
    for (const Track& t : tracks_) {
      if (&t == self || t.hits < options_.hand_min_hits || !t.tip.has_direction || t.tip.missed_frames > 0 ||
          t.single_view_frames > 0 || t.tip.pitch_deg > options_.hand_max_pitch_deg)
        continue;
      const double yaw = t.tip.yaw_deg * CV_PI / 180, vx = p.x - t.tip.position.x, vy = p.y - t.tip.position.y;
      const double behind = -(vx * std::cos(yaw) + vy * std::sin(yaw)), side = std::abs(vy * std::cos(yaw) - vx * std::sin(yaw));
      if (behind >= options_.hand_behind_min_mm && behind <= options_.hand_behind_max_mm && side <= options_.hand_side_mm &&
          p.z - t.tip.position.z >= options_.hand_rise_mm)
        return true;
    }
    return false;
  };
  for (size_t i = 0; i < tracks_.size(); ++i) {
    Track& t = tracks_[i];
    if (merged[i] || !in_hand(t.tip.position, &t)) continue;
    merged[i] = 1, t.tip.missed_frames = options_.max_missed_frames + 1;
    // Its id was out: the finger that comes back there should have it.
    if (t.announced) lost_.push_back({t.tip.id, t.hits + t.id_hits, t.seen_at, t.seen_time_s});
  }
  // End tracks missed too long (and the merged ones: one tip seen twice);
  // start new ones. An ended finger's id may come back (Revive).
  for (size_t i = 0; i < tracks_.size(); ++i) {
    const Track& t = tracks_[i];
    // (A track reported in its first frame gives its id back however few its
    // hits: the id is out, and a finger that comes back should keep it.)
    if (!merged[i] && t.tip.missed_frames > options_.max_missed_frames && t.announced &&
        (t.hits + t.id_hits >= options_.revive_min_hits || t.at_once))
      lost_.push_back({t.tip.id, t.hits + t.id_hits, t.seen_at, t.seen_time_s});
  }
  tracks_.erase(std::remove_if(tracks_.begin(), tracks_.end(),
                               [&](const Track& t) { return t.tip.missed_frames > options_.max_missed_frames; }),
                tracks_.end());
  for (int m = 0; m < nm; ++m) {
    if (taken[m]) continue;
    bool duplicate = false;
    for (size_t k = 0; k < tracks_.size() && !duplicate; ++k) duplicate = same_tip(meas[m].point_in_display, tracks_[k].tip.position);
    if (duplicate || in_hand(meas[m].point_in_display, nullptr)) continue;
    Track t;
    t.tip.id = next_id_++;
    t.tip.position = meas[m].point_in_display;
    if (meas[m].direction) DirectionAngles(*meas[m].direction, &t.tip.yaw_deg, &t.tip.pitch_deg), t.tip.has_direction = true;
    t.last_time_s = time_s;
    t.seen_at = t.tip.position;
    t.seen_time_s = time_s;
    t.time_3d_s = time_s;
    t.hits = 1;
    t.streak = 1;
    t.confirmed = Confirms(t.streak, meas[m].views);
    // A clean two-view tip (no camera silent about it) far from every track
    // is a finger coming into view more often than a ghost: reported at once.
    if (!t.confirmed && meas[m].cost < options_.confirm_cost) {
      bool clear = true;
      for (size_t k = 0; k < tracks_.size() && clear; ++k)
        clear = cv::norm(meas[m].point_in_display - tracks_[k].tip.position) > options_.confirm_clear_mm;
      t.confirmed = t.at_once = clear;
    }
    tracks_.push_back(t);
  }
  Revive(time_s);
  std::vector<TrackedTip> out;
  for (auto& t : tracks_) {
    ++t.tip.age_frames;
    // A fingertip's lowest point is never under the glass: triangulation
    // noise that puts it there is taken back to the surface.
    t.tip.position.z = std::max(0.0, t.tip.position.z);
    // Touch with hysteresis.
    const double z = t.tip.position.z;
    if (t.tip.touching) t.tip.touching = z <= options_.touch_mm + options_.hysteresis_mm;
    else t.tip.touching = z <= options_.touch_mm;
    // A track seen only a few times that is missed now was more often a
    // flash of two detections that met by chance than a finger: it is not
    // reported by prediction.
    const double report = t.hits >= options_.coast_min_hits ? options_.report_missed_frames : 0;
    if (t.confirmed && t.tip.missed_frames <= report) out.push_back(t.tip);
  }
  return out;
}

bool FingertipTracker::HandOfLoneTip(const SightLine& l, const cv::Point3d& p) const {
  const TrackerOptions& o = options_;
  if (o.lone_hand_side_mm <= 0 || l.frames < o.lone_hand_frames || l.knuckle == cv::Vec3d(0, 0, 0) || l.dir[2] > -1e-6)
    return false;
  // p off the line (not the tip itself), on its knuckle side, near the finger's plane.
  const cv::Vec3d v = cv::Vec3d(p.x, p.y, p.z) - l.origin;
  if (v.dot(l.knuckle) < o.min_separation_mm || std::abs(v.dot(l.dir.cross(l.knuckle))) > o.lone_hand_side_mm) return false;
  // The line from hand_rise_mm under p down to the glass: is some point of
  // it hand_behind_min_mm..hand_behind_max_mm from p over the glass? (That
  // distance is convex along the line: least at the clamped foot of p,
  // most at an end.)
  const double top = p.z - o.hand_rise_mm;
  if (top < 0) return false;
  const double s0 = std::max(0.0, (l.origin[2] - top) / -l.dir[2]), s1 = l.origin[2] / -l.dir[2];
  if (s1 <= s0) return false;
  const cv::Vec2d w(l.origin[0] - p.x, l.origin[1] - p.y), e(l.dir[0], l.dir[1]);
  auto over = [&](double s) { return cv::norm(w + s * e); };
  const double foot = std::clamp(-w.dot(e) / std::max(1e-12, e.dot(e)), s0, s1);
  return over(foot) <= o.hand_behind_max_mm && std::max(over(s0), over(s1)) >= o.hand_behind_min_mm;
}

void FingertipTracker::Revive(double time_s) {
  // (A lost track "seen" after now: time went back, a seek. Forgotten.)
  std::erase_if(lost_, [&](const Lost& l) {
    const double since = time_s - l.seen_time_s;
    return since > options_.revive_max_s || since < 0;
  });
  std::vector<size_t> fresh;  // tracks reported for the first time now
  for (size_t n = 0; n < tracks_.size(); ++n)
    if (tracks_[n].confirmed && !tracks_[n].announced) fresh.push_back(n);
  for (size_t n : fresh) tracks_[n].announced = true;  // (a fresh track is seen now: never a candidate)
  if (options_.revive_max_s <= 0 || fresh.empty()) return;
  // Candidates: ended tracks, and live ones no longer reported (they coast
  // on, unseen), each within its gate of a fresh track; nearest pairs first.
  auto gate = [&](double since_s) {
    return std::min(options_.revive_max_mm, options_.revive_gate_mm + options_.revive_speed_mm_s * since_s);
  };
  std::vector<std::tuple<double, size_t, int>> pairs;  // distance, fresh track, candidate (lost k: -1 - k; live: index)
  for (size_t n : fresh) {
    const cv::Point3d& p = tracks_[n].tip.position;
    for (size_t k = 0; k < lost_.size(); ++k) {
      const double d = cv::norm(p - lost_[k].seen_at);
      if (d <= gate(time_s - lost_[k].seen_time_s)) pairs.emplace_back(d, n, -1 - static_cast<int>(k));
    }
    for (size_t k = 0; k < tracks_.size(); ++k) {
      const Track& old = tracks_[k];
      if (!old.announced || old.hits + old.id_hits < options_.revive_min_hits ||
          old.tip.missed_frames <= options_.report_missed_frames)
        continue;
      const double d = cv::norm(p - old.seen_at), since = time_s - old.seen_time_s;
      if (since >= 0 && since <= options_.revive_max_s && d <= gate(since)) pairs.emplace_back(d, n, static_cast<int>(k));
    }
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<char> fresh_done(tracks_.size(), 0), lost_taken(lost_.size(), 0), live_taken(tracks_.size(), 0);
  for (const auto& [d, n, c] : pairs) {
    if (fresh_done[n] || (c < 0 ? lost_taken[-1 - c] : live_taken[c])) continue;
    fresh_done[n] = 1;
    Track& t = tracks_[n];
    if (c < 0) {
      const Lost& l = lost_[-1 - c];
      lost_taken[-1 - c] = 1;
      t.tip.id = l.id;
      t.id_hits = l.hits;
    } else {
      // The old track ends here: its finger is the new one.
      Track& old = tracks_[c];
      live_taken[c] = 1;
      t.tip.id = old.tip.id;
      t.id_hits = old.hits + old.id_hits;
    }
  }
  for (size_t k = lost_.size(); k-- > 0;)
    if (lost_taken[k]) lost_.erase(lost_.begin() + static_cast<std::ptrdiff_t>(k));
  for (size_t k = tracks_.size(); k-- > 0;)
    if (live_taken[k]) tracks_.erase(tracks_.begin() + static_cast<std::ptrdiff_t>(k));
}

}  // namespace mt::track
