#pragma once
// The per-camera 2D finger pipeline (the mirror tracker's multi-resolution
// design). Low resolution, 1/factor of each side: frame differencing for
// interest areas, vertical-only Sobel, unidirectional vertical region
// growing, lines, joining of broken edges, reflection pairing. High
// resolution, only inside windows around those pairs: Canny with
// non-maximum suppression, lines again (horizontal ones dropped),
// finger/reflection pairs, then each finger's two edges give the fingertip
// and its pointing direction. The tip is the lowest point of the finger's
// own area, grown from between its edges within the corridor they bound and
// stopped by Canny edges; it counts when that area ends in a rounded end,
// differs from the background and is not a fist's or palm's wider skin
// (corrected to the tip point closest to the glass, along the mirror
// direction). Fingers whose sides the pairing missed get windows from the rounded
// lower ends of the low-resolution Canny curves, where they are a
// fingertip's width.
//
// Stateful: the background model and last frame's tips carry over between
// frames of one camera. Every stage's output stays readable for overlays.

#include <array>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "engine/mirror/detector_options.h"
#include "engine/mirror/edge_lines.h"
#include "engine/mirror/fast_image.h"
#include "engine/mirror/mirror_geometry.h"
#include "engine/mirror/reflection_pairs.h"

namespace mt::mirror {

struct Detection {
  cv::Point2d tip_px;        // full-resolution pixel where this camera sees the fingertip point
  double yaw_deg = 0;        // image direction knuckle to tip, atan2(dy, dx)
  double score = 0;          // 0..1
  double width_px = 0;       // finger width at the tip
  int left_pair = -1, right_pair = -1;  // indices into DetectorStages::low_pairs
  int window = -1;           // index into DetectorStages::rois / low_fingers
  bool slant_inset = false;  // its tip passed the inset test only by its finger's slant (slant_inset_share)
};

// kWindows: the low-resolution fingers (paired, single-edge, unreflected,
// lone-edge and rounded-end windows); kHighResEdges: grey, Sobel, Canny,
// skin and lines over the box of each group of overlapping windows; kTips:
// each window's edges refined, its area grown, its tip tested.
enum class Stage { kLowRes, kInterest, kEdges, kLines, kPairs, kWindows, kHighResEdges, kTips, kCount };
inline constexpr const char* kStageNames[] = {"downscale", "interest", "edges",          "lines",
                                              "pairs",     "windows",  "high-res edges", "tips"};

// A finger as the low-resolution pass sees it: two edges with reflections,
// a finger's width apart.
struct LowResFinger {
  int left_pair = -1, right_pair = -1;   // indices into low_pairs
  EdgeLine left, right;                  // full-resolution coordinates
  double width_px = 0;
  bool single_edge = false;              // the other edge is a guess of typical width
  int seen_side = 0;                     // single_edge: which edge was seen, left (-1) or right (+1)
  bool from_cup = false;                 // no paired edges: a rounded lower end of a low-resolution curve
  bool unreflected = false;              // two edges a finger's width apart whose reflections were not found
  bool from_track = false;               // last frame's finger, looked at again where it was
  int track_frames = 0;                  // from_track: frames since a window of another kind found it
  cv::Point2d last_tip{-1, -1};          // in the detector's state: where last frame's tip was
  cv::Rect roi;                          // its high-resolution window
};

// Whether a colour (B, G, R; a pixel or a mean) has the chromaticity of skin
// by the detector's min/max_skin_r and _g (normalised r = R/(R+G+B), g
// likewise), compared without dividing: r >= min_r <=> R >= min_r (R+G+B).
// T = float for pixels (the detector's inner loop), double for means.
template <class T>
inline bool IsSkinColour(T b, T g, T r, const DetectorOptions& o) {
  const T sum = b + g + r;
  return sum > 0 && r >= static_cast<T>(o.min_skin_r) * sum && r <= static_cast<T>(o.max_skin_r) * sum &&
         g >= static_cast<T>(o.min_skin_g) * sum && g <= static_cast<T>(o.max_skin_g) * sum;
}
inline bool IsSkinColour(const cv::Scalar& bgr, const DetectorOptions& o) { return IsSkinColour(bgr[0], bgr[1], bgr[2], o); }

// 255 where a pixel of an 8-bit BGR image is skin-coloured (IsSkinColour<float>,
// the same arithmetic), 0 elsewhere. The detector computes it once over the
// box of each group of a frame's windows; each window's tip finder takes a view.
void SkinMask(const cv::Mat& bgr, const DetectorOptions& o, cv::Mat& out);

// Whether a pixel of the 3x3 around p (clamped to the image) of an 8-bit BGR
// image is skin-coloured (IsSkinColour<float>): one pixel's noise does not
// decide.
bool SkinNear(const cv::Mat& bgr, cv::Point p, const DetectorOptions& o);

// The horizontal run of pixels through p (8-bit BGR) that are skin-coloured
// (IsSkinColour<float>) and not on an edge of `edges` (CV_8U, placed at
// `edges_origin`; outside it only the colour counts), at most limit_px to
// each side of p: its length in pixels, 0 when p itself is not such a pixel.
// With `dx` (CV_16S, the horizontal Sobel 3x3 gradient over the same pixels
// as `edges`, 4 per grey level), an edge stops the run only where |dx| is at
// least o.end_run_edge_grey grey levels (all edges when that is 0).
int SkinRunPx(const cv::Mat& bgr, cv::Point p, const cv::Mat& edges, cv::Point edges_origin, int limit_px,
              const DetectorOptions& o, const cv::Mat& dx = cv::Mat());

// What became of one high-resolution window (why it gave no tip).
// No area: its seed lay on an edge, off skin or outside the window; it grew
// too small; or it ran out of the window's lower border (no end seen).
enum class WindowOutcome {
  kTooNarrow, kNoSeed, kSmallArea, kNoEnd, kFlatEnd, kBackground, kNotSkin, kWideEnd, kLowScore, kTip, kCount
};
inline constexpr const char* kWindowOutcomeNames[] = {"too narrow", "no seed",    "small area", "no end",    "flat end",
                                                      "background", "not skin",   "wide end",   "low score", "tip"};

struct DetectorStages {
  int factor = 4;
  cv::Mat low_grey;                      // CV_8U, low resolution
  cv::Mat interest;                      // CV_8U 0/255, low resolution
  cv::Mat change;                        // CV_32F, low resolution: |grey - background| (exposure matched)
  cv::Mat low_edges;                     // CV_8S -1/0/+1, low resolution
  std::vector<EdgeChain> low_regions;    // low-resolution coordinates
  std::vector<EdgeLine> low_lines;       // before joining, low-resolution coordinates
  std::vector<EdgeLine> low_joined;      // after joining
  std::vector<ReflectionPair> low_pairs; // indices into low_joined
  std::vector<LowResFinger> low_fingers;
  std::vector<cv::Rect> rois;            // full-resolution windows, one per low-resolution finger
  std::vector<cv::Mat> roi_canny;        // CV_8U per window (a view of the detector's buffer: valid until its next Process or Rerun)
  std::vector<cv::Mat> roi_fill;         // CV_8U per window: the finger's own area (empty: none grown; a view of the detector's buffer, as roi_canny)
  std::vector<WindowOutcome> roi_outcome;  // per window
  std::vector<cv::Point2d> roi_bottom;   // per window: the area's lowest point (-1, -1: none)
  std::vector<EdgeLine> high_lines;      // full-resolution coordinates
  std::vector<Detection> tip_candidates; // every window's tip, before one per fingertip and reflection ends
  std::vector<Detection> detections;
  std::array<double, static_cast<int>(Stage::kCount)> stage_ms{};
  double total_ms = 0;
  bool first_frame = false;              // no background yet: the whole image was of interest
  int background_frames = 0;             // frames the background has been learned over before this one
};

// The finger's own area, the high-resolution tip finder: grown from a point
// between its two edges (0.6 widths above where they end) to 4-neighbours
// within `step` per channel, kept inside the corridor the edges bound
// (extended along them) and stopped by the window's Canny edges. A finger is
// one surface in front of whatever lies behind it, so its area crosses the
// background edges it hides and ends at its rounded end, against the
// background or the dimmer reflection where it touches the glass. It grows on
// past a shading edge across the rounded end (a small region below of the
// body's chromaticity) and is cut at the waist where a touching finger's area
// ran on into its reflection's.
// window: the image inside roi (grey or BGR); edges: its Canny map; dy: its
// vertical Sobel (CV_16S; empty: no sub-pixel step); lines and y_end in
// full-resolution pixels. nullopt when the seed lies on an edge or
// outside the window, the area is smaller than 0.3 width^2, or it runs out of
// the window's lower border (no end seen). With a `skin` mask (SkinMask of
// the window; empty: none), a pixel whose chromaticity is not skin's is a
// barrier too: the area does not run on into the glass or the reflection.
// With merge_chroma > 0, the parts next to the area across a thin edge
// (shading, a highlight) whose mean chromaticity is within merge_chroma of
// the area's join it.
// The 4-connected area of a window (8-bit grey or BGR) grown from `seed`
// to neighbours within `step` (floored) in every channel, over the free (0)
// pixels of `mask` (cv::floodFill's layout: one pixel larger all round, its
// border nonzero), which it sets to `value`. The same area cv::floodFill
// finds with a floating range and FLOODFILL_MASK_ONLY, without its per-call
// pass over the whole mask; it also sums the area's colour. `filled` is
// set to the area's pixels (window coordinates).
struct Flood {
  int area = 0;
  cv::Rect box;      // window coordinates
  cv::Scalar sum;    // of the area's pixels, per channel
};
Flood FloodFill4(const cv::Mat& window, cv::Mat& mask, cv::Point seed, double step, uint8_t value,
                 std::vector<cv::Point>& filled);

struct Fill {
  cv::Point2d bottom;         // full resolution: mean column of the lowest row; the brightness step below it (sub-pixel)
  double width_fraction = 0;  // of the corridor's width, at the seed row
  double cap_fraction = 0;    // of the corridor's width, a tenth of the width above the lowest row (round end: small)
  double cap_of_widest = 0;   // of the area's widest row, a tenth of that width above the lowest row (round: about 0.6, flat: 1)
  int widest_px = 0;          // the area's widest row (pixels)
  cv::Mat mask;               // CV_8U, window size, 255 inside
};
// why (optional): set to kNoSeed, kSmallArea or kNoEnd when it returns nullopt.
// mask_out (optional, CV_8U of the window's size, e.g. a view of the caller's
// buffer): the area is written there and Fill::mask is that view, not a new
// image.
std::optional<Fill> FillFinger(const cv::Mat& window, const cv::Mat& edges, const cv::Mat& dy, const cv::Rect& roi,
                               const EdgeLine& left, const EdgeLine& right, double y_end, double width_px, double step,
                               const cv::Mat& skin = cv::Mat(), double merge_chroma = 0, WindowOutcome* why = nullptr,
                               double end_chroma = 0, const cv::Mat& mask_out = cv::Mat());

// Whether the Canny curves of a window (`edges`) end in a rounded end within
// 3 px of `bottom` (window pixels) as tight as a finger's of width
// `width_px`: a curve's lowest point from which, width_px steps along it on
// either side (one side left, one right), it has risen by rise * width_px.
// A half circle of that width rises about 0.75 of it; the corners of a flat
// end as wide, or the broad round of a hand's edge, 0.5 or less. The
// detector asks it of an area whose end looked flat: a corridor narrower than
// the finger clips the area, not the finger's end.
bool RoundEndUnder(const cv::Mat& edges, const cv::Point2d& bottom, double width_px, double rise);

// Of the rows of an area (a mask placed at `origin`, full resolution) that
// lie within an edge's rows, the fraction whose outermost pixel on `side`
// (-1 left, +1 right) lies within tolerance_px of the edge: a finger's area
// runs along the edge it was found by. 0 when no row does.
double EdgeSupport(const cv::Mat& mask, cv::Point origin, const EdgeLine& edge, int side, double tolerance_px);

// Whether a window's area (CV_8U, the window `roi` of an image image_cols
// wide) reaches the image's left or right border in its lowest rows: from
// the row of bottom_y (image coordinates) up `rows` rows. Such an end is cut
// by the border, and its tip is where the area ends, not where a whole
// rounded end would put it.
bool EndCutByBorder(const cv::Mat& area, const cv::Rect& roi, int image_cols, double bottom_y, double rows);

// The middle column of a rounded end: the median, over the area's lowest
// row and the `rows` above it, of each row's middle between its leftmost and
// rightmost pixel of the area (CV_8U, nonzero inside). The lowest row is the
// first with a pixel at or above from_row (default: the last row). -1 when
// there is none.
double EndChordCentre(const cv::Mat& area, int rows, int from_row = 1 << 30);

// The finger's image direction from its area: the slope m (x = m y + b,
// window pixels) of the line through the middles of the area's rows from
// half a width above bottom_y (the rounded end's rows lean however the end
// is lit) up to `widths` widths. The edges a window was built on are often
// one side's, the scene's or another finger's: on seeds 7 and 62 their mean
// slope was more than 30 deg off for 18% of the tips found (a lone edge's:
// 23%), the area's midline for 12% (16%). None with too few rows.
std::optional<double> AreaAxisSlope(const cv::Mat& area, double bottom_y, double width_px, double widths);

// One detection per fingertip: windows overlap (and a single edge is tried
// on both sides). Lowest first, a detection is dropped when it lies within
// half a finger's width of one kept, or (tip_in_area_drops) inside a kept
// one's area (areas[k.window], the window rois[k.window]'s fill mask): the
// same finger's area stopped higher up by an edge across it (a band
// behind meeting its outline) that the lower one's area grew past. The
// detections within half a width of a kept one whose tips lie at most
// tip_merge_px higher are the same end seen through other corridors: the
// kept tip's column is the mean of theirs and its own. Detections marked
// slant_inset take part in none of this: each counts, after the others,
// only where no kept tip is of its finger.
std::vector<Detection> OnePerFingertip(std::vector<Detection> detections, const std::vector<cv::Rect>& rois,
                                       const std::vector<cv::Mat>& areas, const DetectorOptions& o);

// A finger's reflection runs on below its tip, the finger mirrored about
// the glass, and where it ends (its far end, or where the reflected hand
// cuts it) it is round as well: two cameras' such ends can meet in a ghost
// that the third camera cannot see. Drops each detection that lies down a
// higher-scoring detection's reflection: reflection_end_min_widths to _max
// of that one's widths along the reflection's axis, within
// reflection_end_across_widths of it. The axis is the finger's direction
// (knuckle to tip, the detection's yaw) mirrored about the mirror direction
// m at the tip: along m the same, across it reversed. (A false tip up a
// finger whose true tip lies below it scores lower than that one more often
// than not.)
void DropReflectionEnds(std::vector<Detection>& detections, const MirrorGeometry& geometry, const DetectorOptions& o);

class CameraDetector {
 public:
  // geometry: the camera's calibration and the display; without it the 3D
  // checks (height, display bounds, width in mm) are skipped.
  // factor: low-resolution downscale (4 in the published design; 1 runs the
  // same pipeline at full resolution).
  CameraDetector(DetectorOptions options, std::optional<MirrorGeometry> geometry, int factor = 4);

  // Runs every stage on one frame (8-bit BGR or grey) and returns them.
  const DetectorStages& Process(const cv::Mat& image);
  // Runs the frame again with other options, from the same background state
  // (the GUI's instant re-run of a paused frame).
  const DetectorStages& Rerun(const cv::Mat& image, const DetectorOptions& options);

  void SetOptions(const DetectorOptions& options);
  const DetectorOptions& options() const { return options_; }
  const DetectorStages& stages() const { return stages_; }
  const std::optional<MirrorGeometry>& geometry() const { return geometry_; }
  // How far the last frame differs from the learned background around a
  // full-resolution pixel: the most over the 3x3 low-resolution pixels about
  // it (grey levels, exposure matched). Infinity while there is no
  // background to speak of (the first change_warmup_frames frames, hands
  // and all), or outside the image.
  double ChangeNear(const cv::Point2d& px) const;
  void Reset();

 private:
  struct State {
    cv::Mat background;   // CV_32F low resolution
    cv::Mat background_rg;  // CV_32F low resolution: R - G (colour cameras, chroma_background)
    cv::Mat previous;     // CV_8U low resolution
    std::vector<LowResFinger> last_fingers;  // the fingers last frame's tips came from (refined edges, last_tip)
    int background_frames = 0;  // frames the background has been learned over (0: it is the first frame)
  };
  static void CopyState(const State& from, State& to);
  const DetectorStages& Run(const cv::Mat& image, State& state);
  void Interest(State& state, const cv::Mat& image);
  // R - G of a colour frame at low resolution into buffers_.low_rg (false for grey).
  bool LowRedMinusGreen(const cv::Mat& image);
  void LowResLines();
  void HighRes(const cv::Mat& image);

  DetectorOptions options_;
  std::optional<MirrorGeometry> geometry_;
  int factor_;
  State state_, before_last_;
  std::vector<LowResFinger> refined_;  // per window: its finger with the high-resolution edges
  // Full-frame buffers the high-resolution stages write views of, reused
  // between frames: allocating them per frame cost more in page faults than
  // Canny itself (detector_bench).
  struct Buffers {
    cv::Mat grey, box_dx, box_dy, box_edges, box_skin;  // grey: the whole frame's; box_*: written in each window group's box
    // ... and the same of the image smoothed for noise, in the boxes of the groups that hold a noisy window
    cv::Mat smooth_bgr, smooth_grey, smooth_dx, smooth_dy, smooth_edges, smooth_skin;
    std::vector<uint8_t> areas;                           // every window's area (DetectorStages::roi_fill: views of it)
    cv::Mat low_dx, low_dy;                               // the low-resolution image's gradients (its Canny curves)
    cv::Mat low_bgr, low_skin;                            // the frame sampled at low resolution, and its skin mask
    cv::Mat low_rg, low_rg_change, low_rg_dx;             // CV_32F: R - G, each block's mean, and |that - its background|
    CannyScratch canny;
    std::vector<int16_t> sobel_rows;                      // Sobel3x3's scratch
    std::vector<int16_t> rg_row_sums;                     // BlockMeanRedMinusGreen's scratch
  } buffers_;
  DetectorStages stages_;
};

}  // namespace mt::mirror
