#include "engine/hand/hand_tracker.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace mt::hand {

namespace {
using O = HandOptions;
const HandOptionInfo kTable[] = {
    {"depth_band_mm", "mm", "The hand reaches from its nearest surface to this much farther", &O::depth_band_mm, 20, 500},
    {"min_depth_mm", "mm", "Nearer depth readings are ignored", &O::min_depth_mm, 0, 5000},
    {"max_depth_mm", "mm", "Farther depth readings are ignored", &O::max_depth_mm, 100, 10000},
    {"min_hand_area_frac", "of image", "Nearest blobs smaller than this are speckle, not the hand", &O::min_hand_area_frac, 0.0001, 0.5},
    {"use_skin", "0/1", "Hand = depth AND skin once the skin model is calibrated from the first hand", &O::use_skin, 0, 1},
    {"smooth_sigma_px", "px", "Gaussian smoothing of the hand mask (at 320x240)", &O::smooth_sigma_px, 0, 10},
    {"dp_epsilon_px", "px", "Douglas-Peucker tolerance of the hand's outline (at 320x240)", &O::dp_epsilon_px, 0.25, 20},
    {"tip_angle_deg", "deg", "Widest angle at a fingertip between its neighbours along the outline", &O::tip_angle_deg, 10, 150},
    {"tip_span_palm", "palm radii", "Those neighbours lie this far along the outline", &O::tip_span_palm, 0.1, 3},
    {"tip_min_palm_dist", "palm radii", "A fingertip lies at least this far from the palm centre", &O::tip_min_palm_dist, 0.5, 5},
    {"average_frames", "frames", "Frames in each tip's smoothing fit", &O::average_frames, 1, 30},
    {"max_missed_frames", "frames", "A tip not seen is predicted for at most this many frames", &O::max_missed_frames, 0, 30},
};

// The position a short track implies at `frame`: least-squares line through
// its (frame, px) entries, or their mean when they span a single frame.
cv::Point2d FitAt(const std::deque<std::pair<int, cv::Point2d>>& seen, int frame) {
  const double n = static_cast<double>(seen.size());
  double st = 0, stt = 0;
  cv::Point2d sp(0, 0), stp(0, 0);
  for (const auto& [t, p] : seen) {
    st += t;
    stt += static_cast<double>(t) * t;
    sp += p;
    stp += t * p;
  }
  const double den = n * stt - st * st;
  if (seen.size() < 3 || den < 1e-9) return seen.back().second;
  cv::Point2d slope = (n * stp - st * sp) / den;
  cv::Point2d icpt = (sp - st * slope) / n;
  return icpt + frame * slope;
}

}  // namespace

std::span<const HandOptionInfo> HandOptionTable() { return kTable; }

void HandOptions::Check() const {
  CheckOptionRanges(*this, HandOptionTable());
  if (min_depth_mm >= max_depth_mm) throw std::invalid_argument("min_depth_mm: must be below max_depth_mm");
}

HandTracker::HandTracker(HandOptions options, DepthIntrinsics intrinsics, double depth_units_mm)
    : options_(options), intrinsics_(intrinsics), depth_units_mm_(depth_units_mm) {
  options_.Check();
  if (!(depth_units_mm_ > 0)) throw std::invalid_argument("depth_units_mm: must be positive");
}

void HandTracker::Reset() {
  ResetTracks();
  skin_.reset();
}

void HandTracker::ResetTracks() {
  tracks_ = {};
  frame_ = 0;
  thumb_side_ = 0;
}

const HandResult& HandTracker::Process(const cv::Mat& color, const cv::Mat& depth) {
  CV_Assert(depth.type() == CV_16U);
  const auto t0 = std::chrono::steady_clock::now();
  // The hand is the nearest large surface with three or more fingers; failing
  // that, the one with the most (knees, a shoulder, the table edge can be
  // nearer than the hand).
  HandResult best;
  CandidateSearch search;
  std::array<double, 4> ms{};
  auto lap = [t = std::chrono::steady_clock::now()](double& acc) mutable {
    auto now = std::chrono::steady_clock::now();
    acc += std::chrono::duration<double, std::milli>(now - t).count();
    t = now;
  };
  while (true) {
    auto c = NextCandidate(depth, search);
    lap(ms[0]);
    if (!c) break;
    result_ = HandResult{};
    Segment(color, *c);
    lap(ms[1]);
    FindTips();
    lap(ms[2]);
    if (best.depth_mask.empty() || result_.raw_tips_px.size() > best.raw_tips_px.size()) best = result_;
    if (best.raw_tips_px.size() >= 3) break;
  }
  result_ = std::move(best);
  if (result_.depth_mask.empty()) result_.depth_mask = cv::Mat::zeros(depth.size(), CV_8U);
  if (options_.use_skin > 0.5 && !color.empty() && !skin_ && result_.raw_tips_px.size() >= 3) {
    CV_Assert(color.type() == CV_8UC3 && color.size() == depth.size());
    CalibrateSkin(color, result_.depth_mask);
  }
  NameAndSmooth(depth);
  lap(ms[3]);
  result_.stage_ms = ms;
  result_.skin_calibrated = skin_.has_value();
  result_.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  ++frame_;
  return result_;
}

std::optional<HandTracker::Candidate> HandTracker::NextCandidate(const cv::Mat& depth, CandidateSearch& st) const {
  const double u = depth_units_mm_;
  const int lo = static_cast<int>(std::ceil(options_.min_depth_mm / u));
  const int hi = static_cast<int>(std::floor(options_.max_depth_mm / u));
  const int min_area = std::max(20, static_cast<int>(options_.min_hand_area_frac * depth.total()));
  if (st.free_mask.empty()) {
    cv::inRange(depth, cv::Scalar(lo), cv::Scalar(hi), st.free_mask);
    st.hist.assign(static_cast<size_t>(std::max(1, hi - lo + 1)), 0);
  }
  while (st.pending.empty()) {
    if (st.bands++ >= kMaxCandidates) return std::nullopt;
    // The nearest surface of some size: the depth by which min_hand_area
    // pixels are nearer (a few speckle pixels cannot set it).
    std::fill(st.hist.begin(), st.hist.end(), 0);
    for (int y = 0; y < depth.rows; ++y) {
      const uint16_t* d = depth.ptr<uint16_t>(y);
      const uint8_t* m = st.free_mask.ptr<uint8_t>(y);
      for (int x = 0; x < depth.cols; ++x)
        if (m[x]) ++st.hist[d[x] - lo];
    }
    int acc = 0, near_raw = -1;
    for (int b = 0; b < static_cast<int>(st.hist.size()) && near_raw < 0; ++b)
      if ((acc += st.hist[b]) >= min_area) near_raw = lo + b;
    if (near_raw < 0) return std::nullopt;
    const double near_mm = near_raw * u;
    const int cut = std::min(hi, static_cast<int>((near_mm + options_.depth_band_mm) / u));
    cv::Mat band;
    cv::inRange(depth, cv::Scalar(lo), cv::Scalar(cut), band);
    band &= st.free_mask;
    // Connected components, then area and box per label in one pass of our
    // own: connectedComponentsWithStats measured 0.51 ms at 320x240 on one
    // core against 0.04 ms for the labelling alone plus 0.05 ms for this.
    cv::Mat labels;
    const int n = cv::connectedComponents(band, labels, 8, CV_32S);
    std::vector<int> area(n, 0), x0(n, depth.cols), y0(n, depth.rows), x1(n, -1), y1(n, -1);
    for (int y = 0; y < labels.rows; ++y) {
      const int* l = labels.ptr<int>(y);
      for (int x = 0; x < labels.cols; ++x) {
        const int i = l[x];
        if (!i) continue;
        ++area[i];
        x0[i] = std::min(x0[i], x), x1[i] = std::max(x1[i], x);
        y0[i] = std::min(y0[i], y), y1[i] = std::max(y1[i], y);
      }
    }
    // Every large enough blob of this band is a candidate, largest first;
    // the band is then taken out, so the next band starts farther away.
    std::vector<int> blobs;
    for (int i = 1; i < n; ++i)
      if (area[i] >= min_area) blobs.push_back(i);
    std::sort(blobs.begin(), blobs.end(), [&](int a, int b) { return area[a] > area[b]; });
    for (int i : blobs) {
      Candidate c;
      c.near_mm = near_mm;
      c.mask = labels == i;
      c.box = cv::Rect(cv::Point(x0[i], y0[i]), cv::Point(x1[i] + 1, y1[i] + 1));
      st.pending.push_back(std::move(c));
    }
    st.free_mask.setTo(0, band);
  }
  if (st.taken++ >= kMaxCandidates) return std::nullopt;
  Candidate c = std::move(st.pending.front());
  st.pending.erase(st.pending.begin());
  return c;
}

void HandTracker::Segment(const cv::Mat& color, const Candidate& c) {
  HandResult& r = result_;
  r.near_mm = c.near_mm;
  r.depth_mask = c.mask;
  cv::Mat hand = r.depth_mask;
  if (options_.use_skin > 0.5 && !color.empty() && skin_) {
    CV_Assert(color.type() == CV_8UC3 && color.size() == c.mask.size());
    r.skin_mask = cv::Mat::zeros(c.mask.size(), CV_8U);
    skin_->Classify(color(c.box)).copyTo(r.skin_mask(c.box));
    // Skin fills small holes (shading, specular) before the AND.
    cv::Mat skin_closed;
    cv::morphologyEx(r.skin_mask, skin_closed, cv::MORPH_CLOSE, cv::Mat());
    hand = r.depth_mask & skin_closed;
  }
  // Gaussian smoothing of the mask: a smooth outline for the angle test.
  // Everything from here on works inside the blob's box (plus the blur's reach).
  const double sigma = options_.smooth_sigma_px * c.mask.cols / 320.0;
  const int margin = static_cast<int>(std::ceil(3 * sigma)) + 2;
  r.box = cv::Rect(c.box.x - margin, c.box.y - margin, c.box.width + 2 * margin, c.box.height + 2 * margin) &
          cv::Rect(0, 0, c.mask.cols, c.mask.rows);
  r.hand_mask = cv::Mat::zeros(c.mask.size(), CV_8U);
  if (sigma > 0) {
    cv::Mat blurred;
    cv::GaussianBlur(hand(r.box), blurred, cv::Size(0, 0), sigma);
    cv::Mat roi = r.hand_mask(r.box);
    cv::compare(blurred, 127, roi, cv::CMP_GT);
  } else {
    hand(r.box).copyTo(r.hand_mask(r.box));
  }
}

void HandTracker::CalibrateSkin(const cv::Mat& color, const cv::Mat& hand) {
  // Inside the (eroded) hand is skin, outside the (dilated) hand is the
  // background frame.
  cv::Mat inner, outer;
  cv::erode(hand, inner, cv::Mat(), cv::Point(-1, -1), 2);
  cv::dilate(hand, outer, cv::Mat(), cv::Point(-1, -1), 4);
  std::vector<cv::Vec3b> skin, background;
  for (int y = 0; y < color.rows; ++y)
    for (int x = 0; x < color.cols; ++x) {
      if (inner.at<uint8_t>(y, x))
        skin.push_back(color.at<cv::Vec3b>(y, x));
      else if (!outer.at<uint8_t>(y, x))
        background.push_back(color.at<cv::Vec3b>(y, x));
    }
  if (skin.size() >= 200 && background.size() >= 200) skin_.emplace(skin, background);
}

void HandTracker::FindTips() {
  HandResult& r = result_;
  if (r.hand_mask.empty() || cv::countNonZero(r.hand_mask) == 0) return;
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(r.hand_mask(r.box), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE, r.box.tl());
  if (contours.empty()) return;
  auto largest = std::max_element(contours.begin(), contours.end(), [](const auto& a, const auto& b) {
    return cv::contourArea(a) < cv::contourArea(b);
  });
  r.contour = *largest;
  const double scale = r.hand_mask.cols / 320.0;
  cv::approxPolyDP(r.contour, r.polygon, options_.dp_epsilon_px * scale, true);

  // Palm: the largest inscribed circle (in the box, one pixel of border so
  // the image edge counts as outside).
  const cv::Rect work = cv::Rect(r.box.x - 1, r.box.y - 1, r.box.width + 2, r.box.height + 2) &
                        cv::Rect(0, 0, r.hand_mask.cols, r.hand_mask.rows);
  cv::Mat only(r.hand_mask.size(), CV_8U, cv::Scalar(0)), dist;
  cv::drawContours(only, std::vector<std::vector<cv::Point>>{r.contour}, 0, cv::Scalar(255), cv::FILLED);
  cv::distanceTransform(only(work), dist, cv::DIST_L2, 3);
  double max_d;
  cv::Point max_loc;
  cv::minMaxLoc(dist, nullptr, &max_d, nullptr, &max_loc);
  r.palm_px = cv::Point2d(max_loc + work.tl());
  r.palm_radius_px = max_d;
  if (max_d < 2) return;

  // Angle test along the outline; only where Douglas-Peucker kept a corner.
  const int n = static_cast<int>(r.contour.size());
  const int k = std::max(3, static_cast<int>(std::lround(options_.tip_span_palm * max_d)));
  if (n < 2 * k + 3) return;
  std::vector<char> corner(n, 0);
  {
    // Mark contour indices of the polygon's vertices (approxPolyDP may start
    // the closed polygon anywhere, so look each one up).
    std::vector<int64_t> keys;
    for (const auto& p : r.polygon) keys.push_back((static_cast<int64_t>(p.y) << 32) | static_cast<uint32_t>(p.x));
    std::sort(keys.begin(), keys.end());
    for (int i = 0; i < n; ++i) {
      int64_t key = (static_cast<int64_t>(r.contour[i].y) << 32) | static_cast<uint32_t>(r.contour[i].x);
      corner[i] = std::binary_search(keys.begin(), keys.end(), key);
    }
  }
  const double cos_max = std::cos(options_.tip_angle_deg * CV_PI / 180.0);
  const double min_dist = options_.tip_min_palm_dist * max_d;
  const cv::Point2d palm = *r.palm_px;
  std::vector<char> candidate(n, 0);
  const int border = std::max(2, static_cast<int>(2 * scale));
  for (int i = 0; i < n; ++i) {
    const cv::Point2d p = r.contour[i];
    if (p.x < border || p.y < border || p.x >= only.cols - border || p.y >= only.rows - border) continue;
    if (cv::norm(p - palm) < min_dist) continue;
    const cv::Point2d a = cv::Point2d(r.contour[(i - k + n) % n]) - p;
    const cv::Point2d b = cv::Point2d(r.contour[(i + k) % n]) - p;
    const double c = a.dot(b) / std::max(1e-9, cv::norm(a) * cv::norm(b));
    if (c < cos_max) continue;  // wider than the tip angle
    // Convex (a finger), not a valley between two: the chord's middle is inside.
    cv::Point mid = p + 0.5 * (a + b);
    if (mid.x < 0 || mid.y < 0 || mid.x >= only.cols || mid.y >= only.rows || !only.at<uint8_t>(mid)) continue;
    candidate[i] = 1;
  }
  // Runs of candidates (the outline is closed) -> one tip each: the run's
  // point farthest from the palm, the end of the finger.
  int start = 0;
  while (start < n && candidate[start]) ++start;  // begin outside a run
  if (start == n) return;
  for (int step = 0; step < n;) {
    int i = (start + step) % n;
    if (!candidate[i]) {
      ++step;
      continue;
    }
    int best = i;
    bool has_corner = false;
    double best_d = -1;
    while (step < n && candidate[(start + step) % n]) {
      int j = (start + step) % n;
      has_corner |= corner[j] != 0;
      double d = cv::norm(cv::Point2d(r.contour[j]) - palm);
      if (d > best_d) best_d = d, best = j;
      ++step;
    }
    if (has_corner) r.raw_tips_px.push_back(cv::Point2d(r.contour[best]));
  }
  // Five fingers at most: keep those farthest from the palm.
  if (r.raw_tips_px.size() > 5) {
    std::sort(r.raw_tips_px.begin(), r.raw_tips_px.end(), [&](const cv::Point2d& a, const cv::Point2d& b) {
      return cv::norm(a - palm) > cv::norm(b - palm);
    });
    r.raw_tips_px.resize(5);
  }
}

void HandTracker::NameAndSmooth(const cv::Mat& depth) {
  HandResult& r = result_;
  std::array<std::optional<cv::Point2d>, 5> observed;
  const auto& raw = r.raw_tips_px;
  if (r.palm_px && !raw.empty()) {
    const cv::Point2d palm = *r.palm_px;
    cv::Point2d mean(0, 0);
    for (const auto& p : raw) mean += p;
    mean /= static_cast<double>(raw.size());
    const double axis = std::atan2(mean.y - palm.y, mean.x - palm.x);
    auto angle_of = [&](const cv::Point2d& p) {
      double a = std::atan2(p.y - palm.y, p.x - palm.x) - axis;
      while (a > CV_PI) a -= 2 * CV_PI;
      while (a <= -CV_PI) a += 2 * CV_PI;
      return a * 180.0 / CV_PI;
    };
    std::vector<int> order(raw.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) { return angle_of(raw[a]) < angle_of(raw[b]); });
    if (raw.size() == 5) {
      // The thumb stands apart: it is the end with the wider gap to its neighbour.
      double gap_first = angle_of(raw[order[1]]) - angle_of(raw[order[0]]);
      double gap_last = angle_of(raw[order[4]]) - angle_of(raw[order[3]]);
      if (gap_last > gap_first) std::reverse(order.begin(), order.end());
      for (int f = 0; f < 5; ++f) observed[f] = raw[order[f]];
      thumb_side_ = angle_of(raw[order[0]]) > 0 ? 1 : -1;
    } else {
      // Fewer tips: continue the recent tracks first, nearest first...
      std::vector<char> used(raw.size(), 0);
      std::vector<std::tuple<double, int, int>> pairs;
      const double gate = std::max(6.0, 0.9 * r.palm_radius_px);
      for (int f = 0; f < 5; ++f) {
        const Track& t = tracks_[f];
        if (t.seen.empty() || frame_ - t.last_seen > options_.max_missed_frames + 1) continue;
        cv::Point2d pred = FitAt(t.seen, frame_);
        for (size_t i = 0; i < raw.size(); ++i) {
          double d = cv::norm(raw[i] - pred);
          if (d < gate) pairs.emplace_back(d, f, static_cast<int>(i));
        }
      }
      std::sort(pairs.begin(), pairs.end());
      for (const auto& [d, f, i] : pairs) {
        if (observed[f] || used[i]) continue;
        observed[f] = raw[i];
        used[i] = 1;
      }
      // ... then name the rest by their angle around the palm: in angle order
      // they are an ordered subset of thumb..little (fingers do not cross),
      // the subset whose typical angles fit best.
      std::vector<int> rest;
      for (int i : order)
        if (!used[i]) rest.push_back(i);
      std::vector<int> free_fingers;
      for (int f = 0; f < 5; ++f)
        if (!observed[f]) free_fingers.push_back(f);
      const double side = thumb_side_ != 0 ? thumb_side_ : 1;
      const double expected_deg[5] = {70, 30, 5, -15, -35};
      // Fingers sorted by their expected angle, ascending like `rest`.
      std::sort(free_fingers.begin(), free_fingers.end(),
                [&](int a, int b) { return side * expected_deg[a] < side * expected_deg[b]; });
      const int m = static_cast<int>(rest.size()), nf = static_cast<int>(free_fingers.size());
      if (m > 0 && m <= nf) {
        // Best order-preserving assignment of m tips to nf fingers (small: brute force over masks).
        double best_cost = 1e18;
        std::vector<int> best_pick;
        for (int mask = 0; mask < (1 << nf); ++mask) {
          if (__builtin_popcount(static_cast<unsigned>(mask)) != m) continue;
          std::vector<int> pick;
          for (int f = 0; f < nf; ++f)
            if (mask & (1 << f)) pick.push_back(free_fingers[f]);
          double cost = 0;
          for (int i = 0; i < m; ++i) cost += std::abs(angle_of(raw[rest[i]]) - side * expected_deg[pick[i]]);
          if (cost < best_cost) best_cost = cost, best_pick = pick;
        }
        for (int i = 0; i < m; ++i) observed[best_pick[i]] = raw[rest[i]];
      }
    }
  }
  // Smooth and predict.
  const cv::Point2d centre(intrinsics_.cx, intrinsics_.cy);
  for (int f = 0; f < 5; ++f) {
    Track& t = tracks_[f];
    bool predicted = false;
    if (observed[f]) {
      t.seen.emplace_back(frame_, *observed[f]);
      t.last_seen = frame_;
      while (t.seen.size() > static_cast<size_t>(options_.average_frames)) t.seen.pop_front();
    } else if (t.seen.empty() || frame_ - t.last_seen > options_.max_missed_frames) {
      continue;
    } else {
      predicted = true;
    }
    NamedTip tip;
    tip.finger = f;
    tip.px = FitAt(t.seen, frame_);
    tip.predicted = predicted;
    // Depth: median of the hand's valid readings around the tip.
    std::vector<double> ds;
    const int rad = std::max(2, depth.cols / 128);
    const cv::Point c(cvRound(tip.px.x), cvRound(tip.px.y));
    for (int y = c.y - rad; y <= c.y + rad; ++y)
      for (int x = c.x - rad; x <= c.x + rad; ++x) {
        if (x < 0 || y < 0 || x >= depth.cols || y >= depth.rows) continue;
        if (!r.depth_mask.empty() && !r.depth_mask.at<uint8_t>(y, x)) continue;
        uint16_t d = depth.at<uint16_t>(y, x);
        if (d) ds.push_back(d * depth_units_mm_);
      }
    double z = r.near_mm;
    if (!ds.empty()) {
      std::nth_element(ds.begin(), ds.begin() + static_cast<long>(ds.size() / 2), ds.end());
      z = ds[ds.size() / 2];
    }
    tip.point_mm = {(tip.px.x - centre.x) * z / intrinsics_.fx, (tip.px.y - centre.y) * z / intrinsics_.fy, z};
    r.tips.push_back(tip);
  }
}

}  // namespace mt::hand
