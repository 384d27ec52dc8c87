#pragma once
// Reflection pairing: an edge is useful only if its mirror image in the glass
// is found. The two lines lean by opposite angles about the local mirror
// direction, their nearest end points lie close across the mirror line and,
// with a calibration, the point they imply (camera + mirrored camera) lies
// above the display, below the highest hover.

#include <optional>
#include <vector>

#include "engine/mirror/edge_lines.h"
#include "engine/mirror/mirror_geometry.h"

namespace mt::mirror {

// Maps a line's coordinates to full-resolution pixels: full = p * scale + offset.
struct LineFrame {
  double scale = 1;
  cv::Point2d offset{0, 0};
  cv::Point2d ToFull(const cv::Point2d& p) const { return p * scale + offset; }
};

struct PairOptions {
  double angle_deg = 12;        // |angle(finger) + angle(reflection)| about the mirror direction
  double dx_px = 10;            // full-resolution pixels between the nearest end points, across
  double max_gap_px = 200;      // rows between them (full resolution)
  double max_height_mm = 40;    // with geometry: highest implied point
  double min_height_mm = -6;    // with geometry: allowed noise below the glass
  double display_margin_mm = 15;
};

struct ReflectionPair {
  int finger = -1;              // index of the upper line (the finger's edge)
  int reflection = -1;          // index of the lower line (its reflection)
  cv::Point2d finger_end_px;    // full-resolution: bottom of the finger edge
  cv::Point2d reflection_end_px;  // full-resolution: top of the reflection edge
  double mirror_deg = 0;        // local mirror direction
  double angle_error_deg = 0;
  double dx_px = 0;
  double cost = 0;              // 0 perfect, 2 at the thresholds
  std::optional<MirrorPoint> mirror;  // the point the end points imply (with geometry)
};

// Each line takes part in at most one pair; the cheapest pairs win.
std::vector<ReflectionPair> PairReflections(const std::vector<EdgeLine>& lines, const MirrorGeometry* geometry,
                                            const LineFrame& frame, const PairOptions& options);

}  // namespace mt::mirror
