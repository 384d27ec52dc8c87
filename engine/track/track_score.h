#pragma once
// Tracks scored against a session's ground truth, frame by frame: a
// fingertip seen unhidden by at least two cameras should be tracked within
// match_mm; recall, precision, 3D RMS of the matches, touch/hover right away
// from the threshold (|z - touch| > margin), id switches.

#include <array>
#include <cmath>
#include <map>
#include <vector>

#include "engine/io/csv.h"
#include "engine/track/tracker.h"

namespace mt::track {

// Where a ground-truth tip's track id changed: in `frame` it was matched to
// track `to`, last time (any earlier frame) to track `from`.
struct IdSwitch {
  int frame = 0, truth_id = 0, from = 0, to = 0;
};

// The tips scored within one band of height above the glass.
struct HeightBand {
  int truths = 0, matched = 0;
  double sum_sq_mm = 0;
  double Recall() const { return truths ? double(matched) / truths : 1.0; }
  double RmsMm() const { return matched ? std::sqrt(sum_sq_mm / matched) : 0.0; }
};

struct TrackScore {
  // Bands of the truth's height: [0, 3], (3, 10], (10, 20] and above 20 mm
  // (a high hover's reflection lies far from it and is often out of view).
  static constexpr int kHeightBands = 4;
  static constexpr double kHeightBandTopMm[kHeightBands - 1] = {3, 10, 20};
  static int HeightBandOf(double z_mm);
  int truths = 0, matched = 0, reported = 0;
  std::array<HeightBand, kHeightBands> by_height{};
  double sum_sq_mm = 0;
  int touch_scored = 0, touch_right = 0;
  int id_switches = 0;
  std::vector<IdSwitch> switches;  // each of them
  double seconds = 0;
  // Per matched tip whose track has a direction: how far its yaw and pitch
  // are from the truth's (deg; yaw on the circle, 0..180).
  std::vector<double> yaw_errors_deg, pitch_errors_deg;
  double Recall() const { return truths ? double(matched) / truths : 1.0; }
  double Precision() const { return reported ? double(matched) / reported : 1.0; }
  double RmsMm() const { return matched ? std::sqrt(sum_sq_mm / matched) : 0.0; }
  double TouchAccuracy() const { return touch_scored ? double(touch_right) / touch_scored : 1.0; }
  double IdSwitchesPerMinute() const { return seconds > 0 ? id_switches * 60.0 / seconds : 0.0; }
  double YawErrorDeg(double quantile) const { return Quantile(yaw_errors_deg, quantile); }
  double PitchErrorDeg(double quantile) const { return Quantile(pitch_errors_deg, quantile); }
  // The value at that fraction of the sorted values (nearest rank; 0 when empty).
  static double Quantile(std::vector<double> values, double quantile);
};

class TrackScorer {
 public:
  TrackScorer(std::vector<GroundTruthTipRow> truth, std::vector<GroundTruthViewRow> views, int cameras_needed = 2,
              double match_mm = 10, double touch_mm = 3, double touch_margin_mm = 1.5);
  // One frame's confirmed tracks.
  void Add(int frame, double frame_seconds, const std::vector<TrackedTip>& tracks);
  const TrackScore& score() const { return score_; }

 private:
  std::map<int, std::vector<GroundTruthTipRow>> truth_;
  std::map<int, std::map<int, int>> views_;  // frame -> id -> unhidden views
  int cameras_needed_;
  double match_mm_, touch_mm_, margin_mm_;
  std::map<int, int> last_track_;  // truth id -> track id
  TrackScore score_;
};

}  // namespace mt::track
