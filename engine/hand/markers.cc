#include "engine/hand/markers.h"

#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace mt::hand {

MarkerModel CalibrateMarker(const std::string& name, const std::vector<cv::Vec3b>& samples, double stretch,
                            double boost) {
  return {name, CalibrateBoxPlot(samples, stretch, boost), 40};
}

MarkerTracker::MarkerTracker(std::vector<MarkerModel> markers, int min_area_px)
    : markers_(std::move(markers)), min_area_px_(min_area_px) {
  if (markers_.size() > static_cast<size_t>(kMaxMarkers))
    throw std::invalid_argument("markers: at most " + std::to_string(kMaxMarkers) + " colours");
}

std::vector<std::optional<MarkerHit>> MarkerTracker::Find(const cv::Mat& bgr, const cv::Mat& mask) const {
  CV_Assert(bgr.type() == CV_8UC3);
  std::vector<std::optional<MarkerHit>> out;
  cv::Mat grey;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  for (const auto& m : markers_) {
    cv::Mat hit = m.colour.Classify(bgr) & (grey >= m.min_brightness);
    if (!mask.empty()) hit &= mask;
    cv::Mat labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(hit, labels, stats, centroids, 8, CV_32S);
    int best = -1, best_area = min_area_px_ - 1;
    for (int i = 1; i < n; ++i)
      if (stats.at<int>(i, cv::CC_STAT_AREA) > best_area) best_area = stats.at<int>(i, cv::CC_STAT_AREA), best = i;
    if (best < 0) {
      out.emplace_back();
      continue;
    }
    out.push_back(MarkerHit{m.name, {centroids.at<double>(best, 0), centroids.at<double>(best, 1)}, best_area});
  }
  return out;
}

}  // namespace mt::hand
