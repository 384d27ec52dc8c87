#pragma once
// Fingertips tracked in 3D over time: persistent ids, a constant-velocity
// prediction that bridges a short gap (occlusion, a missed frame) instead of
// starting a new id, the sight line of the one camera that still sees a
// finger the others miss, the finger's yaw and pitch smoothed over time
// (they keep apart two fingers that come close while pointing differently),
// and touch/hover from the height above the glass with hysteresis so a touch
// does not flicker. A new track is reported once seen in frames in a row or
// by three cameras at once; two tips closer than a finger's thickness (or
// one right above another) are one, and none starts in the hand behind a
// tracked finger's knuckle (its fist ends round too). A finger lost for
// longer than a gap is bridged (hidden from all but one camera) and found
// again near where it was keeps its id: a new track, when first reported,
// takes the id of the nearest track lost there within a few seconds.

#include <optional>
#include <span>
#include <vector>

#include <opencv2/core.hpp>

#include "engine/core/camera.h"
#include "engine/core/option_table.h"
#include "engine/stereo/correspondence.h"

namespace mt::track {

struct TrackerOptions {
  double touch_mm = 3.0;          // touching at or below this height (spec default)
  double hysteresis_mm = 1.5;     // ... and released only above touch_mm + this
  double gate_mm = 20;            // a measurement farther than this from a track's prediction is not it
  double angle_weight_mm_per_deg = 0.3;  // direction disagreement counts like this much distance
  double max_missed_frames = 30;  // a track not seen for longer ends (its id is kept until then)
  double report_missed_frames = 3;  // ... but it is reported, by prediction, only this long
  double coast_min_hits = 4;      // ... and only once it was seen this many frames
  double confirm_frames = 2;      // a new track is reported after this many frames in a row
  double confirm_views = 3;       // ... or at once when this many cameras see it
  double confirm_cost = 0.8;      // ... or when its correspondence cost is below this (no silent camera, a close fit; 0: off)
  double confirm_clear_mm = 80;   // ... and no other track is this near
  double smoothing = 0.6;         // weight of the measurement in each update (0..1]
  double direction_outlier_deg = 15;     // a measured direction further than this from the track's ...
  double direction_outlier_weight = 0.1; // ... moves it by this fraction of smoothing only (1: as any other)
  double coast_decay = 0.5;       // a track not seen this frame keeps this fraction of its velocity [0..1]
  double single_view_gate_mm = 8; // a track no 3D tip continues follows a one-camera sight line this near its prediction (0: off)
  double single_view_min_hits = 20;   // ... if it was seen in 3D this many frames
  double single_view_max_frames = 10; // ... and for at most this many frames in a row
  double single_view_over_mm = 8; // a steady track's 3D match this far from its prediction gives way to a sight line within half of it (0: off)
  double single_view_steady = 0.25;   // ... steady: its velocity changed by at most this fraction last frame
  double single_view_drift_mm = 8;    // a track follows a sight line only while its speed along it, times how long since it was seen in 3D, stays within this (the line hides that motion; 0: off)
  double min_separation_mm = 15;  // two fingertips' lowest points are further apart (a finger is ~16 mm thick): closer is one tip seen twice
  double min_stack_mm = 20;       // ... and one tip right above another (within min_separation sideways) is further up than this
  double hand_behind_min_mm = 50;  // no new (and no young) track where a tracked finger's hand is: from this far behind its tip (along its yaw, over the glass),
  double hand_behind_max_mm = 140; // ... to this far (0: off),
  double hand_side_mm = 40;        // ... this far to either side of its line,
  double hand_rise_mm = 8;         // ... and this much higher than its tip or more
  double hand_min_hits = 10;       // ... behind a track seen in 3D this many frames, and now,
  double hand_max_pitch_deg = 70;  // ... pointing down at most this steeply (a steeper finger's hand is above it)
  double lone_hand_side_mm = 40;   // the same behind a tip only one camera sees: within this of the plane its finger lies in (0: off),
  double lone_hand_frames = 3;     // ... where that camera has shown the tip this many frames in a row,
  double lone_hand_max_hits = 5;   // ... ending young tracks seen in 3D fewer frames than this
  double revive_max_s = 10;       // a new track takes the id of one lost at most this long ago nearby (0: off)
  double revive_gate_mm = 20;     // ... lost this near its first position, plus
  double revive_speed_mm_s = 100; // ... this much per second it was gone,
  double revive_max_mm = 110;     // ... but never further than this
  double revive_min_hits = 6;     // ... if the lost one was seen in 3D this many frames
  // Throws std::invalid_argument naming the first field out of its range.
  void Check() const;
};

// Every threshold of the tracker with its unit, meaning and range: the
// settings file's "tracker" section and the GUI's sliders come from it.
using TrackerOptionInfo = OptionInfo<TrackerOptions>;
std::span<const TrackerOptionInfo> TrackerOptionTable();

struct TrackedTip {
  int id = 0;
  cv::Point3d position;           // display frame, mm (z = height above the glass)
  cv::Vec3d velocity_mm_s{0, 0, 0};
  cv::Vec3d acceleration_mm_s2{0, 0, 0};
  double yaw_deg = 0, pitch_deg = 0;
  bool has_direction = false;
  bool touching = false;
  int age_frames = 0, missed_frames = 0;
  bool predicted = false;         // not measured this frame
};

struct SightLine {
  cv::Vec3d origin, dir;  // display frame; dir unit
  // Unit, at right angles to dir: the side of the line its finger's knuckle
  // is on, from the tip's image direction (the plane of dir and this vector
  // holds the finger). Zero: unknown.
  cv::Vec3d knuckle{0, 0, 0};
  int frames = 1;  // frames in a row its camera has shown a lone tip here
};

class FingertipTracker {
 public:
  explicit FingertipTracker(TrackerOptions options = {});
  // Where the live tracks expect a tip at time_s (for correspondence's history cue).
  std::vector<cv::Point3d> Predict(double time_s) const;
  // One frame's 3D fingertips; returns the confirmed tracks.
  // rays: the sight lines (display frame, unit direction) of the tips that
  // only one camera sees this frame (detections no 3D fingertip used). A
  // track no 3D fingertip continues follows a ray that passes its
  // prediction within single_view_gate_mm: to the ray's point nearest the
  // prediction (the depth along the ray is the prediction's).
  std::vector<TrackedTip> Update(double time_s, const std::vector<stereo::Fingertip3d>& measurements,
                                 const std::vector<SightLine>& rays = {});
  const TrackerOptions& options() const { return options_; }

 private:
  struct Track {
    TrackedTip tip;
    double last_time_s = 0;
    int hits = 0;
    int streak = 0;              // frames in a row it was measured in 3D
    bool confirmed = false;      // seen confirm_frames in a row, or by confirm_views cameras at once
    int single_view_frames = 0;  // in a row, followed along one camera's sight line
    cv::Vec3d velocity_3d_mm_s{0, 0, 0};  // its velocity when last measured in 3D ...
    double time_3d_s = 0;                 // ... and when that was
    bool announced = false;      // reported once (its id settled)
    bool at_once = false;        // confirmed in its first frame by its cost (confirm_cost): its id may come back however few its hits
    int id_hits = 0;             // hits of the tracks its id was revived from (see revive_min_hits)
    cv::Point3d seen_at;         // where it was last measured (3D or along a sight line)
    double seen_time_s = 0;
  };
  // A lost track whose id a new one may take (see revive_max_s).
  struct Lost {
    int id = 0, hits = 0;
    cv::Point3d seen_at;
    double seen_time_s = 0;
  };
  // Whether p stands where the hand of the tip only one camera sees along l
  // may be (lone_hand_side_mm).
  bool HandOfLoneTip(const SightLine& l, const cv::Point3d& p) const;
  // A new track, reported for the first time, takes the id of the nearest
  // track lost near where it appears (ended, or no longer reported).
  void Revive(double time_s);
  std::vector<Lost> lost_;
  // Whether a track measured this many frames in a row, by this many cameras now, is reported.
  bool Confirms(int frames_in_a_row, int views) const;
  TrackerOptions options_;
  std::vector<Track> tracks_;
  int next_id_ = 0;
};

// yaw (deg, display frame, atan2(dy, dx)) and pitch (deg down into the glass)
// of a unit direction knuckle to tip.
void DirectionAngles(const cv::Vec3d& dir, double* yaw_deg, double* pitch_deg);
// The inverse: the unit direction of a finger with that yaw and pitch.
cv::Vec3d DirectionFromAngles(double yaw_deg, double pitch_deg);
// Where a camera sees that finger point, knuckle to tip, as an image angle
// atan2(dy, dx) (deg): the detector's yaw_deg for a finger ending at tip.
double ImageYawDeg(const CameraModel& camera, const cv::Point3d& tip_in_display, const cv::Vec3d& dir);

}  // namespace mt::track
