#include "engine/mirror/edge_lines.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include <opencv2/core/hal/intrin.hpp>

namespace mt::mirror {

double EdgeLine::AngleDeg() const { return std::atan(m) * 180.0 / CV_PI; }

void EdgeLine::Refit() {
  double den = n * syy - sy * sy;
  if (n < 2 || std::abs(den) < 1e-12) {
    m = 0;
    b = n > 0 ? sx / n : 0;
  } else {
    m = (n * sxy - sy * sx) / den;
    b = (sx - m * sy) / n;
  }
  // sum (x - m y - b)^2 expanded over the sums.
  double sse = sxx + m * m * syy + n * b * b - 2 * m * sxy - 2 * b * sx + 2 * m * b * sy;
  rms_px = n > 0 ? std::sqrt(std::max(0.0, sse) / n) : 0;
  support = static_cast<int>(n);
}

namespace {

// The first nonzero pixel at or after x in a row of w (w when none): edge
// maps are mostly empty, so sixteen pixels are looked at a time.
int NextEdge(const int8_t* s, int x, int w) {
#if CV_SIMD128
  const cv::v_uint8x16 zero = cv::v_setzero_u8();
  for (; x + 16 <= w; x += 16) {
    const unsigned set = static_cast<unsigned>(cv::v_signmask(cv::v_load(reinterpret_cast<const uint8_t*>(s) + x) != zero));
    if (set) return x + __builtin_ctz(set);
  }
#endif
  while (x < w && !s[x]) ++x;
  return x;
}

// unsigned_edges: any nonzero pixel is +1.
std::vector<EdgeChain> Grow(const cv::Mat& sign, const cv::Mat& strength, int min_rows, bool unsigned_edges) {
  CV_Assert(sign.depth() == CV_8S && sign.channels() == 1 && strength.type() == CV_16S && sign.size() == strength.size());
  const int w = sign.cols, h = sign.rows;
  // A chain while it grows: one pixel a row from y0; its last four columns
  // (for its direction) in a ring, the newest at (n - 1) & 3. The pixels go
  // into one pool in row order; only the chains long enough to be kept
  // become EdgeChains (most of a Canny map's chains are short).
  struct Growing {
    int sign, y0, n, extended_row;
    int last[4];
  };
  struct Pixel {
    int chain, x, strength;
  };
  // Scratch kept between calls.
  thread_local std::vector<Growing> chains;
  thread_local std::vector<Pixel> pool;
  thread_local std::vector<int> prev, cur;  // prev[x + 1]: chain whose last pixel is (x, y-1); cur likewise for row y
  chains.clear();
  pool.clear();
  prev.assign(w + 2, -1);
  cur.assign(w + 2, -1);
  for (int y = 0; y < h; ++y) {
    const int8_t* s = sign.ptr<int8_t>(y);
    const int16_t* g = strength.ptr<int16_t>(y);
    auto value = [&](int x) { return unsigned_edges ? 1 : static_cast<int>(s[x]); };
    std::fill(cur.begin(), cur.end(), -1);
    for (int x = NextEdge(s, 0, w); x < w; x = NextEdge(s, x + 1, w)) {
      // A run of three or more edge pixels along a row is a horizontal edge
      // crossing: skip it so a vertical edge is not led astray (joining
      // bridges the one-row break).
      int run_end = x;
      while (run_end + 1 < w && s[run_end + 1]) ++run_end;
      if (run_end - x >= 2) {
        x = run_end;
        continue;
      }
      for (int px = x; px <= run_end; ++px) {
        // Of the regions ending next to this pixel, continue the one whose
        // own direction points here.
        int chosen = -1;
        double best = 1.6;
        for (int dx = -1; dx <= 1; ++dx) {
          int c = prev[px + dx + 1];
          if (c < 0 || chains[c].sign != value(px) || chains[c].extended_row == y) continue;
          const Growing& ch = chains[c];
          const int newest = ch.last[(ch.n - 1) & 3];
          double slope = ch.n >= 4 ? (newest - ch.last[ch.n & 3]) / 3.0 : 0.0;  // xs[n-1] - xs[n-4]
          double miss = std::abs(px - (newest + slope));
          if (miss < best) best = miss, chosen = c;
        }
        if (chosen < 0) {
          chosen = static_cast<int>(chains.size());
          chains.push_back(Growing{value(px), y, 0, -1, {0, 0, 0, 0}});
        }
        Growing& ch = chains[chosen];
        ch.last[ch.n & 3] = px;
        ++ch.n;
        ch.extended_row = y;
        pool.push_back({chosen, px, std::abs(g[px])});
        cur[px + 1] = chosen;
      }
      x = run_end;
    }
    std::swap(prev, cur);
  }
  // The long chains, in the order they started, their pixels row by row.
  std::vector<EdgeChain> out;
  thread_local std::vector<int> index;  // chain -> its place in out, -1: too short
  index.assign(chains.size(), -1);
  for (size_t c = 0; c < chains.size(); ++c) {
    if (chains[c].n < min_rows) continue;
    index[c] = static_cast<int>(out.size());
    EdgeChain& e = out.emplace_back();
    e.sign = chains[c].sign;
    e.y0 = chains[c].y0;
    e.xs.reserve(static_cast<size_t>(chains[c].n));
    e.strengths.reserve(static_cast<size_t>(chains[c].n));
  }
  for (const Pixel& p : pool) {
    const int k = index[p.chain];
    if (k < 0) continue;
    out[k].xs.push_back(p.x);
    out[k].strengths.push_back(p.strength);
  }
  return out;
}

}  // namespace

std::vector<EdgeChain> GrowVerticalRegions(const cv::Mat& sign, const cv::Mat& strength, int min_rows) {
  CV_Assert(sign.type() == CV_8S);
  return Grow(sign, strength, min_rows, false);
}

std::vector<EdgeChain> GrowVerticalRegionsUnsigned(const cv::Mat& edges, const cv::Mat& strength, int min_rows) {
  CV_Assert(edges.type() == CV_8U);
  // Read as signed bytes: only zero or not matters.
  const cv::Mat as_signed(edges.rows, edges.cols, CV_8S, const_cast<uint8_t*>(edges.data), edges.step[0]);
  return Grow(as_signed, strength, min_rows, true);
}

namespace {

EdgeLine LineOf(const EdgeChain& c, int i0, int i1) {
  EdgeLine l;
  l.sign = c.sign;
  double strength = 0;
  for (int i = i0; i < i1; ++i) {
    double y = c.y0 + i, x = c.xs[i];
    l.n += 1;
    l.sy += y;
    l.syy += y * y;
    l.sx += x;
    l.sxy += x * y;
    l.sxx += x * x;
    strength += c.strengths[i];
  }
  l.y0 = c.y0 + i0;
  l.y1 = c.y0 + i1 - 1;
  l.strength = strength / std::max(1, i1 - i0);
  l.Refit();
  return l;
}

void SplitAtKinks(const EdgeChain& c, int i0, int i1, const LineFitOptions& o, std::vector<EdgeLine>& out) {
  EdgeLine l = LineOf(c, i0, i1);
  double worst = 0;
  for (int i = i0; i < i1; ++i) worst = std::max(worst, std::abs(c.xs[i] - l.X(c.y0 + i)));
  if (worst <= o.split_residual_px || i1 - i0 < 2 * o.min_rows) {
    out.push_back(l);
    return;
  }
  // Split where the region is farthest from its chord.
  double x0 = c.xs[i0], x1 = c.xs[i1 - 1], n = i1 - 1 - i0;
  int best = i0 + (i1 - i0) / 2;
  double best_d = -1;
  for (int i = i0 + o.min_rows; i <= i1 - o.min_rows; ++i) {
    double d = std::abs(c.xs[i] - (x0 + (x1 - x0) * (i - i0) / n));
    if (d > best_d) best_d = d, best = i;
  }
  SplitAtKinks(c, i0, best, o, out);
  SplitAtKinks(c, best, i1, o, out);
}

// The row where a region's strength steps the most, or -1.
int StrengthStep(const EdgeChain& c, int i0, int i1, const LineFitOptions& o) {
  const int win = std::max(2, o.min_rows / 2);
  int best = -1;
  double best_ratio = o.split_strength_ratio;
  for (int i = i0 + std::max(win, o.min_rows); i <= i1 - std::max(win, o.min_rows); ++i) {
    double a = 0, b = 0;
    for (int k = 1; k <= win; ++k) a += c.strengths[i - k], b += c.strengths[i + k - 1];
    double r = std::max(a, b) / std::max(1.0, std::min(a, b));
    if (r > best_ratio) best_ratio = r, best = i;
  }
  return best;
}

}  // namespace

std::vector<EdgeLine> FitLines(const std::vector<EdgeChain>& chains, const LineFitOptions& o) {
  std::vector<EdgeLine> out;
  for (const auto& c : chains) {
    int n = static_cast<int>(c.xs.size());
    if (n < o.min_rows) continue;
    int step = StrengthStep(c, 0, n, o);
    if (step > 0) {
      SplitAtKinks(c, 0, step, o, out);
      SplitAtKinks(c, step, n, o, out);
    } else {
      SplitAtKinks(c, 0, n, o, out);
    }
  }
  return out;
}

std::vector<EdgeLine> JoinBrokenLines(std::vector<EdgeLine> lines, const JoinOptions& o) {
  // Joins the first joinable pair (upper i, lower j) in the order (i, j),
  // then looks again, until none is left. Lines stay sorted by y0 (a join
  // keeps the upper line's y0), so the lower lines of line i are a run
  // starting at the first y0 >= its y1. A join changes only line i: the
  // pairs before it that can have become joinable are those with i as the
  // lower line; every pair after it is looked at anyway. So the search goes
  // on from there, not from the start, and joins the same pairs in the same
  // order as looking again from the start would.
  std::sort(lines.begin(), lines.end(), [](const EdgeLine& a, const EdgeLine& b) { return a.y0 < b.y0; });
  std::vector<double> angle(lines.size());
  for (size_t k = 0; k < lines.size(); ++k) angle[k] = lines[k].AngleDeg();
  auto joinable = [&](size_t i, size_t j) {
    const EdgeLine& a = lines[i];  // upper
    const EdgeLine& b = lines[j];
    if (a.sign != b.sign) return false;
    const double gap = b.y0 - a.y1;
    if (gap < 0 || gap > o.gap_px) return false;
    if (std::abs(angle[i] - angle[j]) > o.angle_deg) return false;
    if (std::abs(a.X(b.y0) - b.X(b.y0)) > o.distance_px || std::abs(b.X(a.y1) - a.X(a.y1)) > o.distance_px) return false;
    const double ratio = std::max(a.strength, b.strength) / std::max(1e-9, std::min(a.strength, b.strength));
    return ratio <= o.strength_ratio;
  };
  auto join = [&](size_t i, size_t j) {
    EdgeLine& a = lines[i];
    const EdgeLine& b = lines[j];
    const double total = a.n + b.n;
    a.strength = (a.strength * a.n + b.strength * b.n) / total;
    a.n += b.n, a.sy += b.sy, a.syy += b.syy, a.sx += b.sx, a.sxy += b.sxy, a.sxx += b.sxx;
    a.y1 = b.y1;
    a.Refit();
    angle[i] = a.AngleDeg();
    lines.erase(lines.begin() + static_cast<long>(j));
    angle.erase(angle.begin() + static_cast<long>(j));
  };
  // The first lower line of line i in index order, or npos.
  auto first_lower = [&](size_t i) {
    const double y1 = lines[i].y1;
    auto it = std::lower_bound(lines.begin(), lines.end(), y1, [](const EdgeLine& l, double y) { return l.y0 < y; });
    for (size_t j = static_cast<size_t>(it - lines.begin()); j < lines.size() && lines[j].y0 <= y1 + o.gap_px; ++j)
      if (j != i && joinable(i, j)) return j;
    return std::string::npos;
  };
  size_t i = 0;
  while (i < lines.size()) {
    const size_t j = first_lower(i);
    if (j == std::string::npos) {
      ++i;
      continue;
    }
    join(i, j);
    size_t changed = j < i ? i - 1 : i;  // erasing j moved line i up one place
    // The first pair now is one of an earlier line with the changed one
    // below it, if any (a join there changes that earlier line in turn) ...
    for (;;) {
      size_t k = 0;
      while (k < changed && !joinable(k, changed)) ++k;
      if (k == changed) break;
      join(k, changed);
      changed = k;
    }
    i = changed;  // ... else the changed line's own, and those after it
  }
  return lines;
}

}  // namespace mt::mirror
