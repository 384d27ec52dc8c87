#pragma once
// Marker mode: up to six coloured markers (finger caps, stickers) instead of
// bare skin. Each colour gets its own box-plot range in normalised r,g,
// calibrated from a sample the user holds up (the same method as skin, with
// the HSV saturation boost that separates pale colours), and each frame every
// marker is the largest blob of its colour.

#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "engine/hand/skin_model.h"

namespace mt::hand {

inline constexpr int kMaxMarkers = 6;

struct MarkerModel {
  std::string name;
  BoxPlotSkinModel colour;   // the same box plot in r, g
  double min_brightness = 40;  // darker pixels have no reliable chromaticity
};

struct MarkerHit {
  std::string name;
  cv::Point2d centroid_px;
  int area_px = 0;
};

// Throws std::invalid_argument for more than kMaxMarkers models.
class MarkerTracker {
 public:
  explicit MarkerTracker(std::vector<MarkerModel> markers, int min_area_px = 12);
  // One entry per marker, in model order: nullopt where it is not seen.
  // `mask` (optional, CV_8U) restricts the search, e.g. to the depth-segmented hand.
  std::vector<std::optional<MarkerHit>> Find(const cv::Mat& bgr, const cv::Mat& mask = {}) const;
  const std::vector<MarkerModel>& markers() const { return markers_; }

 private:
  std::vector<MarkerModel> markers_;
  int min_area_px_;
};

MarkerModel CalibrateMarker(const std::string& name, const std::vector<cv::Vec3b>& samples_bgr, double stretch = 1.5,
                            double saturation_boost = 1.5);

}  // namespace mt::hand
