#include "app/gui/calib_state.h"

#include <array>
#include <filesystem>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/io/calibration_file.h"

namespace mt::gui {

const char* GroupName(ClickGroup g) {
  switch (g) {
    case ClickGroup::kPoints: return "points";
    case ClickGroup::kReflections: return "reflections";
    case ClickGroup::kCorners: return "display_corners";
  }
  return "";
}

CalibrationSession::CalibrationSession(CalibrationBox box, DisplayGeometry display, std::vector<std::string> cameras,
                                       std::vector<cv::Size> sizes, std::string clicks_path)
    : box_(std::move(box)), display_(display), cameras_(std::move(cameras)), clicks_path_(std::move(clicks_path)) {
  const int n = static_cast<int>(box_.points_in_display.size());
  clicks_.box = box_.name;
  if (!clicks_path_.empty() && std::filesystem::exists(clicks_path_)) clicks_ = ReadClicksFile(clicks_path_, n);
  decided_.resize(cameras_.size());
  for (size_t c = 0; c < cameras_.size(); ++c) {
    CameraClicks& cc = clicks_.cameras[cameras_[c]];
    cc.image_size = sizes[c];
    cc.points.resize(n);
    cc.reflections.resize(n);
    cc.display_corners.resize(4);
    // Targets are clicked in order (points, reflections, corners), so on a
    // resume every empty entry before the last click was marked not visible.
    int last_g = -1, last_i = -1;
    for (int g = 0; g < 3; ++g) {
      const auto& list = List(static_cast<int>(c), static_cast<ClickGroup>(g));
      for (size_t i = 0; i < list.size(); ++i)
        if (list[i]) last_g = g, last_i = static_cast<int>(i);
    }
    for (int g = 0; g < 3; ++g) {
      const auto& list = List(static_cast<int>(c), static_cast<ClickGroup>(g));
      decided_[c][g].assign(list.size(), 0);
      for (size_t i = 0; i < list.size(); ++i)
        decided_[c][g][i] = list[i].has_value() || g < last_g || (g == last_g && static_cast<int>(i) < last_i);
    }
  }
}

std::vector<std::optional<cv::Point2d>>& CalibrationSession::List(int cam, ClickGroup g) {
  CameraClicks& cc = clicks_.cameras.at(cameras_[cam]);
  return g == ClickGroup::kPoints ? cc.points : g == ClickGroup::kReflections ? cc.reflections : cc.display_corners;
}
const std::vector<std::optional<cv::Point2d>>& CalibrationSession::List(int cam, ClickGroup g) const {
  return const_cast<CalibrationSession*>(this)->List(cam, g);
}

cv::Point3d CalibrationSession::PointOf(ClickGroup g, int i) const {
  if (g == ClickGroup::kCorners) {
    const double w = display_.width_mm, h = display_.height_mm;
    const cv::Point3d c[4] = {{0, 0, 0}, {w, 0, 0}, {w, h, 0}, {0, h, 0}};
    return c[i];
  }
  const cv::Point3d p = box_.points_in_display[i];
  return g == ClickGroup::kReflections ? cv::Point3d(p.x, p.y, -p.z) : p;
}

std::string CalibrationSession::LabelOf(ClickGroup g, int i) const {
  if (g == ClickGroup::kCorners) {
    const char* c[4] = {"BL", "BR", "TR", "TL"};
    return std::string("corner ") + c[i];
  }
  std::string l = i < static_cast<int>(box_.labels.size()) ? box_.labels[i] : std::to_string(i);
  return g == ClickGroup::kReflections ? l + " (mirror)" : l;
}

std::optional<cv::Point2d> CalibrationSession::Get(int cam, ClickGroup g, int i) const { return List(cam, g)[i]; }
bool CalibrationSession::Decided(int cam, ClickGroup g, int i) const { return decided_[cam][static_cast<int>(g)][i]; }

std::optional<ClickTarget> CalibrationSession::Next(int cam) const {
  for (int g = 0; g < 3; ++g)
    for (int i = 0; i < GroupSize(static_cast<ClickGroup>(g)); ++i)
      if (!decided_[cam][g][i]) return ClickTarget{static_cast<ClickGroup>(g), i};
  return std::nullopt;
}

int CalibrationSession::ClickCount(int cam) const {
  int n = 0;
  for (int g = 0; g < 3; ++g)
    for (const auto& p : List(cam, static_cast<ClickGroup>(g))) n += p.has_value();
  return n;
}

void CalibrationSession::Apply(const Edit& e, bool forward) {
  List(e.cam, e.t.group)[e.t.index] = forward ? e.after : e.before;
  decided_[e.cam][static_cast<int>(e.t.group)][e.t.index] = forward ? e.decided_after : e.decided_before;
  Save();
}

void CalibrationSession::Set(int cam, ClickTarget t, std::optional<cv::Point2d> px) {
  Edit e{cam, t, List(cam, t.group)[t.index], px, Decided(cam, t.group, t.index), true};
  undo_.push_back(e);
  redo_.clear();
  Apply(e, true);
}

void CalibrationSession::Undo() {
  if (undo_.empty()) return;
  Edit e = undo_.back();
  undo_.pop_back();
  Apply(e, false);
  redo_.push_back(e);
}

void CalibrationSession::Redo() {
  if (redo_.empty()) return;
  Edit e = redo_.back();
  redo_.pop_back();
  Apply(e, true);
  undo_.push_back(e);
}

std::optional<ClickTarget> CalibrationSession::Nearest(int cam, const cv::Point2d& px, double max_px) const {
  std::optional<ClickTarget> best;
  double best_d = max_px;
  for (int g = 0; g < 3; ++g) {
    const auto& list = List(cam, static_cast<ClickGroup>(g));
    for (size_t i = 0; i < list.size(); ++i)
      if (list[i] && cv::norm(*list[i] - px) <= best_d) best_d = cv::norm(*list[i] - px), best = ClickTarget{static_cast<ClickGroup>(g), static_cast<int>(i)};
  }
  return best;
}

std::optional<cv::Point2d> CalibrationSession::Predict(int cam, ClickTarget t) const {
  std::vector<cv::Point3f> obj;
  std::vector<cv::Point2f> img;
  for (int g = 0; g < 3; ++g) {
    const auto& list = List(cam, static_cast<ClickGroup>(g));
    for (size_t i = 0; i < list.size(); ++i)
      if (list[i]) {
        obj.push_back(cv::Point3f(PointOf(static_cast<ClickGroup>(g), static_cast<int>(i))));
        img.push_back(cv::Point2f(*list[i]));
      }
  }
  if (obj.size() < 6) return std::nullopt;
  const cv::Size sz = clicks_.cameras.at(cameras_[cam]).image_size;
  const double f = 0.5 * sz.width / std::tan(31.0 * CV_PI / 180);  // a webcam's ~62 deg field of view
  cv::Matx33d K(f, 0, 0.5 * (sz.width - 1), 0, f, 0.5 * (sz.height - 1), 0, 0, 1);
  cv::Mat rvec, tvec;
  try {
    if (!cv::solvePnP(obj, img, K, cv::noArray(), rvec, tvec, false, cv::SOLVEPNP_ITERATIVE)) return std::nullopt;
  } catch (const cv::Exception&) {
    return std::nullopt;
  }
  std::vector<cv::Point3d> q{PointOf(t.group, t.index)};
  std::vector<cv::Point2d> out;
  cv::projectPoints(q, rvec, tvec, K, cv::noArray(), out);
  const cv::Point2d p = out[0];
  if (p.x < 0 || p.y < 0 || p.x > sz.width - 1 || p.y > sz.height - 1) return std::nullopt;
  return p;
}

const calib::RigCalibrationResult& CalibrationSession::Solve(const std::string& calibration_path,
                                                            const std::vector<calib::BoxPlacement>& placements) {
  result_ = placements.empty() ? calib::CalibrateRig(box_, clicks_, display_, calib::RigCalibrationOptions{})
                               : calib::CalibrateRig(placements, display_, calib::RigCalibrationOptions{});
  if (result_->ok && !calibration_path.empty()) WriteCalibrationFile(calibration_path, result_->calibration);
  return *result_;
}

void CalibrationSession::Save() const {
  if (!clicks_path_.empty()) WriteClicksFile(clicks_path_, clicks_);
}

cv::Point2d RefineClick(const cv::Mat& image, const cv::Point2d& px, ClickGroup group, int r) {
  cv::Mat grey;
  if (image.channels() == 3)
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  else
    grey = image;
  const cv::Rect win = cv::Rect(cvRound(px.x) - r, cvRound(px.y) - r, 2 * r + 1, 2 * r + 1) & cv::Rect(0, 0, grey.cols, grey.rows);
  if (win.area() < 9) return px;
  if (group == ClickGroup::kCorners) {
    std::vector<cv::Point2f> pts{cv::Point2f(px)};
    cv::cornerSubPix(grey, pts, cv::Size(std::min(r, 5), std::min(r, 5)), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS | cv::TermCriteria::COUNT, 30, 0.01));
    const cv::Point2d q(pts[0]);
    return cv::norm(q - px) <= r ? q : px;
  }
  double lo, hi;
  cv::minMaxLoc(grey(win), &lo, &hi);
  if (hi - lo < 20) return px;  // no dot to snap to
  // The dark blob under (or nearest to) the click, not its neighbours.
  const double thr = 0.5 * (lo + hi);
  cv::Mat dark = grey(win) < thr, labels;
  const int n = cv::connectedComponents(dark, labels, 8, CV_32S);
  if (n < 2) return px;
  const cv::Point c(cvRound(px.x) - win.x, cvRound(px.y) - win.y);
  int label = 0;
  double best = 1.5;  // snap only to a dot under (or right beside) the click, never to a neighbour
  for (int y = 0; y < labels.rows; ++y)
    for (int x = 0; x < labels.cols; ++x) {
      const int l = labels.at<int>(y, x);
      const double d = std::hypot(x - c.x, y - c.y);
      if (l && d < best) best = d, label = l;
    }
  if (label == 0) return px;
  double sw = 0, sx = 0, sy = 0;
  for (int y = 0; y < labels.rows; ++y)
    for (int x = 0; x < labels.cols; ++x) {
      if (labels.at<int>(y, x) != label) continue;
      const double w = thr - grey.at<uint8_t>(y + win.y, x + win.x);
      sw += w, sx += w * (x + win.x), sy += w * (y + win.y);
    }
  return sw > 0 ? cv::Point2d(sx / sw, sy / sw) : px;
}

}  // namespace mt::gui
