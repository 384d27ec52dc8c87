#pragma once
// Clicks file (shared/spec "Clicks file"): where each box point, its mirror
// image in the glass and the display corners were clicked in each camera.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace mt {

// Tsai's camera constants from a data sheet (spec "sensor").
struct SensorConstants {
  double dx_mm = 1, dy_mm = 1;  // sensor element pitch
  double ncx = 0, nfx = 0;      // sensor elements / frame-buffer pixels per row
  double cx_px = 0, cy_px = 0;  // nominal image centre
  bool operator==(const SensorConstants&) const = default;
};

using MaybePoint = std::optional<cv::Point2d>;

struct CameraClicks {
  cv::Size image_size{0, 0};
  std::vector<MaybePoint> points;            // one per box point; nullopt = not visible
  std::vector<MaybePoint> reflections;       // empty, or one per box point
  std::vector<MaybePoint> display_corners;   // empty, or 4: BL, BR, TR, TL
  std::optional<SensorConstants> sensor;

  int CountPoints() const;
};

struct Clicks {
  std::string box;                              // box name
  std::map<std::string, CameraClicks> cameras;  // by camera name
};

// Throws InputError naming the file and field, e.g.
//   clicks.json: cameras.cam1.points[3]: expected [u, v] or null
// num_box_points > 0 also checks every list has that many entries.
Clicks ReadClicksFile(const std::string& path, int num_box_points = 0);
Clicks ParseClicksJson(const std::string& text, const std::string& file_name, int num_box_points = 0);
std::string ClicksToJson(const Clicks& clicks);
void WriteClicksFile(const std::string& path, const Clicks& clicks);

}  // namespace mt
