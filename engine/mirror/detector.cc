#include "engine/mirror/detector.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>

#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>

#ifdef MT_X86_KERNELS
#include <immintrin.h>
#endif

namespace mt::mirror {

namespace {

using Clock = std::chrono::steady_clock;
double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// Writes the time from its construction to its end into `ms`.
struct StageTimer {
  double& ms;
  Clock::time_point t0 = Clock::now();
  explicit StageTimer(double& out) : ms(out) {}
  ~StageTimer() { ms = MsSince(t0); }
};

// Sobel 3x3 answers a step of d grey levels with 4 d.
constexpr double kSobelPerGrey = 4.0;

// A line in low-resolution coordinates in full-resolution ones.
EdgeLine Scaled(EdgeLine l, double f) {
  double o = (f - 1) * 0.5;
  l.b = l.b * f + o - l.m * o;
  l.y0 = l.y0 * f + o;
  l.y1 = l.y1 * f + o;
  l.n = 0;  // the sums no longer apply
  return l;
}

EdgeLine Shifted(EdgeLine l, double ox, double oy) {
  // x' = x + ox, y' = y + oy; keep the sums consistent for later refits.
  double n = l.n;
  l.sxx += 2 * ox * l.sx + n * ox * ox;
  l.sxy += ox * l.sy + oy * l.sx + n * ox * oy;
  l.syy += 2 * oy * l.sy + n * oy * oy;
  l.sx += n * ox;
  l.sy += n * oy;
  l.b = l.b + ox - l.m * oy;
  l.y0 += oy;
  l.y1 += oy;
  return l;
}

// Thinned vertical edges: |dI/dx| above the threshold and a maximum along its
// row, inside the mask (if any). Unsigned (all +1): the background behind a
// finger changes brightness along it, and with it the edge's sign.
void VerticalEdges(const cv::Mat& gx, const cv::Mat& mask, double threshold, cv::Mat& sign, cv::Mat& strength) {
  sign.create(gx.size(), CV_8S);
  sign.setTo(0);
  strength = cv::abs(gx);
  const int w = gx.cols;
  // g < threshold for an integer g is g < ceil(threshold): compared in integers.
  const int at_least = static_cast<int>(std::clamp(std::ceil(threshold), -1.0, 65536.0));
  // Without branches (the compiler vectorises it): 1 where the pixel is
  // strong enough, inside the mask, not below its left neighbour and above
  // its right one.
  for (int y = 0; y < gx.rows; ++y) {
    const int16_t* g = strength.ptr<int16_t>(y);
    int8_t* out = sign.ptr<int8_t>(y);
    if (mask.empty()) {
      for (int x = 1; x + 1 < w; ++x)
        out[x] = static_cast<int8_t>((g[x] >= at_least) & (g[x] >= g[x - 1]) & (g[x] > g[x + 1]));
    } else {
      const uint8_t* m = mask.ptr<uint8_t>(y);
      for (int x = 1; x + 1 < w; ++x)
        out[x] = static_cast<int8_t>((g[x] >= at_least) & (m[x] != 0) & (g[x] >= g[x - 1]) & (g[x] > g[x + 1]));
    }
  }
}

// The vertex of the least-squares parabola y = a u^2 + b u + c, u = x -
// centre.x, through the points within `half` of centre.x, when it opens
// upwards in the image (a lowest point, a < 0); u is clamped to +-half.
std::optional<cv::Point2d> ParabolaBottom(const std::vector<cv::Point2d>& points, const cv::Point2d& centre,
                                          double half) {
  double s[5] = {0, 0, 0, 0, 0}, t[3] = {0, 0, 0};
  int n = 0;
  for (const auto& q : points) {
    const double u = q.x - centre.x;
    if (std::abs(u) > half) continue;
    double pw = 1;
    for (int e = 0; e < 5; ++e) s[e] += pw, pw *= u;
    t[0] += q.y, t[1] += u * q.y, t[2] += u * u * q.y;
    ++n;
  }
  if (n < 4) return std::nullopt;
  const cv::Matx33d A(s[4], s[3], s[2], s[3], s[2], s[1], s[2], s[1], s[0]);
  cv::Vec3d coef;
  if (!cv::solve(A, cv::Vec3d(t[2], t[1], t[0]), coef, cv::DECOMP_SVD) || coef[0] >= -1e-4) return std::nullopt;
  const double u = std::clamp(-coef[1] / (2 * coef[0]), -half, half);
  return cv::Point2d(centre.x + u, coef[2] + coef[1] * u + coef[0] * u * u);
}

// The rounded lower ends ("cups") of the edge curves in a Canny map: a point
// of a curve lower than every point within k steps along it, with the curve
// rising by at least `rise` k steps away on both sides, one side left of it
// and one right. A fingertip's silhouette ends in one; straight edges and
// corners do not. Sub-pixel by a parabola through the curve near the bottom.
struct Cup {
  cv::Point2d p;
  double spread = 0;  // horizontal distance between the two points k steps away
};
// Point i of a closed contour c (n >= 2k + 1 points) is a cup's bottom: lower
// than every point within k steps, the points k steps away both risen by
// `rise`, one left of it and one right.
bool CupAt(const std::vector<cv::Point>& c, int i, int k, double rise) {
  const int n = static_cast<int>(c.size());
  auto at = [&](int j) { return c[((j % n) + n) % n]; };
  const int y = c[i].y;
  for (int j = 1; j <= k; ++j)
    if (at(i + j).y > y || at(i - j).y > y) return false;
  const cv::Point a = at(i - k), b = at(i + k);
  return y - a.y >= rise && y - b.y >= rise && (a.x - c[i].x) * (b.x - c[i].x) < 0;
}

std::vector<Cup> FindCups(const cv::Mat& edges, int k, double rise) {
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(edges, contours, cv::RETR_LIST, cv::CHAIN_APPROX_NONE);
  std::vector<Cup> cups;
  for (const auto& c : contours) {
    const int n = static_cast<int>(c.size());
    if (n < 2 * k + 1) continue;
    auto at = [&](int i) { return c[((i % n) + n) % n]; };
    for (int i = 0; i < n; ++i) {
      if (!CupAt(c, i, k, rise)) continue;
      const int y = c[i].y;
      const cv::Point a = at(i - k), b = at(i + k);
      // The flat bottom of a cup gives a run of equal points: keep its middle.
      int run_l = 0, run_r = 0;
      while (run_l < k && at(i - run_l - 1).y == y) ++run_l;
      while (run_r < k && at(i + run_r + 1).y == y) ++run_r;
      if (run_l > run_r + 1 || run_r > run_l + 1) continue;  // not the middle of the run
      // Sub-pixel: the parabola through the curve within k/2 steps.
      const int h = std::max(2, k / 2);
      std::vector<cv::Point2d> near;
      for (int j = -h; j <= h; ++j) near.push_back(at(i + j));
      const cv::Point2d bottom(c[i].x, c[i].y);
      const cv::Point2d tip = ParabolaBottom(near, bottom, h).value_or(bottom);
      bool dup = false;
      for (const auto& q : cups) dup |= cv::norm(q.p - tip) < 2.0;
      if (!dup) cups.push_back({tip, std::abs(static_cast<double>(a.x - b.x))});
    }
  }
  return cups;
}

}  // namespace

bool RoundEndUnder(const cv::Mat& edges, const cv::Point2d& bottom, double width_px, double rise) {
  // FindCups' test, asked only of the curve points near `bottom`: the curve
  // within k steps of them lies within k pixels, so the contours of a box
  // that much larger than those points are all it needs (a window's whole
  // map cost 10% of the detector's time).
  const int k = std::max(3, cvRound(width_px)), near = 3;
  const cv::Point b(cvRound(bottom.x), cvRound(bottom.y));
  const cv::Rect box = cv::Rect(b.x - k - near - 1, b.y - k - near - 1, 2 * (k + near + 1) + 1, k + 2 * near + 3) &
                       cv::Rect(0, 0, edges.cols, edges.rows);
  if (box.area() == 0) return false;
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(edges(box), contours, cv::RETR_LIST, cv::CHAIN_APPROX_NONE, box.tl());
  for (const auto& c : contours) {
    if (static_cast<int>(c.size()) < 2 * k + 1) continue;
    for (int i = 0; i < static_cast<int>(c.size()); ++i)
      if (std::abs(c[i].x - b.x) <= near && std::abs(c[i].y - b.y) <= near && CupAt(c, i, k, rise * width_px)) return true;
  }
  return false;
}

namespace {

// The mask FillFinger works in: floodFill's, one pixel larger all round.
// 1 = barrier (outside the corridor, or a Canny edge), 0 = free, 255 = the
// finger's area, 128 = a try, 2 = a rejected try.
cv::Rect Inner(const cv::Rect& roi) { return {1, 1, roi.width, roi.height}; }

template <int kChannels>
void FloodFillN(const cv::Mat& window, uint8_t* m0, std::ptrdiff_t ms, int d, uint8_t value, std::vector<cv::Point>& filled,
                Flood& out) {
  const uint8_t* w0 = window.ptr<uint8_t>(0);
  const std::ptrdiff_t ws = static_cast<std::ptrdiff_t>(window.step[0]);
  int x0 = filled[0].x, x1 = x0, y0 = filled[0].y, y1 = y0;
  int64_t sum[kChannels] = {};
  auto close = [d](const uint8_t* a, const uint8_t* b) {
    bool c = true;
    for (int k = 0; k < kChannels; ++k) c &= std::abs(a[k] - b[k]) <= d;
    return c;
  };
  for (size_t k = 0; k < filled.size(); ++k) {
    const cv::Point q = filled[k];
    const uint8_t* pq = w0 + q.y * ws + q.x * kChannels;
    uint8_t* mq = m0 + q.y * ms + q.x;
    for (int c = 0; c < kChannels; ++c) sum[c] += pq[c];
    x0 = std::min(x0, q.x), x1 = std::max(x1, q.x), y0 = std::min(y0, q.y), y1 = std::max(y1, q.y);
    // Right, left, down, up; a free mask pixel is inside the window.
    if (!mq[1] && close(pq + kChannels, pq)) mq[1] = value, filled.emplace_back(q.x + 1, q.y);
    if (!mq[-1] && close(pq - kChannels, pq)) mq[-1] = value, filled.emplace_back(q.x - 1, q.y);
    if (!mq[ms] && close(pq + ws, pq)) mq[ms] = value, filled.emplace_back(q.x, q.y + 1);
    if (!mq[-ms] && close(pq - ws, pq)) mq[-ms] = value, filled.emplace_back(q.x, q.y - 1);
  }
  out.area = static_cast<int>(filled.size());
  out.box = cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1);
  for (int c = 0; c < kChannels; ++c) out.sum[c] = static_cast<double>(sum[c]);
}

}  // namespace

Flood FloodFill4(const cv::Mat& window, cv::Mat& mask, cv::Point seed, double step, uint8_t value,
                 std::vector<cv::Point>& filled) {
  CV_Assert(window.depth() == CV_8U && (window.channels() == 1 || window.channels() == 3));
  CV_Assert(mask.type() == CV_8U && mask.rows == window.rows + 2 && mask.cols == window.cols + 2 && value != 0);
  const int d = std::clamp(cvFloor(step), 0, 255);  // cv::floodFill floors an 8-bit image's range too
  Flood out;
  filled.clear();
  if (seed.x < 0 || seed.y < 0 || seed.x >= window.cols || seed.y >= window.rows) return out;
  // Every pixel of the mask's border is nonzero: a neighbour outside the
  // window is never free, so no bounds test is needed.
  uint8_t* m0 = mask.ptr<uint8_t>(1) + 1;
  const std::ptrdiff_t ms = static_cast<std::ptrdiff_t>(mask.step[0]);
  if (m0[seed.y * ms + seed.x]) return out;
  m0[seed.y * ms + seed.x] = value;
  filled.push_back(seed);
  if (window.channels() == 3)
    FloodFillN<3>(window, m0, ms, d, value, filled, out);
  else
    FloodFillN<1>(window, m0, ms, d, value, filled, out);
  return out;
}

bool SkinNear(const cv::Mat& bgr, cv::Point p, const DetectorOptions& o) {
  CV_Assert(bgr.type() == CV_8UC3);
  for (int v = std::max(0, p.y - 1); v <= std::min(bgr.rows - 1, p.y + 1); ++v)
    for (int u = std::max(0, p.x - 1); u <= std::min(bgr.cols - 1, p.x + 1); ++u) {
      const cv::Vec3b& c = bgr.at<cv::Vec3b>(v, u);
      if (IsSkinColour<float>(c[0], c[1], c[2], o)) return true;
    }
  return false;
}

namespace {

// Mean colour as cv::mean gives it (the sum times the reciprocal of the count).
cv::Scalar MeanOf(const cv::Scalar& sum, int area) { return sum * (area ? 1.0 / area : 0.0); }

void Relabel(cv::Mat& mask, const std::vector<cv::Point>& points, uint8_t value) {
  for (const cv::Point& p : points) mask.at<uint8_t>(p.y + 1, p.x + 1) = value;
}

// Chromaticity distance (max over channels) and brightness ratio of two mean colours.
void CompareColours(const cv::Scalar& a, const cv::Scalar& b, int channels, double* chroma, double* ratio) {
  const double sa = a[0] + a[1] + a[2] + 1e-9, sb = b[0] + b[1] + b[2] + 1e-9;
  *ratio = sb / sa;
  *chroma = 0;
  if (channels == 3)
    for (int c = 0; c < 3; ++c) *chroma = std::max(*chroma, std::abs(a[c] / sa - b[c] / sb));
}

// Shading and highlights draw edges along and across a finger that split its
// area: the parts next to the area (across an edge a pixel or two wide) of
// the body's chromaticity (within max_chroma), which end inside the window,
// join it. The others stay barriers.
void MergeSameColourParts(const cv::Mat& window, cv::Mat& mask, const cv::Rect& roi, double step, double max_chroma,
                          cv::Rect& box, cv::Scalar& body_sum, int& body_area, std::vector<cv::Point>& filled) {
  cv::Mat inside = mask(Inner(roi));
  const cv::Scalar body = MeanOf(body_sum, body_area);
  // The tries start next to the area (within two pixels of it), in raster
  // order; nothing lies next to it outside its box grown by two.
  const cv::Rect near_box = cv::Rect(box.x - 2, box.y - 2, box.width + 4, box.height + 4) & cv::Rect(0, 0, roi.width, roi.height);
  // near: within two pixels (a 5x5 square) of the area, as cv::dilate of
  // (inside == 255) by 3x3 twice gives it; the area lies inside near_box.
  const int nw = near_box.width, nh = near_box.height;
  thread_local std::vector<uint8_t> row, across, near_buffer;  // one row's area (2 spare each side), the 5-wide maximum, the 5x5 one
  row.assign(static_cast<size_t>(nw + 4), 0);
  across.resize(static_cast<size_t>(nw * nh));
  near_buffer.assign(static_cast<size_t>(nw * nh), 0);
  for (int yn = 0; yn < nh; ++yn) {
    const uint8_t* in = inside.ptr<uint8_t>(yn + near_box.y) + near_box.x;
    uint8_t* r = row.data() + 2;
    for (int xn = 0; xn < nw; ++xn) r[xn] = in[xn] == 255;
    uint8_t* a = across.data() + yn * nw;
    for (int xn = 0; xn < nw; ++xn) a[xn] = r[xn - 2] | r[xn - 1] | r[xn] | r[xn + 1] | r[xn + 2];
  }
  // ... and free: the tries start only there. (A try only ever labels free
  // pixels, so a pixel not free now never becomes free.)
  for (int yn = 0; yn < nh; ++yn) {
    uint8_t* n = near_buffer.data() + yn * nw;
    for (int k = std::max(0, yn - 2); k <= std::min(nh - 1, yn + 2); ++k) {
      const uint8_t* a = across.data() + k * nw;
      for (int xn = 0; xn < nw; ++xn) n[xn] |= a[xn];
    }
    const uint8_t* in = inside.ptr<uint8_t>(yn + near_box.y) + near_box.x;
    for (int xn = 0; xn < nw; ++xn) n[xn] &= in[xn] == 0;
  }
  const cv::Mat near(nh, nw, CV_8U, near_buffer.data());
  // Each try is one flood fill, relabelled from the list of what it filled.
  int merged = 0, tries = 0;
  // at most 64 tries (a bound on the time); a part under 4 pixels is a
  // speck between edges, not a part of the finger (joined, they let the
  // area through the outline)
  constexpr int kTries = 64, kMinArea = 4, kMaxMerged = 6;
  for (int yn = 0; yn < near.rows; ++yn) {
    const int y = yn + near_box.y;
    const uint8_t* n = near.ptr<uint8_t>(yn);
    const uint8_t* in = inside.ptr<uint8_t>(y) + near_box.x;
    for (int xn = 0; xn < near.cols; ++xn) {
      if (!n[xn]) {
        // Most of the box is the area itself: skip eight non-candidates at a time.
        uint64_t eight;
        while (xn + 9 <= near.cols && (std::memcpy(&eight, n + xn + 1, 8), eight == 0)) xn += 8;
        continue;
      }
      if (in[xn]) continue;  // an earlier try took it
      const Flood part = FloodFill4(window, mask, cv::Point(xn + near_box.x, y), step, 128, filled);
      ++tries;
      bool same = part.area >= kMinArea && part.box.y + part.box.height < roi.height - 1;
      if (same) {
        double chroma, ratio;
        CompareColours(body, MeanOf(part.sum, part.area), window.channels(), &chroma, &ratio);
        same = chroma <= max_chroma && ratio > 0.35 && ratio < 1.5;
      }
      Relabel(mask, filled, same ? 255 : 2);
      if (same) box |= part.box, ++merged, body_sum += part.sum, body_area += part.area;
      if (merged >= kMaxMerged || tries >= kTries) return;
    }
  }
}

// The rounded end is often shaded apart from the body (it turns away from
// the light), and Canny marks that across the finger. Grows on past such an
// edge (up to twice) when what lies below it is small, ends inside the
// window and is of the body's colour (chromaticity; the shading only darkens
// it). The gap to the reflection is the background's colour; the reflection
// is long.
void GrowPastShadingEdge(const cv::Mat& window, cv::Mat& mask, const cv::Rect& roi, double width_px, double step,
                         cv::Rect& box, cv::Scalar& body_sum, int& body_area, std::vector<cv::Point>& filled) {
  for (int pass = 0; pass < 2; ++pass) {
    const int row = box.y + box.height - 1;
    const uint8_t* last_row = mask.ptr<uint8_t>(row + 1) + 1;
    double cx = 0;
    int cn = 0;
    for (int x = 0; x < roi.width; ++x)
      if (last_row[x] == 255) cx += x, ++cn;
    if (cn == 0) return;
    const int col = cvRound(cx / cn);
    cv::Point next(-1, -1);
    for (int y = row + 1; y <= std::min(roi.height - 1, row + 4); ++y) {
      const uint8_t v = mask.at<uint8_t>(y + 1, col + 1);
      if (v == 0) {
        next = cv::Point(col, y);
        break;
      }
      if (v != 1) break;  // not an edge pixel: a wall, or an earlier try
    }
    if (next.x < 0) return;
    const Flood more = FloodFill4(window, mask, next, step, 128, filled);
    bool same = more.box.y + more.box.height < roi.height - 1 && more.box.height <= 1.2 * width_px &&
                more.area <= 1.5 * width_px * width_px;
    if (same) {
      double chroma, ratio;
      CompareColours(MeanOf(body_sum, body_area), MeanOf(more.sum, more.area), window.channels(), &chroma, &ratio);
      same = chroma < 0.04 && ratio > 0.35 && ratio < 1.5;
    }
    Relabel(mask, filled, same ? 255 : 2);  // a rejected try stays a barrier
    if (!same) return;
    box |= more.box, body_sum += more.sum, body_area += more.area;
  }
}

// A finger touching the glass meets its reflection at the tip, and the area
// may have run on into the reflection: the two rounded ends make a waist.
// Cuts at the first waist below from_row (narrow, and widening again soon
// below it); true when it cut. A row's width is its span, leftmost to
// rightmost pixel of the area: an edge inside the finger that the area grew
// around or was merged across (a shading line over its rounded end) leaves
// few of the row's pixels in the area, but no waist in its outline
// (seed 81, camera 1, frame 124: cut 7 px above the tip).
// Frees the area's pixels from `row` down (the mask's inside, window
// coordinates) and ends its box above that row.
void CutAreaFrom(cv::Mat& inside, int row, cv::Rect& box) {
  inside.rowRange(row, inside.rows).setTo(0, inside.rowRange(row, inside.rows) == 255);
  box.height = row - box.y;
}

bool CutAtWaist(cv::Mat& mask, const cv::Rect& roi, int from_row, double width_px, cv::Rect& box) {
  cv::Mat inside = mask(Inner(roi));
  std::vector<int> widths(roi.height, 0);
  for (int y = box.y; y < box.y + box.height; ++y) {
    const uint8_t* m = inside.ptr<uint8_t>(y);
    int first = box.x, last = box.x + box.width - 1;  // in from either side: the area lies inside
    while (first <= last && m[first] != 255) ++first;
    while (last >= first && m[last] != 255) --last;
    widths[y] = last - first + 1;
  }
  const int from = std::max(box.y, from_row), to = box.y + box.height - 1;
  const int reach = std::max(3, cvRound(width_px));
  for (int y = from + 1; y < to; ++y) {
    const int w = widths[y];
    if (w == 0 || w > 0.35 * width_px || w > widths[y - 1] || w > widths[y + 1]) continue;
    int wider = 0;
    for (int k = y + 1; k <= std::min(to, y + reach); ++k) wider = std::max(wider, widths[k]);
    if (wider < 0.6 * width_px) continue;
    CutAreaFrom(inside, y + 1, box);
    return true;
  }
  return false;
}

// The area can run on past the fingertip into the scene behind, where no
// edge and no skin test stops it (a brownish background of the finger's
// brightness). Chromaticity tells them apart where brightness does not: the
// rows below `from_row` whose mean is more than max_chroma from the body's
// (the area's rows down to from_row), for a fifth of the finger's width or
// more in a row, are cut off from the first of them. Shading darkens the
// rounded end but keeps its chromaticity, and the end's last few rows (blended
// with what lies behind) are too few to cut. True when it cut.
bool CutAtColourChange(const cv::Mat& window, cv::Mat& mask, const cv::Rect& roi, int from_row, double width_px,
                       double max_chroma, cv::Rect& box) {
  if (window.channels() != 3) return false;
  cv::Mat inside = mask(Inner(roi));
  auto row_sum = [&](int y, cv::Scalar& sum) {
    const uint8_t* m = inside.ptr<uint8_t>(y);
    const cv::Vec3b* w = window.ptr<cv::Vec3b>(y);
    int n = 0, s0 = 0, s1 = 0, s2 = 0;  // whole numbers: the same sums as in double, added faster
    const int x0 = box.x, x1 = box.x + box.width;
    for (int x = x0; x < x1; ++x)
      if (m[x] == 255) s0 += w[x][0], s1 += w[x][1], s2 += w[x][2], ++n;
    sum += cv::Scalar(s0, s1, s2);
    return n;
  };
  cv::Scalar body_sum;
  int body_n = 0;
  for (int y = box.y; y <= std::min(from_row, box.y + box.height - 1); ++y) body_n += row_sum(y, body_sum);
  if (body_n == 0) return false;
  const cv::Scalar body = MeanOf(body_sum, body_n);
  const int run_needed = std::max(3, cvRound(0.2 * width_px));
  int run_start = -1;
  for (int y = std::max(box.y, from_row + 1); y < box.y + box.height; ++y) {
    cv::Scalar sum;
    const int n = row_sum(y, sum);
    double chroma = 0, ratio = 0;
    if (n > 0) CompareColours(body, MeanOf(sum, n), 3, &chroma, &ratio);
    if (n == 0 || chroma <= max_chroma) {
      run_start = -1;
      continue;
    }
    if (run_start < 0) run_start = y;
    if (y - run_start + 1 < run_needed) continue;
    CutAreaFrom(inside, run_start, box);
    return true;
  }
  return false;
}

// Sub-pixel row of the brightness step below bottom_row in column col: where
// |dI/dy| peaks (Canny keeps one of the two pixels either side of a step).
double StepBelow(const cv::Mat& dy, int bottom_row, int col) {
  int best = -1;
  double g_best = 0;
  for (int y = bottom_row; y <= std::min(dy.rows - 1, bottom_row + 3); ++y) {
    const double g = std::abs(dy.at<int16_t>(y, col));
    if (g > g_best) g_best = g, best = y;
  }
  if (best <= 0 || best + 1 >= dy.rows) return bottom_row + 1.0;
  const double g0 = std::abs(dy.at<int16_t>(best - 1, col)), g2 = std::abs(dy.at<int16_t>(best + 1, col));
  const double den = g0 - 2 * g_best + g2;
  return best + (den < 0 ? std::clamp(0.5 * (g0 - g2) / den, -0.5, 0.5) : 0.0);
}

// Where a finger's area is seeded (full-resolution pixel): between its
// edges, 0.6 widths above where they end. FillFinger grows from it; the
// high-resolution pass tests it first for windows whose edges it keeps.
cv::Point AreaSeed(const EdgeLine& left, const EdgeLine& right, double y_end, double width_px) {
  const double ys = y_end - 0.6 * width_px;
  return {cvRound(0.5 * (left.X(ys) + right.X(ys))), cvRound(ys)};
}

// Pixels of `value` in a row of the area (columns x0..x1-1; all by default).
int CountValue(const cv::Mat& mask, int row, int value, int x0 = 0, int x1 = -1) {
  const uint8_t* m = mask.ptr<uint8_t>(row + 1) + 1;
  if (x1 < 0) x1 = mask.cols - 2;
  int n = 0;
  for (int x = x0; x < x1; ++x) n += m[x] == value;
  return n;
}

}  // namespace

std::optional<Fill> FillFinger(const cv::Mat& window, const cv::Mat& edges, const cv::Mat& dy, const cv::Rect& roi,
                               const EdgeLine& left, const EdgeLine& right, double y_end, double width_px, double step,
                               const cv::Mat& skin, double merge_chroma, WindowOutcome* why, double end_chroma,
                               const cv::Mat& mask_out) {
  CV_Assert(skin.empty() || (skin.type() == CV_8U && skin.size() == window.size()));
  CV_Assert(mask_out.empty() || (mask_out.type() == CV_8U && mask_out.size() == window.size()));
  auto fail = [why](WindowOutcome o) {
    if (why) *why = o;
    return std::nullopt;
  };
  // In a buffer kept between calls (a window's mask is a few kilobytes, one per window and frame).
  thread_local std::vector<uint8_t> mask_buffer;
  mask_buffer.assign(static_cast<size_t>((roi.height + 2) * (roi.width + 2)), 1);
  cv::Mat mask(roi.height + 2, roi.width + 2, CV_8U, mask_buffer.data());
  for (int y = 0; y < roi.height; ++y) {
    const double gy = y + roi.y;
    const int a = std::max(0, cvCeil(left.X(gy) + 1) - roi.x), b = std::min(roi.width - 1, cvFloor(right.X(gy) - 1) - roi.x);
    const uint8_t* e = edges.ptr<uint8_t>(y);
    uint8_t* m = mask.ptr<uint8_t>(y + 1) + 1;
    if (skin.empty()) {
      for (int x = a; x <= b; ++x) m[x] = e[x] ? 1 : 0;
    } else {
      const uint8_t* s = skin.ptr<uint8_t>(y);
      for (int x = a; x <= b; ++x) m[x] = (e[x] | (s[x] ^ 255)) ? 1 : 0;
    }
  }
  const cv::Point seed = AreaSeed(left, right, y_end, width_px) - roi.tl();
  if (seed.x < 0 || seed.y < 0 || seed.x >= roi.width || seed.y >= roi.height) return fail(WindowOutcome::kNoSeed);
  if (mask.at<uint8_t>(seed.y + 1, seed.x + 1)) return fail(WindowOutcome::kNoSeed);
  // Scratch for the flood fills' pixel lists, kept between calls (a window's
  // list is tens of kilobytes).
  thread_local std::vector<cv::Point> filled;
  const Flood area = FloodFill4(window, mask, seed, step, 255, filled);
  cv::Rect box = area.box;
  if (area.area < 0.3 * width_px * width_px) return fail(WindowOutcome::kSmallArea);
  if (box.y + box.height >= roi.height - 1) return fail(WindowOutcome::kNoEnd);
  cv::Scalar body_sum = area.sum;
  int body_area = area.area;
  if (merge_chroma > 0) MergeSameColourParts(window, mask, roi, step, merge_chroma, box, body_sum, body_area, filled);
  GrowPastShadingEdge(window, mask, roi, width_px, step, box, body_sum, body_area, filled);
  const bool waist = CutAtWaist(mask, roi, seed.y + cvRound(0.3 * width_px), width_px, box);
  if (end_chroma > 0) CutAtColourChange(window, mask, roi, seed.y, width_px, end_chroma, box);
  const int bottom_row = box.y + box.height - 1;
  double sum_x = 0;
  int n = 0;
  const uint8_t* last = mask.ptr<uint8_t>(bottom_row + 1) + 1;
  for (int x = 0; x < roi.width; ++x)
    if (last[x] == 255) sum_x += x, ++n;
  if (n == 0) return fail(WindowOutcome::kSmallArea);
  Fill fill;
  // A rounded end narrows towards its lowest point; a flat one (a background
  // band the corridor cuts) does not.
  const int cap_row = std::max(box.y, bottom_row - std::max(1, cvRound(0.1 * width_px)));
  fill.cap_fraction = CountValue(mask, cap_row, 255) / std::max(1.0, width_px - 2);
  fill.width_fraction = CountValue(mask, seed.y, 255) / std::max(1.0, width_px - 2);
  // The corridor can be wider than the area in it (its edges the finger's
  // and another's): the end is measured against the area's own widest row
  // too, a tenth of that width above its lowest row.
  int widest = 1;
  for (int r = box.y; r <= bottom_row; ++r) widest = std::max(widest, CountValue(mask, r, 255, box.x, box.x + box.width));
  const int own_cap_row = std::max(box.y, bottom_row - std::max(1, cvRound(0.1 * widest)));
  fill.cap_of_widest = static_cast<double>(CountValue(mask, own_cap_row, 255, box.x, box.x + box.width)) / widest;
  fill.widest_px = widest;
  // At a waist the tip is the waist row's middle; else the step below.
  const int col = std::clamp(cvRound(sum_x / n), 0, roi.width - 1);
  const double y_step = waist ? bottom_row + 0.5 : dy.empty() ? bottom_row + 1.0 : StepBelow(dy, bottom_row, col);
  fill.bottom = cv::Point2d(sum_x / n + roi.x, y_step + roi.y);
  // 255 where the area is, into the caller's buffer if given (create keeps
  // an image of this size and type in place).
  fill.mask = mask_out;
  fill.mask.create(roi.height, roi.width, CV_8U);
  const int cols = roi.width;
  for (int y = 0; y < roi.height; ++y) {
    const uint8_t* m = mask.ptr<uint8_t>(y + 1) + 1;
    uint8_t* out = fill.mask.ptr<uint8_t>(y);
    for (int x = 0; x < cols; ++x) out[x] = m[x] == 255 ? 255 : 0;
  }
  return fill;
}

bool EndCutByBorder(const cv::Mat& area, const cv::Rect& roi, int image_cols, double bottom_y, double rows) {
  CV_Assert(area.type() == CV_8U && area.size() == roi.size());
  const bool at_left = roi.x == 0, at_right = roi.x + roi.width == image_cols;
  if (!at_left && !at_right) return false;
  const int bottom = std::min(area.rows - 1, cvFloor(bottom_y) - roi.y);
  for (int y = std::max(0, bottom - cvCeil(rows)); y <= bottom; ++y) {
    const uint8_t* a = area.ptr<uint8_t>(y);
    if ((at_left && a[0]) || (at_right && a[area.cols - 1])) return true;
  }
  return false;
}

double EndChordCentre(const cv::Mat& area, int rows, int from_row) {
  CV_Assert(area.type() == CV_8U);
  int bottom = std::clamp(from_row, -1, area.rows - 1);
  while (bottom >= 0 && cv::countNonZero(area.row(bottom)) == 0) --bottom;
  if (bottom < 0) return -1;
  std::vector<double> mids;
  for (int y = bottom; y >= std::max(0, bottom - rows); --y) {
    const uint8_t* m = area.ptr<uint8_t>(y);
    int a = 0, b = area.cols - 1;
    while (a < area.cols && !m[a]) ++a;
    while (b >= 0 && !m[b]) --b;
    if (a <= b) mids.push_back(0.5 * (a + b));
  }
  if (mids.empty()) return -1;
  std::nth_element(mids.begin(), mids.begin() + static_cast<long>(mids.size() / 2), mids.end());
  return mids[mids.size() / 2];
}

std::optional<double> AreaAxisSlope(const cv::Mat& area, double bottom_y, double width_px, double widths) {
  CV_Assert(area.type() == CV_8U);
  const int y1 = std::min(area.rows - 1, cvFloor(bottom_y - 0.5 * width_px));
  const int y0 = std::max(0, cvCeil(bottom_y - widths * width_px));
  // Least squares x = m y + b over the rows' middles.
  double sy = 0, sx = 0, syy = 0, sxy = 0;
  int n = 0;
  for (int y = y0; y <= y1; ++y) {
    const uint8_t* r = area.ptr<uint8_t>(y);
    double sum = 0;
    int count = 0;
    for (int x = 0; x < area.cols; ++x)
      if (r[x]) sum += x, ++count;
    if (!count) continue;
    const double xm = sum / count;
    sy += y, sx += xm, syy += double(y) * y, sxy += xm * y, ++n;
  }
  if (n < std::max(4, cvRound(0.5 * width_px))) return std::nullopt;
  const double den = n * syy - sy * sy;
  if (den <= 1e-9) return std::nullopt;
  return (n * sxy - sx * sy) / den;
}

void DropReflectionEnds(std::vector<Detection>& detections, const MirrorGeometry& geometry, const DetectorOptions& o) {
  if (o.reflection_end_min_widths <= 0) return;
  std::vector<char> drop(detections.size(), 0);
  for (const Detection& q : detections) {
    // q's reflection axis, once for every tip below it.
    const double md = geometry.MirrorDirectionDegFast(q.tip_px) * CV_PI / 180, yaw = q.yaw_deg * CV_PI / 180;
    const cv::Point2d m(std::sin(md), std::cos(md)), d(std::cos(yaw), std::sin(yaw));
    const cv::Point2d r = 2 * d.dot(m) * m - d;
    const double from = o.reflection_end_min_widths * q.width_px, to = o.reflection_end_max_widths * q.width_px;
    const double off = o.reflection_end_across_widths * q.width_px;
    for (size_t i = 0; i < detections.size(); ++i) {
      const Detection& p = detections[i];
      if (q.tip_px.y >= p.tip_px.y || q.score <= p.score) continue;
      const cv::Point2d v = p.tip_px - q.tip_px;
      const double along = v.dot(r), across = std::abs(v.x * r.y - v.y * r.x);
      if (along >= from && along <= to && across <= off) drop[i] = 1;
    }
  }
  size_t n = 0;
  for (size_t i = 0; i < detections.size(); ++i)
    if (!drop[i]) detections[n++] = detections[i];
  detections.resize(n);
}

std::vector<Detection> OnePerFingertip(std::vector<Detection> detections, const std::vector<cv::Rect>& rois,
                                       const std::vector<cv::Mat>& areas, const DetectorOptions& o) {
  // Lowest first: a finger's tip is its lowest point, and the area of the
  // same finger stopped higher up (at a shading edge, a band behind) is not.
  std::sort(detections.begin(), detections.end(),
            [](const Detection& a, const Detection& b) { return a.tip_px.y > b.tip_px.y; });
  // Whether d, higher, is the same tip as k (within half a width), or the
  // finger kept as k.
  auto near = [](const Detection& k, const Detection& d) {
    return cv::norm(k.tip_px - d.tip_px) < 0.5 * std::max(k.width_px, d.width_px);
  };
  auto same_finger = [&](const Detection& k, const Detection& d) {
    if (near(k, d)) return true;
    const size_t w = static_cast<size_t>(k.window);  // k.window < 0: no area (wraps past the sizes)
    if (o.tip_in_area_drops <= 0.5 || w >= areas.size() || w >= rois.size()) return false;
    const cv::Mat& area = areas[w];
    const cv::Point p = cv::Point(cvRound(d.tip_px.x), cvRound(d.tip_px.y)) - rois[w].tl();
    return p.x >= 0 && p.y >= 0 && p.x < area.cols && p.y < area.rows && area.at<uint8_t>(p) != 0;
  };
  std::vector<Detection> kept;
  std::vector<double> sum_x;  // per kept tip: the columns of the same end through every window
  std::vector<int> ends;
  for (const auto& d : detections) {
    if (d.slant_inset) continue;  // below
    const auto k = std::find_if(kept.begin(), kept.end(), [&](const Detection& k) { return same_finger(k, d); });
    if (k == kept.end()) {
      kept.push_back(d), sum_x.push_back(d.tip_px.x), ends.push_back(1);
      continue;
    }
    const size_t i = static_cast<size_t>(k - kept.begin());
    if (o.tip_merge_px > 0 && k->tip_px.y - d.tip_px.y <= o.tip_merge_px && near(*k, d)) sum_x[i] += d.tip_px.x, ++ends[i];
  }
  for (size_t i = 0; i < kept.size(); ++i) kept[i].tip_px.x = sum_x[i] / ends[i];
  // A tip that passed the inset test only by its finger's slant lies near
  // an edge, as a corner of a band behind does: it counts only where no
  // other tip of the same finger does, and moves none (half of them were
  // corners; merged into the others' mean they pulled it 0.5 px off).
  for (const auto& d : detections)
    if (d.slant_inset && std::none_of(kept.begin(), kept.end(), [&](const Detection& k) { return same_finger(k, d); }))
      kept.push_back(d);
  return kept;
}

#ifdef MT_X86_KERNELS
namespace {

// SkinMask's 16 pixels at a time with AVX2 (eight floats a step) and SSSE3's
// byte shuffles, which the baseline's universal intrinsics lack (their
// three-channel load is a long chain of unpacks there): the same float
// arithmetic as IsSkinColour<float>, so the same mask bit for bit. Returns
// how many pixels of the row it did.
__attribute__((target("avx2"))) int SkinRowAvx2(const uint8_t* p, uint8_t* m, int cols, float min_r, float max_r,
                                                float min_g, float max_g) {
  // Where each channel's bytes lie in three 16-byte loads (-1: none).
  const __m128i b0 = _mm_setr_epi8(0, 3, 6, 9, 12, 15, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1);
  const __m128i b1 = _mm_setr_epi8(-1, -1, -1, -1, -1, -1, 2, 5, 8, 11, 14, -1, -1, -1, -1, -1);
  const __m128i b2 = _mm_setr_epi8(-1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, 1, 4, 7, 10, 13);
  const __m128i g0 = _mm_setr_epi8(1, 4, 7, 10, 13, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1);
  const __m128i g1 = _mm_setr_epi8(-1, -1, -1, -1, -1, 0, 3, 6, 9, 12, 15, -1, -1, -1, -1, -1);
  const __m128i g2 = _mm_setr_epi8(-1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, 2, 5, 8, 11, 14);
  const __m128i r0 = _mm_setr_epi8(2, 5, 8, 11, 14, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1);
  const __m128i r1 = _mm_setr_epi8(-1, -1, -1, -1, -1, 1, 4, 7, 10, 13, -1, -1, -1, -1, -1, -1);
  const __m128i r2 = _mm_setr_epi8(-1, -1, -1, -1, -1, -1, -1, -1, -1, -1, 0, 3, 6, 9, 12, 15);
  const __m256 v_min_r = _mm256_set1_ps(min_r), v_max_r = _mm256_set1_ps(max_r);
  const __m256 v_min_g = _mm256_set1_ps(min_g), v_max_g = _mm256_set1_ps(max_g);
  const __m256 zero = _mm256_setzero_ps();
  int x = 0;
  for (; x + 16 <= cols; x += 16) {
    const __m128i a = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 3 * x));
    const __m128i b = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 3 * x + 16));
    const __m128i c = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 3 * x + 32));
    const __m128i bb = _mm_or_si128(_mm_or_si128(_mm_shuffle_epi8(a, b0), _mm_shuffle_epi8(b, b1)), _mm_shuffle_epi8(c, b2));
    const __m128i gg = _mm_or_si128(_mm_or_si128(_mm_shuffle_epi8(a, g0), _mm_shuffle_epi8(b, g1)), _mm_shuffle_epi8(c, g2));
    const __m128i rr = _mm_or_si128(_mm_or_si128(_mm_shuffle_epi8(a, r0), _mm_shuffle_epi8(b, r1)), _mm_shuffle_epi8(c, r2));
    __m256i ok[2];
    for (int h = 0; h < 2; ++h) {
      const __m128i bh = h ? _mm_srli_si128(bb, 8) : bb, gh = h ? _mm_srli_si128(gg, 8) : gg;
      const __m128i rh = h ? _mm_srli_si128(rr, 8) : rr;
      const __m256 bf = _mm256_cvtepi32_ps(_mm256_cvtepu8_epi32(bh));
      const __m256 gf = _mm256_cvtepi32_ps(_mm256_cvtepu8_epi32(gh));
      const __m256 rf = _mm256_cvtepi32_ps(_mm256_cvtepu8_epi32(rh));
      const __m256 sum = _mm256_add_ps(_mm256_add_ps(bf, gf), rf);
      __m256 t = _mm256_cmp_ps(sum, zero, _CMP_GT_OQ);
      t = _mm256_and_ps(t, _mm256_cmp_ps(rf, _mm256_mul_ps(v_min_r, sum), _CMP_GE_OQ));
      t = _mm256_and_ps(t, _mm256_cmp_ps(rf, _mm256_mul_ps(v_max_r, sum), _CMP_LE_OQ));
      t = _mm256_and_ps(t, _mm256_cmp_ps(gf, _mm256_mul_ps(v_min_g, sum), _CMP_GE_OQ));
      t = _mm256_and_ps(t, _mm256_cmp_ps(gf, _mm256_mul_ps(v_max_g, sum), _CMP_LE_OQ));
      ok[h] = _mm256_castps_si256(t);
    }
    // -1/0 in 32 bits to 8, in pixel order (the 256-bit pack works per 128-bit lane).
    const __m256i words = _mm256_permute4x64_epi64(_mm256_packs_epi32(ok[0], ok[1]), 0xD8);
    const __m128i bytes = _mm_packs_epi16(_mm256_castsi256_si128(words), _mm256_extracti128_si256(words, 1));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(m + x), bytes);
  }
  return x;
}

}  // namespace
#endif

void SkinMask(const cv::Mat& bgr, const DetectorOptions& o, cv::Mat& out) {
  CV_Assert(bgr.type() == CV_8UC3);
  out.create(bgr.size(), CV_8U);
  const float min_r = static_cast<float>(o.min_skin_r), max_r = static_cast<float>(o.max_skin_r);
  const float min_g = static_cast<float>(o.min_skin_g), max_g = static_cast<float>(o.max_skin_g);
#ifdef MT_X86_KERNELS
  const bool avx2 = CpuHasAvx2();
#endif
  for (int y = 0; y < bgr.rows; ++y) {
    const uint8_t* p = bgr.ptr<uint8_t>(y);
    uint8_t* m = out.ptr<uint8_t>(y);
    int x = 0;
#ifdef MT_X86_KERNELS
    if (avx2) x = SkinRowAvx2(p, m, bgr.cols, min_r, max_r, min_g, max_g);
#endif
#if CV_SIMD128
    // 16 pixels at a time, in the same float arithmetic as IsSkinColour<float>
    // (sums of 8-bit values are exact; products and comparisons are IEEE's),
    // so the mask is the scalar test's bit for bit.
    const cv::v_float32x4 v_min_r = cv::v_setall_f32(min_r), v_max_r = cv::v_setall_f32(max_r);
    const cv::v_float32x4 v_min_g = cv::v_setall_f32(min_g), v_max_g = cv::v_setall_f32(max_g);
    const cv::v_float32x4 zero = cv::v_setzero_f32();
    for (; x + 16 <= bgr.cols; x += 16) {
      cv::v_uint8x16 b8, g8, r8;
      cv::v_load_deinterleave(p + 3 * x, b8, g8, r8);
      cv::v_uint16x8 b16[2], g16[2], r16[2];
      cv::v_expand(b8, b16[0], b16[1]);
      cv::v_expand(g8, g16[0], g16[1]);
      cv::v_expand(r8, r16[0], r16[1]);
      cv::v_uint32x4 skin[4];
      for (int h = 0; h < 2; ++h) {
        cv::v_uint32x4 b32[2], g32[2], r32[2];
        cv::v_expand(b16[h], b32[0], b32[1]);
        cv::v_expand(g16[h], g32[0], g32[1]);
        cv::v_expand(r16[h], r32[0], r32[1]);
        for (int k = 0; k < 2; ++k) {
          const cv::v_float32x4 b = cv::v_cvt_f32(cv::v_reinterpret_as_s32(b32[k]));
          const cv::v_float32x4 g = cv::v_cvt_f32(cv::v_reinterpret_as_s32(g32[k]));
          const cv::v_float32x4 r = cv::v_cvt_f32(cv::v_reinterpret_as_s32(r32[k]));
          const cv::v_float32x4 sum = b + g + r;
          const cv::v_float32x4 ok = (sum > zero) & (r >= v_min_r * sum) & (r <= v_max_r * sum) & (g >= v_min_g * sum) &
                                     (g <= v_max_g * sum);
          skin[2 * h + k] = cv::v_reinterpret_as_u32(ok);
        }
      }
      cv::v_store(m + x, cv::v_pack_b(skin[0], skin[1], skin[2], skin[3]));
    }
#endif
    for (; x < bgr.cols; ++x) m[x] = IsSkinColour<float>(p[3 * x], p[3 * x + 1], p[3 * x + 2], o) ? 255 : 0;
  }
}

int SkinRunPx(const cv::Mat& bgr, cv::Point p, const cv::Mat& edges, cv::Point edges_origin, int limit_px,
              const DetectorOptions& o, const cv::Mat& dx) {
  CV_Assert(bgr.type() == CV_8UC3 && (edges.empty() || edges.type() == CV_8U));
  CV_Assert(dx.empty() || (dx.type() == CV_16S && dx.size() == edges.size()));
  if (p.y < 0 || p.y >= bgr.rows) return 0;
  const cv::Vec3b* row = bgr.ptr<cv::Vec3b>(p.y);
  const int ey = p.y - edges_origin.y;
  const bool in_edges = !edges.empty() && ey >= 0 && ey < edges.rows;
  const uint8_t* erow = in_edges ? edges.ptr<uint8_t>(ey) : nullptr;
  const int16_t* dxrow = in_edges && !dx.empty() && o.end_run_edge_grey > 0 ? dx.ptr<int16_t>(ey) : nullptr;
  const int min_dx = cvCeil(o.end_run_edge_grey * kSobelPerGrey);
  auto free = [&](int x) {
    if (x < 0 || x >= bgr.cols) return false;
    const int ex = x - edges_origin.x;
    if (erow && ex >= 0 && ex < edges.cols && erow[ex] && (!dxrow || std::abs(dxrow[ex]) >= min_dx)) return false;
    return IsSkinColour<float>(row[x][0], row[x][1], row[x][2], o);
  };
  if (!free(p.x)) return 0;
  int a = p.x, b = p.x;
  while (p.x - a < limit_px && free(a - 1)) --a;
  while (b - p.x < limit_px && free(b + 1)) ++b;
  return b - a + 1;
}

namespace {

// Median of |v| over a CV_16S image, from a histogram of every fourth pixel
// of every fourth row (values above 255 count as 255).
double MedianAbs(const cv::Mat& m) {
  int histogram[256] = {};
  int n = 0;
  for (int y = 0; y < m.rows; y += 4) {
    const int16_t* p = m.ptr<int16_t>(y);
    for (int x = 0; x < m.cols; x += 4, ++n) ++histogram[std::min(255, std::abs(static_cast<int>(p[x])))];
  }
  for (int v = 0, seen = 0; v < 256; ++v)
    if ((seen += histogram[v]) * 2 >= n && n > 0) return v;
  return 0;
}

// Mean of a low-resolution image over the pixels of a full-resolution mask
// (placed at `origin`), sampled every `factor` pixels.
double MeanInside(const cv::Mat& low, const cv::Mat& mask, cv::Point origin, int factor) {
  double sum = 0;
  int n = 0;
  for (int y = 0; y < mask.rows; y += factor) {
    const uint8_t* m = mask.ptr<uint8_t>(y);
    const float* l = low.ptr<float>(std::min(low.rows - 1, (y + origin.y) / factor));
    for (int x = 0; x < mask.cols; x += factor)
      if (m[x]) sum += l[std::min(low.cols - 1, (x + origin.x) / factor)], ++n;
  }
  return n ? sum / n : 0.0;
}

}  // namespace

double EdgeSupport(const cv::Mat& mask, cv::Point origin, const EdgeLine& edge, int side, double tolerance_px) {
  const int r0 = std::max(0, cvCeil(edge.y0) - origin.y), r1 = std::min(mask.rows - 1, cvFloor(edge.y1) - origin.y);
  int rows = 0, along = 0;
  for (int r = r0; r <= r1; ++r) {
    const uint8_t* m = mask.ptr<uint8_t>(r);
    int x = -1;
    if (side < 0) {
      for (int c = 0; c < mask.cols && x < 0; ++c) if (m[c]) x = c;
    } else {
      for (int c = mask.cols - 1; c >= 0 && x < 0; --c) if (m[c]) x = c;
    }
    if (x < 0) continue;
    ++rows;
    along += std::abs(x + origin.x - edge.X(r + origin.y)) <= tolerance_px;
  }
  return rows ? static_cast<double>(along) / rows : 0.0;
}

namespace {

// Sobel gradients and Canny of an 8-bit grey image (outputs of the right
// size are written in place).
void GradientsAndCanny(const cv::Mat& grey, double low, double high, cv::Mat& dx, cv::Mat& dy, cv::Mat& edges,
                       CannyScratch& scratch, std::vector<int16_t>& sobel_rows) {
  CV_Assert(grey.type() == CV_8U);
  // Isolated: grey may be a view of a larger buffer; what lies outside it is not this image.
  Sobel3x3(grey, dx, dy, sobel_rows);  // cv::Sobel dx and dy, BORDER_DEFAULT | BORDER_ISOLATED, in one pass
  // cv::Canny(dx, dy, edges, low, high); the gradients of an 8-bit image are at most 4 x 255.
  Canny16(dx, dy, edges, low, high, false, scratch, 4 * 255);
}

// The lines of a Canny map whose top-left pixel is `origin` (full
// resolution), without those leaning further than max_slope_deg from the
// mirror direction (horizontal edges: noise).
std::vector<EdgeLine> CannyLines(const cv::Mat& edges, const cv::Mat& dx, cv::Point origin, const LineFitOptions& lo,
                                 const JoinOptions& jo, const MirrorGeometry* geometry, double max_slope_deg) {
  // Unsigned (every edge +1): the background behind a finger changes brightness along it.
  std::vector<EdgeLine> out;
  for (const auto& l : JoinBrokenLines(FitLines(GrowVerticalRegionsUnsigned(edges, dx, lo.min_rows), lo), jo)) {
    EdgeLine s = Shifted(l, origin.x, origin.y);
    const double md = geometry ? geometry->MirrorDirectionDegFast(s.Bottom()) : 0.0;
    if (std::abs(s.AngleDeg() - md) <= max_slope_deg) out.push_back(s);
  }
  return out;
}

}  // namespace

namespace {

// The image at 1/factor of each side (area average), with its full-resolution
// grey left in `grey` (reused between frames; the high-resolution pass uses it).
cv::Mat DownscaleGreyInto(const cv::Mat& image, int factor, cv::Mat& grey) {
  // Grey first: OpenCV's area resize of 8-bit grey by an integer factor has a
  // vectorised path; of BGR it measured six times slower (detector_bench).
  // A hand-written mean of each block's central 2x2 was no faster here and,
  // less smoothed, tripled the low-resolution edges and windows.
  if (image.channels() == 3)
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  else
    image.copyTo(grey);
  if (factor == 1) return grey.clone();
  cv::Mat small;
  if (factor == 4 && grey.cols % 4 == 0 && grey.rows % 4 == 0)
    AreaDownscale4(grey, small);  // cv::resize's INTER_AREA bit for bit, 3.4x as fast
  else
    cv::resize(grey, small, cv::Size(image.cols / factor, image.rows / factor), 0, 0, cv::INTER_AREA);
  return small;
}

}  // namespace

namespace {

// The windows in groups that share pixels: the boxes around each group,
// merged until no two boxes overlap (a group's box can reach a window of
// another group).
std::vector<cv::Rect> WindowGroups(const std::vector<cv::Rect>& windows) {
  std::vector<cv::Rect> boxes;
  for (const cv::Rect& r : windows)
    if (r.area() > 0) boxes.push_back(r);
  for (bool merged = true; merged;) {
    merged = false;
    for (size_t i = 0; i < boxes.size() && !merged; ++i)
      for (size_t j = i + 1; j < boxes.size(); ++j)
        if ((boxes[i] & boxes[j]).area() > 0) {
          boxes[i] |= boxes[j];
          boxes.erase(boxes.begin() + static_cast<std::ptrdiff_t>(j));
          merged = true;
          break;
        }
  }
  return boxes;
}

}  // namespace

CameraDetector::CameraDetector(DetectorOptions options, std::optional<MirrorGeometry> geometry, int factor)
    : options_(options), geometry_(std::move(geometry)), factor_(factor) {
  options_.Check();
  CV_Assert(factor_ >= 1);
}

void CameraDetector::SetOptions(const DetectorOptions& options) {
  options.Check();
  options_ = options;
}

void CameraDetector::Reset() {
  state_ = State{};
  before_last_ = State{};
}

void CameraDetector::CopyState(const State& from, State& to) {
  // copyTo reuses `to`'s buffers: no allocation per frame once sizes settle.
  from.background.copyTo(to.background);
  from.background_rg.copyTo(to.background_rg);
  from.previous.copyTo(to.previous);
  to.last_fingers = from.last_fingers;
  to.background_frames = from.background_frames;
}

const DetectorStages& CameraDetector::Process(const cv::Mat& image) {
  CopyState(state_, before_last_);  // what Rerun starts from
  return Run(image, state_);
}

const DetectorStages& CameraDetector::Rerun(const cv::Mat& image, const DetectorOptions& options) {
  SetOptions(options);
  State s;
  CopyState(before_last_, s);
  Run(image, s);
  return stages_;
}

const DetectorStages& CameraDetector::Run(const cv::Mat& image, State& state) {
  CV_Assert(!image.empty() && image.depth() == CV_8U);
  const auto t_start = Clock::now();
  DetectorStages& st = stages_;
  st = DetectorStages{};
  st.factor = factor_;
  auto t = Clock::now();
  st.low_grey = DownscaleGreyInto(image, factor_, buffers_.grey);
  st.stage_ms[static_cast<int>(Stage::kLowRes)] = MsSince(t);
  t = Clock::now();
  Interest(state, image);
  st.stage_ms[static_cast<int>(Stage::kInterest)] = MsSince(t);
  LowResLines();
  // Last frame's fingers are looked at again where they were: a tip the
  // low-resolution pass misses for a frame is not lost (its own area still
  // has to end round and differ from the background).
  for (LowResFinger f : state.last_fingers) {
    if (f.track_frames >= options_.track_frames) continue;
    f.from_track = true;
    st.low_fingers.push_back(f);
  }
  HighRes(image);
  // Every detection came from a window: its finger, with the tip, is what
  // the next frame keeps.
  state.last_fingers.clear();
  for (const auto& d : st.detections) {
    LowResFinger f = refined_[d.window];
    f.track_frames = f.from_track ? f.track_frames + 1 : 0;
    f.last_tip = d.tip_px;
    state.last_fingers.push_back(f);
  }
  st.total_ms = MsSince(t_start);
  return st;
}

double CameraDetector::ChangeNear(const cv::Point2d& px) const {
  const cv::Mat& change = stages_.change;
  constexpr double kUnknown = std::numeric_limits<double>::infinity();
  if (change.empty() || stages_.background_frames < options_.change_warmup_frames) return kUnknown;
  const int cx = cvRound((px.x - (factor_ - 1) * 0.5) / factor_), cy = cvRound((px.y - (factor_ - 1) * 0.5) / factor_);
  if (cx < 0 || cy < 0 || cx >= change.cols || cy >= change.rows) return kUnknown;
  float most = 0;
  for (int y = std::max(0, cy - 1); y <= std::min(change.rows - 1, cy + 1); ++y)
    for (int x = std::max(0, cx - 1); x <= std::min(change.cols - 1, cx + 1); ++x) most = std::max(most, change.at<float>(y, x));
  return most;
}

bool CameraDetector::LowRedMinusGreen(const cv::Mat& image) {
  // Each block's mean, not a sample of a few of its pixels: that was too
  // noisy, at sensor noise 5 its gradients made edges inside every hand.
  if (image.type() != CV_8UC3 || factor_ > 128) return false;
  BlockMeanRedMinusGreen(image, factor_, buffers_.low_rg, buffers_.rg_row_sums);
  return true;
}

void CameraDetector::Interest(State& state, const cv::Mat& image) {
  DetectorStages& st = stages_;
  const cv::Mat& grey = st.low_grey;
  // The red-green difference has a background of its own, learned the same
  // way: a finger as bright as the wall behind it still differs in colour,
  // and a skin-coloured bezel, which does not change, does not. Without
  // history (the first frame, or the option just turned on) it starts as
  // this frame.
  const bool chroma = options_.chroma_background > 0.5 && LowRedMinusGreen(image);
  if (!chroma) {
    state.background_rg.release();
    buffers_.low_rg_change.release();
  } else if (state.background_rg.size() != grey.size()) {
    buffers_.low_rg.copyTo(state.background_rg);
  }
  if (state.background.empty() || state.background.size() != grey.size()) {
    // No history yet: everything is of interest once.
    grey.convertTo(state.background, CV_32F);
    state.previous = grey.clone();
    if (chroma) buffers_.low_rg_change = cv::Mat::zeros(grey.size(), CV_32F);
    st.interest = cv::Mat(grey.size(), CV_8U, cv::Scalar(255));
    st.first_frame = true;
    state.background_frames = 0;
    st.background_frames = 0;
    return;
  }
  st.background_frames = ++state.background_frames;
  // Exposure changes scale the whole image: compare after matching the means.
  double mean_now = cv::mean(grey)[0];
  double gain_bg = std::clamp(mean_now / std::max(1.0, cv::mean(state.background)[0]), 0.5, 2.0);
  double gain_prev = std::clamp(mean_now / std::max(1.0, cv::mean(state.previous)[0]), 0.5, 2.0);
  // One pass, in the float arithmetic of the OpenCV expressions it stands
  // for (convertTo scales by a float factor; compare takes a float
  // threshold): change = |grey - gain_bg bg|, moving = |grey - gain_prev
  // previous| > frame_diff, interest = change > background_diff or moving
  // (or, with chroma_background, R - G changed by background_diff_chroma).
  const float g_bg = static_cast<float>(gain_bg), g_prev = static_cast<float>(gain_prev);
  const float t_bg = static_cast<float>(options_.background_diff_grey), t_prev = static_cast<float>(options_.frame_diff_grey);
  const float t_chroma = static_cast<float>(options_.background_diff_chroma);
  if (chroma) buffers_.low_rg_change.create(grey.size(), CV_32F);
  st.change.create(grey.size(), CV_32F);
  cv::Mat interest(grey.size(), CV_8U);
  // The width in a local: the stores below could alias a Mat's members, and
  // with the bound reloaded every pixel the loops are not vectorised.
  const int cols = grey.cols;
  for (int y = 0; y < grey.rows; ++y) {
    const uint8_t* g = grey.ptr<uint8_t>(y);
    const uint8_t* pr = state.previous.ptr<uint8_t>(y);
    const float* bg = state.background.ptr<float>(y);
    float* ch = st.change.ptr<float>(y);
    uint8_t* in = interest.ptr<uint8_t>(y);
    for (int x = 0; x < cols; ++x) {
      const float gf = g[x];
      const float d_bg = std::abs(gf - bg[x] * g_bg), d_prev = std::abs(gf - static_cast<float>(pr[x]) * g_prev);
      ch[x] = d_bg;
      in[x] = (d_bg > t_bg) | (d_prev > t_prev) ? 255 : 0;
    }
    if (!chroma) continue;
    const float* rg = buffers_.low_rg.ptr<float>(y);
    const float* brg = state.background_rg.ptr<float>(y);
    float* crg = buffers_.low_rg_change.ptr<float>(y);
    for (int x = 0; x < cols; ++x) {
      crg[x] = std::abs(rg[x] - brg[x] * g_bg);
      in[x] |= crg[x] > t_chroma ? 255 : 0;  // in[x] is 0 or 255: no branch
    }
  }
  // Keep where a finger was found last frame: a finger resting on the glass
  // stops changing but must not vanish.
  const double keep_r = options_.keep_radius_px / factor_;
  for (const LowResFinger& f : state.last_fingers) {
    const cv::Point2d& p = f.last_tip;
    cv::Point c(cvRound((p.x - (factor_ - 1) * 0.5) / factor_), cvRound((p.y - (factor_ - 1) * 0.5) / factor_));
    cv::circle(interest, c, std::max(1, cvRound(keep_r)), cv::Scalar(255), cv::FILLED);
  }
  cv::dilate(interest, st.interest, cv::Mat(), cv::Point(-1, -1), 2);
  // Slowly adapting background: fast where nothing is of interest, ten
  // times slower where something is (a hand leaving fades out, a hand
  // staying is not absorbed at once). bg += (grey - bg) * rate, in float.
  const float rate = static_cast<float>(options_.background_rate);
  const float rate_interest = static_cast<float>(options_.background_rate * 0.1);
  // A finger the detector misses for a while would be learned into the
  // background where nothing moves, and then never differ from it again:
  // where the pixel is of a finger's colour, the background learns as slowly
  // as where something is of interest.
  // (The colour: one pixel of each block, nearest-neighbour.)
  const bool slow_skin = options_.skin_background_slow > 0.5 && image.type() == CV_8UC3;
  if (slow_skin) {
    cv::resize(image, buffers_.low_bgr, grey.size(), 0, 0, cv::INTER_NEAREST);
    SkinMask(buffers_.low_bgr, options_, buffers_.low_skin);
  }
  for (int y = 0; y < grey.rows; ++y) {
    const uint8_t* g = grey.ptr<uint8_t>(y);
    const uint8_t* in = st.interest.ptr<uint8_t>(y);
    const uint8_t* skin = slow_skin ? buffers_.low_skin.ptr<uint8_t>(y) : in;
    float* bg = state.background.ptr<float>(y);
    for (int x = 0; x < cols; ++x) {
      const float delta = static_cast<float>(g[x]) - bg[x];
      bg[x] = bg[x] + delta * ((in[x] | skin[x]) ? rate_interest : rate);
    }
    if (!chroma) continue;
    const float* rg = buffers_.low_rg.ptr<float>(y);
    float* brg = state.background_rg.ptr<float>(y);
    for (int x = 0; x < cols; ++x) brg[x] = brg[x] + (rg[x] - brg[x]) * ((in[x] | skin[x]) ? rate_interest : rate);
  }
  grey.copyTo(state.previous);
}

void CameraDetector::LowResLines() {
  DetectorStages& st = stages_;
  const double f = factor_;
  auto t = Clock::now();
  cv::Mat gx, strength;
  cv::Sobel(st.low_grey, gx, CV_16S, 1, 0, 3);
  // Where R - G changed from its background (at the pixel or a horizontal
  // neighbour), its gradient stands in for the grey one when stronger.
  // (Interest leaves that change empty without chroma_background or colour.)
  if (!buffers_.low_rg_change.empty()) {
    cv::Sobel(buffers_.low_rg, buffers_.low_rg_dx, CV_32F, 1, 0, 3);
    const float min_change = static_cast<float>(options_.chroma_change_min);
    const int w = gx.cols;
    for (int y = 0; y < gx.rows; ++y) {
      const float* ch = buffers_.low_rg_change.ptr<float>(y);
      const float* d = buffers_.low_rg_dx.ptr<float>(y);
      int16_t* g = gx.ptr<int16_t>(y);
      for (int x = 0; x < w; ++x) {
        const float most = std::max({ch[x], x > 0 ? ch[x - 1] : 0.0f, x + 1 < w ? ch[x + 1] : 0.0f});
        if (most >= min_change && std::abs(d[x]) > std::abs(static_cast<float>(g[x])))
          g[x] = cv::saturate_cast<int16_t>(d[x]);
      }
    }
  }
  VerticalEdges(gx, st.interest, options_.edge_min_grey_per_px * kSobelPerGrey, st.low_edges, strength);
  st.stage_ms[static_cast<int>(Stage::kEdges)] = MsSince(t);

  t = Clock::now();
  const int min_rows = std::max(3, cvRound(options_.min_edge_length_px / f));
  st.low_regions = GrowVerticalRegions(st.low_edges, strength, min_rows);
  LineFitOptions lo;
  lo.min_rows = min_rows;
  lo.split_residual_px = std::max(0.75, options_.split_residual_px / f);
  lo.split_strength_ratio = options_.split_strength_ratio;
  st.low_lines = FitLines(st.low_regions, lo);
  JoinOptions jo;
  jo.angle_deg = options_.join_angle_deg;
  jo.distance_px = std::max(1.0, options_.join_distance_px / f);
  jo.gap_px = options_.join_gap_px / f;
  jo.strength_ratio = options_.split_strength_ratio;
  st.low_joined = JoinBrokenLines(st.low_lines, jo);
  for (auto& l : st.low_joined) {
    auto outside = [&](double y) {
      int r = cvRound(y), c = cvRound(l.X(y));
      return r < 0 || r >= st.interest.rows || c < 0 || c >= st.interest.cols || !st.interest.at<uint8_t>(r, c);
    };
    l.open_top = outside(l.y0 - 1);
    l.open_bottom = outside(l.y1 + 1);
  }
  st.stage_ms[static_cast<int>(Stage::kLines)] = MsSince(t);

  t = Clock::now();
  PairOptions po;
  po.angle_deg = options_.pair_angle_deg * 1.5;  // low resolution angles are coarse
  po.dx_px = std::max(options_.pair_dx_px, 1.5 * f);
  po.max_height_mm = options_.max_hover_mm + options_.max_finger_width_mm;
  po.display_margin_mm = options_.display_margin_mm;
  LineFrame frame{f, {(f - 1) * 0.5, (f - 1) * 0.5}};
  st.low_pairs = PairReflections(st.low_joined, geometry_ ? &*geometry_ : nullptr, frame, po);
  st.stage_ms[static_cast<int>(Stage::kPairs)] = MsSince(t);
  const StageTimer windows_timer(st.stage_ms[static_cast<int>(Stage::kWindows)]);  // to the end, whichever return

  // Fingers: two paired edges, parallel-ish, a finger's width apart, ending
  // at about the same place. Each gets a high-resolution window.
  struct Candidate {
    int a, b;
    double cost;
    double width_mm = 0;
  };
  std::vector<Candidate> candidates, unreflected;
  const MirrorGeometry* geometry = geometry_ ? &*geometry_ : nullptr;
  const int np = static_cast<int>(st.low_pairs.size());
  for (int i = 0; i < np; ++i) {
    for (int j = i + 1; j < np; ++j) {
      const ReflectionPair& p = st.low_pairs[i];
      const ReflectionPair& q = st.low_pairs[j];
      const EdgeLine& fp = st.low_joined[p.finger];
      const EdgeLine& fq = st.low_joined[q.finger];
      double y = std::max(fp.y1, fq.y1);
      double width_px = std::abs(fp.X(y) - fq.X(y)) * f;
      double angle = std::abs(fp.AngleDeg() - fq.AngleDeg());
      if (angle > 2 * options_.pair_angle_deg) continue;
      double px_per_mm = (geometry && p.mirror) ? geometry->PxPerMm(p.mirror->point_in_display) : 1.0;
      double width_mm = width_px / std::max(1e-9, px_per_mm);
      if (width_mm < options_.min_finger_width_mm || width_mm > options_.max_finger_width_mm) continue;
      if (std::abs(fp.y1 - fq.y1) * f > 0.75 * width_px + 2 * f) continue;
      double mid = 0.5 * (options_.min_finger_width_mm + options_.max_finger_width_mm);
      candidates.push_back({i, j, angle / (2 * options_.pair_angle_deg) + std::abs(width_mm - mid) / mid +
                                      0.5 * (p.cost + q.cost)});
    }
  }
  std::sort(candidates.begin(), candidates.end(), [](const auto& a, const auto& b) { return a.cost < b.cost; });
  std::vector<char> used(np, 0);
  const double pad = options_.roi_pad_px;
  cv::Rect bounds(0, 0, st.low_grey.cols * factor_, st.low_grey.rows * factor_);
  auto add_window = [&](LowResFinger finger, double reflection_top) {
    double y_end = std::max(finger.left.y1, finger.right.y1);
    double up = std::min(3 * pad, y_end - std::min(finger.left.y0, finger.right.y0));
    double x0 = std::min({finger.left.X(y_end - up), finger.left.X(y_end), finger.left.X(reflection_top)});
    double x1 = std::max({finger.right.X(y_end - up), finger.right.X(y_end), finger.right.X(reflection_top)});
    cv::Rect r(cv::Point(cvFloor(x0 - pad), cvFloor(y_end - up - pad)),
               cv::Point(cvCeil(x1 + pad), cvCeil(reflection_top + pad)));
    finger.roi = r & bounds;
    if (finger.roi.area() > 0) st.low_fingers.push_back(finger);
  };
  for (const auto& c : candidates) {
    if (used[c.a] || used[c.b]) continue;
    used[c.a] = used[c.b] = 1;
    LowResFinger finger;
    finger.left_pair = c.a;
    finger.right_pair = c.b;
    const ReflectionPair& pa = st.low_pairs[c.a];
    const ReflectionPair& pb = st.low_pairs[c.b];
    finger.left = Scaled(st.low_joined[pa.finger], f);
    finger.right = Scaled(st.low_joined[pb.finger], f);
    double y_end = std::max(finger.left.y1, finger.right.y1);
    if (finger.left.X(y_end) > finger.right.X(y_end)) {
      std::swap(finger.left, finger.right);
      std::swap(finger.left_pair, finger.right_pair);
    }
    finger.width_px = finger.right.X(y_end) - finger.left.X(y_end);
    add_window(finger, std::max(pa.reflection_end_px.y, pb.reflection_end_px.y));
  }
  const double typical_mm = 0.5 * (options_.min_finger_width_mm + options_.max_finger_width_mm);
  // Fingers whose reflection the pairing missed (the reflection's edges too
  // dim at low resolution, or cut by the interest mask): two unpaired edges
  // a finger's width apart, leaning alike, ending at about the same row,
  // their lower end over the display. The high-resolution pass decides.
  if (geometry && options_.unreflected_windows > 0.5) {
    const int nl = static_cast<int>(st.low_joined.size());
    std::vector<char> in_pair(nl, 0);
    for (const auto& p : st.low_pairs) in_pair[p.finger] = in_pair[p.reflection] = 1;
    const double o = (f - 1) * 0.5;
    const double min_len = options_.min_edge_length_px;
    std::vector<double> angle_deg(nl);  // each line's, once (not per pair)
    for (int i = 0; i < nl; ++i) angle_deg[i] = st.low_joined[i].AngleDeg();
    for (int i = 0; i < nl; ++i) {
      const EdgeLine& la = st.low_joined[i];
      if (in_pair[i] || (la.y1 - la.y0) * f < min_len) continue;
      for (int j = i + 1; j < nl; ++j) {
        const EdgeLine& lb = st.low_joined[j];
        if (in_pair[j] || (lb.y1 - lb.y0) * f < min_len) continue;
        const double angle = std::abs(angle_deg[i] - angle_deg[j]);
        if (angle > 2 * options_.pair_angle_deg) continue;
        const double y = std::max(la.y1, lb.y1);
        const double width_px = std::abs(la.X(y) - lb.X(y)) * f;
        if (width_px < 4 || std::abs(la.y1 - lb.y1) * f > 0.75 * width_px + 2 * f) continue;
        const cv::Point2d end(0.5 * (la.X(y) + lb.X(y)) * f + o, y * f + o);
        // The edges often fade a little above the tip (where the background
        // behind matches the finger): look for the glass a width lower.
        const auto g = geometry->GlassPoint(end + cv::Point2d(0, width_px));
        if (!g || !geometry->display().Contains(g->x, g->y, options_.display_margin_mm)) continue;
        const double md = geometry->MirrorDirectionDegFast(end);
        if (std::abs(0.5 * (angle_deg[i] + angle_deg[j]) - md) > options_.max_slope_deg) continue;
        const double width_mm = width_px / std::max(1e-9, geometry->PxPerMm(*g));
        if (width_mm < options_.min_finger_width_mm || width_mm > options_.max_finger_width_mm) continue;
        const double mid = 0.5 * (options_.min_finger_width_mm + options_.max_finger_width_mm);
        unreflected.push_back({i, j, angle / (2 * options_.pair_angle_deg) + std::abs(width_mm - mid) / mid, width_mm});
      }
    }
    std::sort(unreflected.begin(), unreflected.end(), [](const auto& a, const auto& b) { return a.cost < b.cost; });
    std::vector<char> line_used(nl, 0);
    std::vector<double> used_width_mm(nl, 0);
    for (const auto& c : unreflected) {
      if (line_used[c.a] || line_used[c.b]) continue;
      line_used[c.a] = line_used[c.b] = 1;
      used_width_mm[c.a] = used_width_mm[c.b] = c.width_mm;
      LowResFinger finger;
      finger.left = Scaled(st.low_joined[c.a], f);
      finger.right = Scaled(st.low_joined[c.b], f);
      const double y_end = std::max(finger.left.y1, finger.right.y1);
      if (finger.left.X(y_end) > finger.right.X(y_end)) std::swap(finger.left, finger.right);
      finger.width_px = finger.right.X(y_end) - finger.left.X(y_end);
      finger.unreflected = true;
      // Where the end and the reflection's place below it (1.5 widths and
      // the margin) run off the image's lower border, the two edges are
      // nearly always the scene's own mirror image running down to the
      // border: on five sessions such windows grew no area but once in 500
      // frames, yet were a third of all windows' pixels. No window.
      const double reflection_top = y_end + 1.5 * finger.width_px;
      if (cvCeil(reflection_top + pad) >= bounds.height) continue;
      add_window(finger, reflection_top);
    }
    // One unpaired edge over the display with no partner (a finger at the
    // image's border, or whose other side matches the background): a finger
    // of typical width on either side of it; skin decides which.
    for (int i = 0; i < nl && options_.lone_edge_windows > 0.5; ++i) {
      const EdgeLine& la = st.low_joined[i];
      if (in_pair[i] || (la.y1 - la.y0) * f < min_len) continue;
      // An edge the unreflected pairing took is tried alone too when that
      // pair's width is far from a typical finger's: such a pair is often a
      // finger's one visible edge and some other edge, its middle (where its
      // window's area is seeded) off the finger, which may lie on either
      // side of the edge. (The width is measured where the glass lies a
      // width below the pair's end, which compresses wide pairs: 42 mm
      // between two edges can read as 18 mm.)
      if (line_used[i] && std::abs(used_width_mm[i] - typical_mm) <= options_.lone_edge_width_tolerance * typical_mm) continue;
      const cv::Point2d end(la.X(la.y1) * f + o, la.y1 * f + o);
      const double lean_deg = std::abs(angle_deg[i] - geometry->MirrorDirectionDegFast(end));
      if (lean_deg > options_.max_slope_deg) continue;
      const auto g0 = geometry->GlassPoint(end);
      double width_px = g0 ? typical_mm * geometry->PxPerMm(*g0) : 0;
      const auto g = g0 ? geometry->GlassPoint(end + cv::Point2d(0, width_px)) : std::nullopt;
      if (!g || !geometry->display().Contains(g->x, g->y, options_.display_margin_mm)) {
        // No glass under it over the display: a finger hovering over the
        // display's far part still may be, if the ray passes through the
        // volume it can hover in (its width from the middle of that part).
        if (options_.hover_volume_windows < 0.5) continue;
        const auto v = geometry->VolumePoint(end, options_.max_hover_mm, options_.display_margin_mm);
        if (!v) continue;
        width_px = typical_mm * geometry->PxPerMm(*v);
        // The scene behind stands upright: of the false tips these windows
        // found, two fifths lay on edges within 2 deg of the vertical, of
        // the true ones a twelfth.
        if (lean_deg < options_.hover_min_lean_deg) continue;
      }
      const EdgeLine edge = Scaled(la, f);
      for (int side = -1; side <= 1; side += 2) {
        LowResFinger finger;
        finger.width_px = width_px;
        finger.left = finger.right = edge;
        (side < 0 ? finger.left : finger.right).b += side * width_px;
        finger.single_edge = finger.unreflected = true;
        finger.seen_side = -side;
        add_window(finger, end.y + 1.5 * width_px);
      }
    }
  }
  // A finger whose other edge is lost against the background: one paired
  // edge, the finger of typical width on either side of it; the
  // high-resolution pass keeps the side where it finds the rounded end.
  for (int i = 0; i < np && options_.single_edge_windows > 0.5; ++i) {
    if (used[i]) continue;
    const ReflectionPair& p = st.low_pairs[i];
    double px_per_mm = (geometry && p.mirror) ? geometry->PxPerMm(p.mirror->point_in_display) : 0.0;
    if (px_per_mm <= 0) continue;
    EdgeLine edge = Scaled(st.low_joined[p.finger], f);
    for (int side = -1; side <= 1; side += 2) {
      LowResFinger finger;
      finger.width_px = typical_mm * px_per_mm;
      finger.left_pair = finger.right_pair = i;
      finger.left = finger.right = edge;
      (side < 0 ? finger.left : finger.right).b += side * finger.width_px;
      finger.single_edge = true;
      finger.seen_side = -side;
      add_window(finger, p.reflection_end_px.y);
    }
  }
  // Fingers whose edges the pairing missed (a finger pointing at the camera
  // shows no long sides): the rounded lower ends of the low-resolution
  // Canny curves inside the interest areas, of a fingertip's width where
  // they stand on the glass, each get a window too.
  if (!geometry || options_.curve_end_windows < 0.5) return;
  // cv::Canny(st.low_grey, low_canny, low, high, 3, true), which takes its
  // Sobel gradients with the border replicated.
  cv::Mat low_canny;
  Sobel3x3(st.low_grey, buffers_.low_dx, buffers_.low_dy, buffers_.sobel_rows, true);  // cv::Sobel, BORDER_REPLICATE
  Canny16(buffers_.low_dx, buffers_.low_dy, low_canny, options_.canny_low_grey * kSobelPerGrey * 0.5,
          options_.canny_high_grey * kSobelPerGrey * 0.5, true, buffers_.canny);
  low_canny &= st.interest;
  const size_t paired_windows = st.low_fingers.size();
  for (const Cup& cup : FindCups(low_canny, 3, 1.0)) {
    const cv::Point2d p = cup.p * f + cv::Point2d((f - 1) * 0.5, (f - 1) * 0.5);
    auto g = geometry->GlassPoint(p);
    if (!g) continue;
    const double w = typical_mm * geometry->PxPerMm(*g);
    if (w < 3 || cup.spread * f > 1.6 * w) continue;
    bool covered = false;
    for (size_t i = 0; i < paired_windows && !covered; ++i) covered = st.low_fingers[i].roi.contains(p);
    if (covered) continue;
    LowResFinger finger;
    finger.width_px = w;
    finger.left.b = p.x - 0.5 * w;
    finger.right.b = p.x + 0.5 * w;
    finger.left.y0 = finger.right.y0 = p.y - 2 * w;
    finger.left.y1 = finger.right.y1 = p.y - 0.25 * w;
    finger.from_cup = true;
    // Only the end itself is looked at: a window of two widths around it.
    finger.roi = cv::Rect(cv::Point(cvFloor(p.x - w), cvFloor(p.y - w)), cv::Point(cvCeil(p.x + w), cvCeil(p.y + w))) & bounds;
    if (finger.roi.area() > 0) st.low_fingers.push_back(finger);
  }
}

void CameraDetector::HighRes(const cv::Mat& image) {
  DetectorStages& st = stages_;
  const MirrorGeometry* geometry = geometry_ ? &*geometry_ : nullptr;
  refined_.clear();
  LineFitOptions lo;
  lo.min_rows = std::max(4, cvRound(options_.min_edge_length_px * 0.5));
  lo.split_residual_px = std::max(0.5, options_.split_residual_px * 0.5);
  // At full resolution the finger's rounded end already breaks its edge from
  // the reflection's; shading along a finger must not split it.
  lo.split_strength_ratio = 1e9;
  JoinOptions jo;
  jo.angle_deg = options_.join_angle_deg;
  jo.distance_px = options_.join_distance_px;
  jo.gap_px = options_.join_gap_px;
  jo.strength_ratio = 1e9;

  const auto t_edges = Clock::now();
  const bool skin = image.channels() == 3 && options_.skin_area > 0.5;
  // A window of one edge and a guessed other (single-edge, lone-edge) keeps
  // its edges as they are, so where its area would be seeded is known now:
  // when that pixel and its neighbours are not skin, the area cannot start
  // (FillFinger) and the window is not looked at. Most of them lie on the
  // wrong side of their edge. The same test on the low-resolution edges of
  // an unreflected pair (the high-resolution pass would refine them, moving
  // the seed a little) takes a third of those windows, half their pixels:
  // on six sessions they were 40% of all windows' pixels for an eighth of
  // the true tips, and without the ones it takes both 2D and end-to-end
  // precision and recall rose slightly (README, round 14).
  if (skin) {
    auto seed_off_skin = [&](const LowResFinger& f) {
      const double y_end = std::max(f.left.y1, f.right.y1);
      const double width = f.right.X(y_end) - f.left.X(y_end);
      if (width < 3) return false;  // "too narrow", as before
      const cv::Point seed = AreaSeed(f.left, f.right, y_end, width);
      return !f.roi.contains(seed) || !SkinNear(image, seed, options_);
    };
    std::erase_if(st.low_fingers, [&](const LowResFinger& f) { return (f.single_edge || f.unreflected) && seed_off_skin(f); });
  }
  // Windows overlap (the sum of their areas is often twice their union):
  // gradients and Canny once over each group of overlapping windows (the
  // box around the group), each window a view. Groups, not one box around
  // all: two hands far apart leave most of the frame between them.
  std::vector<cv::Rect> windows;
  for (const LowResFinger& f : st.low_fingers) windows.push_back(f.roi);
  const std::vector<cv::Rect> groups = WindowGroups(windows);
  const double canny_low = options_.canny_low_grey * kSobelPerGrey, canny_high = options_.canny_high_grey * kSobelPerGrey;
  // In the detector's full-frame buffers (no allocation, no fresh pages, once
  // the first frame has sized them); the groups are disjoint.
  Buffers& b = buffers_;
  for (cv::Mat* m : {&b.box_skin, &b.box_edges}) m->create(image.size(), CV_8U);
  for (cv::Mat* m : {&b.box_dx, &b.box_dy}) m->create(image.size(), CV_16S);
  // ... and the lines once per group: each window takes those it holds.
  std::vector<EdgeLine> all_lines;
  // One group's gradients, Canny and skin into views of the buffers (of the
  // frame, or of it smoothed for noise), and its lines.
  auto group_edges = [&](const cv::Rect& g, const cv::Mat& grey, const cv::Mat& bgr, cv::Mat& dx, cv::Mat& dy,
                         cv::Mat& edges, cv::Mat& skin_mask) {
    GradientsAndCanny(grey(g), canny_low, canny_high, dx, dy, edges, b.canny, b.sobel_rows);
    if (skin) SkinMask(bgr(g), options_, skin_mask);
    return CannyLines(edges, dx, g.tl(), lo, jo, geometry, options_.max_slope_deg);
  };
  for (const cv::Rect& g : groups) {
    cv::Mat g_dx = b.box_dx(g), g_dy = b.box_dy(g), g_edges = b.box_edges(g), g_skin = b.box_skin(g);
    // The frame's grey is already in b.grey (the downscale made it).
    for (const EdgeLine& l : group_edges(g, b.grey, image, g_dx, g_dy, g_edges, g_skin)) {
      st.high_lines.push_back(l);
      if (l.y1 - l.y0 >= lo.min_rows) all_lines.push_back(l);
    }
  }
  std::vector<double> all_angles(all_lines.size());  // each line's, once (not per window)
  for (size_t k = 0; k < all_lines.size(); ++k) all_angles[k] = all_lines[k].AngleDeg();
  st.stage_ms[static_cast<int>(Stage::kHighResEdges)] = MsSince(t_edges);
  const auto t_tips = Clock::now();
  // A noisy sensor: Canny would mark the noise and break the finger's area
  // apart. Each window estimates the noise from its gradients (median
  // |dI/dx| of a flat image with noise sigma is 2.34 sigma in Sobel units);
  // above max_noise_grey it looks at the image through a 3x3 median, which
  // keeps the finger's outline sharp (a Gaussian blur measured far worse:
  // the area then leaks through softened outlines). The smoothed image, its
  // gradients, Canny, skin and lines are made once per group, when its first
  // noisy window needs them, like the unsmoothed ones, over the boxes of the
  // groups the noisy windows make among themselves (a window of its own
  // each, as before round 23, smoothed the pixels that windows share once per
  // window: at sensor noise 5 half of the detector's time).
  std::vector<char> noisy(st.low_fingers.size(), 0);
  std::vector<cv::Rect> noisy_windows;
  for (size_t i = 0; i < st.low_fingers.size(); ++i)
    if ((noisy[i] = MedianAbs(b.box_dx(st.low_fingers[i].roi)) / 2.34 > options_.max_noise_grey))
      noisy_windows.push_back(st.low_fingers[i].roi);
  const std::vector<cv::Rect> noisy_groups = WindowGroups(noisy_windows);
  struct Smoothed {
    bool made = false;
    std::vector<EdgeLine> lines;  // long enough to refine an edge with
    std::vector<double> angles;
  };
  std::vector<Smoothed> smoothed(noisy_groups.size());
  auto smoothed_group = [&](size_t k) -> const Smoothed& {
    Smoothed& s = smoothed[k];
    if (s.made) return s;
    s.made = true;
    const cv::Rect& g = noisy_groups[k];
    b.smooth_bgr.create(image.size(), image.type());
    for (cv::Mat* m : {&b.smooth_grey, &b.smooth_edges, &b.smooth_skin}) m->create(image.size(), CV_8U);
    for (cv::Mat* m : {&b.smooth_dx, &b.smooth_dy}) m->create(image.size(), CV_16S);
    cv::Mat bgr = b.smooth_bgr(g), grey = b.smooth_grey(g), dx = b.smooth_dx(g), dy = b.smooth_dy(g),
            edges = b.smooth_edges(g), skin_view = b.smooth_skin(g);
    cv::medianBlur(image(g), bgr, 3);
    if (bgr.channels() == 3)
      cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
    else
      bgr.copyTo(grey);
    for (const EdgeLine& l : group_edges(g, b.smooth_grey, b.smooth_bgr, dx, dy, edges, skin_view))
      if (l.y1 - l.y0 >= lo.min_rows) s.lines.push_back(l), s.angles.push_back(l.AngleDeg());
    return s;
  };
  // Every window's area in one buffer, sized once per frame (no allocation
  // per window once the frames' sizes settle).
  size_t area_offset = 0;
  {
    size_t total = 0;
    for (const LowResFinger& finger : st.low_fingers) total += static_cast<size_t>(std::max(0, finger.roi.area()));
    if (b.areas.size() < total) b.areas.resize(total);
  }
  for (size_t i = 0; i < st.low_fingers.size(); ++i) {
    const LowResFinger& finger = st.low_fingers[i];
    const cv::Rect& roi = finger.roi;
    cv::Mat dx = b.box_dx(roi), dy = b.box_dy(roi), edges = b.box_edges(roi), window = image(roi);
    cv::Mat window_skin = skin ? b.box_skin(roi) : cv::Mat();
    const std::vector<EdgeLine>* lines = &all_lines;
    const std::vector<double>* angles = &all_angles;
    if (noisy[i]) {
      size_t k = 0;
      while (k + 1 < noisy_groups.size() && (noisy_groups[k] & roi) != roi) ++k;
      const Smoothed& s = smoothed_group(k);
      dx = b.smooth_dx(roi), dy = b.smooth_dy(roi), edges = b.smooth_edges(roi), window = b.smooth_bgr(roi);
      window_skin = skin ? b.smooth_skin(roi) : cv::Mat();
      lines = &s.lines;
      angles = &s.angles;
    }
    // Refine each of the finger's two edges with the best matching
    // full-resolution line in the window (near it at its end, same direction).
    EdgeLine left = finger.left, right = finger.right;
    double best_l = 1e9, best_r = 1e9;
    const double coarse_angle[2] = {finger.left.AngleDeg(), finger.right.AngleDeg()};
    for (size_t k = 0; k < (finger.single_edge ? 0 : lines->size()); ++k) {
      const EdgeLine& s = (*lines)[k];
      const double mid = 0.5 * (s.y0 + s.y1);
      if (s.y1 < roi.y || s.y0 > roi.br().y || s.X(mid) < roi.x || s.X(mid) > roi.br().x) continue;
      for (int side = 0; side < 2; ++side) {
        const EdgeLine& coarse = side == 0 ? finger.left : finger.right;
        double y = std::min(s.y1, coarse.y1);
        double off = std::abs(s.X(y) - coarse.X(y));
        double ang = std::abs((*angles)[k] - coarse_angle[side]);
        if (off > 1.5 * st.factor + 2 || ang > 2 * options_.join_angle_deg) continue;
        double cost = off + 0.2 * ang - 0.02 * (std::min(s.y1, double(roi.br().y)) - std::max(s.y0, double(roi.y)));
        if (side == 0 && cost < best_l) best_l = cost, left = s;
        if (side == 1 && cost < best_r) best_r = cost, right = s;
      }
    }
    st.roi_canny.push_back(edges);  // a view of the detector's buffer (see DetectorStages)
    refined_.push_back(finger);
    refined_.back().left = left;
    refined_.back().right = right;
    st.roi_fill.emplace_back();
    st.roi_outcome.push_back(WindowOutcome::kTooNarrow);
    st.roi_bottom.emplace_back(-1, -1);
    st.rois.push_back(roi);

    double y_end = std::max(left.y1, right.y1);
    double x_l = left.X(y_end), x_r = right.X(y_end);
    double width_px = x_r - x_l;
    if (width_px < 3) continue;
    // The tip: the lowest point of the finger's own area (FillFinger), if
    // that area ends in a rounded end and is not the scene behind.
    std::optional<Fill> fill = FillFinger(window, edges, dy, roi, left, right, y_end, width_px, options_.fill_step_grey,
                                          window_skin, options_.merge_chroma, &st.roi_outcome.back(), options_.end_chroma,
                                          cv::Mat(roi.size(), CV_8U, b.areas.data() + area_offset));
    area_offset += static_cast<size_t>(roi.area());
    WindowOutcome& outcome = st.roi_outcome.back();
    if (!fill) continue;
    st.roi_fill.back() = fill->mask;
    st.roi_bottom.back() = fill->bottom;
    outcome = WindowOutcome::kFlatEnd;
    if (fill->cap_fraction < options_.min_cap_fraction) continue;
    // An end that looks flat may be the corridor's, not the finger's: a
    // corridor narrower than the finger (a guessed other edge, a slanted
    // one) clips the area to a strip, which then fills the corridor, and the
    // strip's end is its cut through the rounded end. The window's edges
    // still show that rounded end under the area's lowest point.
    // (Its edges are looked at last, after every other test: the curves cost
    // more than the rest.)
    const bool flat = fill->cap_fraction > options_.max_cap_fraction || fill->cap_of_widest > options_.max_cap_of_widest;
    const bool clipped = fill->widest_px >= 0.8 * width_px;
    if (flat && !(options_.flat_cup_rise > 0 && clipped)) continue;
    // A rounded end's lowest point lies between the edges; a corner where
    // one edge meets a background band lies on that edge.
    const double inset = std::min(fill->bottom.x - left.X(fill->bottom.y), right.X(fill->bottom.y) - fill->bottom.x);
    // A finger slanting at t from the image's vertical: the lowest point of
    // its rounded end (radius r) lies r (1 - sin t) inside its lower edge
    // across it, (1 - sin t) / 2 of the width between its edges along a row.
    // Its slant is its edges' or its area's midline's, the nearer upright:
    // a slanted corridor over an upright area is no slanted finger.
    const bool slant_inset = inset < options_.min_tip_inset_fraction * width_px;
    if (slant_inset) {
      if (options_.slant_inset_share <= 0) continue;
      const auto axis = AreaAxisSlope(fill->mask, fill->bottom.y - roi.y, width_px, std::max(1.0, options_.axis_widths));
      const double slope = std::min(std::abs(0.5 * (left.m + right.m)), axis ? std::abs(*axis) : 0.0);
      const double slanted_inset = 0.5 * (1 - std::sin(std::atan(slope)));
      if (inset < options_.slant_inset_share * slanted_inset * width_px) continue;
    }
    outcome = WindowOutcome::kBackground;
    // One edge seen: the area must run along it (the scene behind, grown
    // from the guessed side, ends elsewhere). The edge is the low-resolution
    // line's: half a low-resolution pixel and two more of tolerance.
    if (finger.single_edge && options_.min_edge_support > 0 &&
        EdgeSupport(fill->mask, roi.tl(), finger.seen_side < 0 ? left : right, finger.seen_side, 0.5 * factor_ + 2) <
            options_.min_edge_support)
      continue;
    // Not while the background is still the first frame: a hand over the
    // glass then is in it, and its fingers, still or slow, would differ
    // from it too little (seed 8, camera 2, frames 1-6).
    if (!st.change.empty() && st.background_frames >= options_.change_warmup_frames &&
        MeanInside(st.change, fill->mask, roi.tl(), factor_) < options_.min_change_grey)
      continue;
    // Shading changes brightness, not chromaticity: the area's mean colour
    // tells skin from the wood, glass and walls behind it. With skin_area
    // every pixel of the area is skin, and so is their mean (its r and g are
    // averages of the pixels'): only without it is the mean tested.
    outcome = WindowOutcome::kNotSkin;
    if (window.channels() == 3 && options_.skin_area <= 0.5 && !IsSkinColour(cv::mean(window, fill->mask), options_))
      continue;
    // A fist, a palm or a knuckle ends round too, but its skin runs on to
    // either side well beyond the corridor of edges a finger's width apart.
    outcome = WindowOutcome::kWideEnd;
    if (window.channels() == 3 && options_.max_end_width_fraction > 0) {
      const cv::Point above(cvRound(fill->bottom.x), cvRound(fill->bottom.y - 0.25 * width_px));
      const int limit = cvCeil(options_.max_end_width_fraction * width_px);
      // Shading lines across a fist's rounded side, along which its skin
      // stays, do not stop the run (end_run_edge_grey); the dark gap between
      // two fingers does.
      if (SkinRunPx(image, above, edges, roi.tl(), limit, options_, dx) > options_.max_end_width_fraction * width_px) continue;
    }
    outcome = WindowOutcome::kLowScore;
    cv::Point2d tip = fill->bottom;
    // An end the image's left or right border cuts: the corrections below
    // assume the whole rounded end in view (its chords' middles, its circle).
    const bool cut_by_border =
        options_.border_cut_widths > 0 &&
        EndCutByBorder(fill->mask, roi, image.cols, fill->bottom.y, options_.border_cut_widths * width_px);
    // Its column: the middle of the rounded end's lowest rows (their chords).
    if (options_.end_chord_widths > 0 && !cut_by_border) {
      const double cx = EndChordCentre(fill->mask, std::max(1, cvRound(options_.end_chord_widths * width_px)),
                                       cvFloor(fill->bottom.y) - roi.y + 1);
      if (cx >= 0) tip.x = cx + roi.x;
    }
    // The rounded end is a circle of radius r = width / 2 about c; the
    // silhouette's lowest point is c + r down the image, the tip point
    // closest to the glass c + r cos(depression) along the mirror direction m
    // (straight down into the glass, as this camera sees it, which leans
    // away from the image's vertical off the image's centre). So move along
    // the circle to its extreme in m, then r (1 - cos(depression)) back up m.
    if (geometry && !cut_by_border) {
      const double md = geometry->MirrorDirectionDegFast(tip) * CV_PI / 180;
      const double dep = geometry->DepressionRadFast(tip);
      const double r = 0.5 * width_px;
      const cv::Point2d m(std::sin(md), std::cos(md));
      tip += r * (m - cv::Point2d(0, 1)) - r * (1 - std::cos(dep)) * m;
    }
    if (finger.from_track && cv::norm(tip - finger.last_tip) > options_.track_move_fraction * width_px) continue;
    Detection d;
    d.tip_px = tip;
    d.window = static_cast<int>(st.rois.size()) - 1;
    d.width_px = width_px;
    d.slant_inset = slant_inset;
    const double pair_cost = finger.from_cup || finger.unreflected || finger.from_track ? 1.0
                                             : st.low_pairs[finger.left_pair].cost + st.low_pairs[finger.right_pair].cost;
    // A finger fills the corridor between its edges.
    const double filled = std::min(1.0, fill->width_fraction);
    d.score = std::clamp(1.0 - 0.2 * pair_cost - 0.4 * (1.0 - filled) - (finger.single_edge ? 0.2 : 0.0), 0.0, 1.0);
    d.left_pair = finger.left_pair;
    d.right_pair = finger.right_pair;
    if (d.score < options_.min_score) continue;
    outcome = WindowOutcome::kFlatEnd;
    if (flat && !RoundEndUnder(edges, fill->bottom - cv::Point2d(roi.tl()), fill->widest_px, options_.flat_cup_rise)) continue;
    // The image direction, once the tip is kept: its area's midline, else its edges' mean slope.
    double m = 0.5 * (left.m + right.m);
    if (options_.axis_widths > 0)
      if (const auto axis = AreaAxisSlope(fill->mask, fill->bottom.y - roi.y, width_px, options_.axis_widths)) m = *axis;
    d.yaw_deg = std::atan2(1.0, m) * 180.0 / CV_PI;
    outcome = WindowOutcome::kTip;
    st.detections.push_back(d);
  }
  st.tip_candidates = st.detections;
  std::vector<Detection> kept = OnePerFingertip(std::move(st.detections), st.rois, st.roi_fill, options_);
  if (geometry) DropReflectionEnds(kept, *geometry, options_);
  st.detections = std::move(kept);
  st.stage_ms[static_cast<int>(Stage::kTips)] = MsSince(t_tips);
}

}  // namespace mt::mirror
