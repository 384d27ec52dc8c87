#pragma once
// Edges as lines, shared by the low- and high-resolution passes (Walter &
// co., "Mirror tracker" design): unidirectional region growing along the
// vertical, a line per region in the form x = m y + b (stable for the
// near-vertical edges of fingers seen from a low camera), and joining of
// broken edges. Coordinates are those of the image the edges came from.

#include <vector>

#include <opencv2/core.hpp>

namespace mt::mirror {

// One region: at most one pixel per row, rows y0, y0+1, ... consecutive.
struct EdgeChain {
  int sign = 0;                 // +1: dark to bright left to right, -1: bright to dark
  int y0 = 0;                   // first row
  std::vector<int> xs;          // column in each row
  std::vector<int> strengths;   // |dI/dx| (Sobel units) in each row
  int y1() const { return y0 + static_cast<int>(xs.size()) - 1; }
};

struct EdgeLine {
  double m = 0, b = 0;          // x = m y + b
  double y0 = 0, y1 = 0;        // rows covered, y0 <= y1
  int sign = 0;
  double strength = 0;          // mean |dI/dx| over its pixels
  double rms_px = 0;            // fit residual
  int support = 0;              // pixels
  // An end cut by the window or the interest mask is not a real end of the
  // edge: it cannot be where a finger meets its reflection.
  bool open_top = false, open_bottom = false;
  // Least-squares sums, so joined lines refit exactly.
  double n = 0, sy = 0, syy = 0, sx = 0, sxy = 0, sxx = 0;

  double X(double y) const { return m * y + b; }
  cv::Point2d Top() const { return {X(y0), y0}; }
  cv::Point2d Bottom() const { return {X(y1), y1}; }
  double AngleDeg() const;      // from the image vertical, positive when x grows downwards
  void Refit();                 // m, b, rms from the sums
};

// Grows regions from edge pixels: `sign` is CV_8S (-1, 0, +1 per pixel),
// `strength` CV_16S (dI/dx or |dI/dx|: its magnitude is taken). A region only grows downwards from its last
// pixel to a same-signed pixel within one column, so where the end of one
// edge touches the middle of another they stay two regions (unlike 4-way
// growing). Regions shorter than min_rows are dropped.
std::vector<EdgeChain> GrowVerticalRegions(const cv::Mat& sign, const cv::Mat& strength, int min_rows);
// The same for an unsigned edge map (CV_8U, nonzero: an edge, such as a
// Canny map): every edge pixel counts as +1.
std::vector<EdgeChain> GrowVerticalRegionsUnsigned(const cv::Mat& edges, const cv::Mat& strength, int min_rows);

struct LineFitOptions {
  int min_rows = 5;
  double split_residual_px = 1.0;
  double split_strength_ratio = 1.8;
};
// One line per region; a region is split where its edge strength steps (a
// finger above its dimmer reflection) and, recursively, at its kink while the
// fit is off by more than split_residual_px.
std::vector<EdgeLine> FitLines(const std::vector<EdgeChain>& chains, const LineFitOptions& options);

struct JoinOptions {
  double angle_deg = 8;
  double distance_px = 1;
  double gap_px = 6;
  double strength_ratio = 1.8;  // lines of very different strength are two objects
};
// Joins broken edges: same sign, directions within angle_deg, each end within
// distance_px of the other's line, end points within gap_px (rows).
std::vector<EdgeLine> JoinBrokenLines(std::vector<EdgeLine> lines, const JoinOptions& options);

}  // namespace mt::mirror
