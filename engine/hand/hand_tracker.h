#pragma once
// The depth-camera hand tracker (the second published system): one depth +
// colour camera, an open hand in front of it.
//
// Per frame: depth threshold (nearest surface of some size + a band), skin
// AND depth when a skin model is known, the largest connected component,
// Gaussian smoothing of that mask, its outer contour, Douglas-Peucker
// simplification, fingertips by the angle test between neighbouring contour
// points (convex, far from the palm), the palm centre (centre of the largest
// inscribed circle: thin fingers cannot hold it), finger identity by angle
// around the palm (thumb at the end with the wider gap), and over frames a
// 4-frame fit that smooths each named tip and predicts one missed for a
// frame or a few. Tips get 3D positions from depth and the intrinsics.
//
// Skin: with use_skin, the tracker calibrates its own skin model from the
// first frame with a hand (three or more tips): colour inside the depth-segmented hand is the
// sample, colour outside it the background frame (no user effort).

#include <array>
#include <deque>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "engine/core/option_table.h"
#include "engine/hand/skin_model.h"
#include "engine/io/session.h"

namespace mt::hand {

inline constexpr std::array<const char*, 5> kFingers = {"thumb", "index", "middle", "ring", "little"};

struct HandOptions {
  double depth_band_mm = 100;      // the hand: from its nearest surface to this much farther
  double min_depth_mm = 150;       // nearer or farther readings are ignored
  double max_depth_mm = 1500;
  double min_hand_area_frac = 0.004;  // of the image; smaller nearest blobs are speckle
  double use_skin = 1;             // 1: hand = depth AND skin once a skin model is calibrated
  double smooth_sigma_px = 1.0;    // Gaussian smoothing of the hand mask (at 320x240; scales)
  double dp_epsilon_px = 2.0;      // Douglas-Peucker tolerance (at 320x240; scales)
  double tip_angle_deg = 90;       // widest angle at a fingertip between its contour neighbours
  double tip_span_palm = 0.45;     // those neighbours lie this many palm radii along the contour
  double tip_min_palm_dist = 1.2;  // a tip is at least this many palm radii from the palm centre
  double average_frames = 4;       // frames in each tip's smoothing fit
  double max_missed_frames = 3;    // a tip not seen is predicted for at most this many frames
  void Check() const;
};

using HandOptionInfo = OptionInfo<HandOptions>;
std::span<const HandOptionInfo> HandOptionTable();

struct NamedTip {
  int finger = -1;            // index into kFingers
  cv::Point2d px;             // smoothed image position
  cv::Point3d point_mm;       // depth camera frame
  bool predicted = false;     // not seen this frame: from its recent track
};

struct HandResult {
  cv::Mat depth_mask, skin_mask, hand_mask;  // CV_8U 0/255
  cv::Rect box;                              // where the hand mask was worked on
  std::vector<cv::Point> contour;            // outer contour of the smoothed hand
  std::vector<cv::Point> polygon;            // Douglas-Peucker simplification
  std::vector<cv::Point2d> raw_tips_px;      // this frame's tips before naming and smoothing
  std::optional<cv::Point2d> palm_px;
  double palm_radius_px = 0;
  double near_mm = 0;                        // depth of the hand's nearest surface
  std::vector<NamedTip> tips;                // named, smoothed, with 3D
  bool skin_calibrated = false;
  double ms = 0;
  std::array<double, 4> stage_ms{};          // candidates, skin + smoothing, outline + tips, names + 3D
};

class HandTracker {
 public:
  HandTracker(HandOptions options, DepthIntrinsics intrinsics, double depth_units_mm = 1.0);
  // depth: CV_16U; colour: CV_8UC3 registered to it, or empty.
  const HandResult& Process(const cv::Mat& color, const cv::Mat& depth);
  const HandResult& result() const { return result_; }
  void SetSkinModel(std::optional<HistogramSkinModel> model) { skin_ = std::move(model); }
  void Reset();        // forget the tracks and the self-calibrated skin model
  void ResetTracks();  // forget the tracks only (a jump in time)
  bool has_skin_model() const { return skin_.has_value(); }

 private:
  struct Candidate {
    cv::Mat mask;  // CV_8U 0/255
    cv::Rect box;
    double near_mm = 0;
  };
  static constexpr int kMaxCandidates = 3;
  struct CandidateSearch {
    cv::Mat free_mask;             // valid readings not yet in a band
    std::vector<int> hist;         // per raw depth value
    std::vector<Candidate> pending;
    int bands = 0, taken = 0;
  };
  // The next blob to try as the hand, nearest band first; nullopt after
  // kMaxCandidates or when nothing large is left.
  std::optional<Candidate> NextCandidate(const cv::Mat& depth, CandidateSearch& search) const;
  void Segment(const cv::Mat& color, const Candidate& candidate);
  void CalibrateSkin(const cv::Mat& color, const cv::Mat& hand);
  void FindTips();
  void NameAndSmooth(const cv::Mat& depth);

  HandOptions options_;
  DepthIntrinsics intrinsics_;
  double depth_units_mm_;
  std::optional<HistogramSkinModel> skin_;
  struct Track {
    std::deque<std::pair<int, cv::Point2d>> seen;  // (frame, px)
    int last_seen = -1000;
  };
  std::array<Track, 5> tracks_;
  int frame_ = 0;
  int thumb_side_ = 0;  // +1 / -1: the side (about the hand's axis) the thumb was last seen on
  HandResult result_;
};

}  // namespace mt::hand
