#pragma once
// Which detection in one camera is which in another: every camera pair's
// detections are triangulated, and the four published cues decide together,
// as one assignment per frame:
//   - display grid cells: two rays can only meet if they pass through a
//     common cell of a grid over the display volume (a cheap first cut);
//   - depth hypotheses outside the display volume (beside the display, under
//     the glass, too high) are rejected;
//   - agreement of all camera pairs: a hypothesis gathers the detections of
//     the other cameras that see it, and its cost falls with each;
//   - trajectory history: hypotheses near a track's predicted position cost
//     less.
// The non-conflicting set of hypotheses (each detection used once) with the
// lowest total cost is found exactly (branch and bound).

#include <functional>
#include <optional>
#include <span>
#include <vector>

#include <opencv2/core.hpp>

#include "engine/core/camera.h"
#include "engine/core/display.h"
#include "engine/core/option_table.h"

namespace mt::stereo {

struct ViewDetection {
  cv::Point2d px;          // where the camera sees the tip
  double yaw_deg = 0;      // image direction knuckle to tip
  double score = 1;
  double width_px = 0;     // the finger's width across the tip as this camera sees it (0: unknown)
};

struct CorrespondenceOptions {
  double cell_mm = 30;            // display grid cell size
  double max_height_mm = 60;      // the display volume: z in [min, max]
  double min_height_mm = -6;
  double display_margin_mm = 25;  // ... and x, y this far beyond the display
  double max_ray_gap_mm = 6;      // two rays that miss each other by more do not meet
  double max_reprojection_px = 4;
  double history_gate_mm = 30;    // a predicted track position within this pulls a hypothesis
  double occlusion_px = 40;       // a camera silent about a point this near one of its tips may just not see it
  double occluder_ahead_px = 0;   // ... unless the point lies further than this beyond that tip, the way it points
  double own_tip_px = 8;          // ... which does not apply to a tip this near: it may be the point's own, seen off
  double silent_penalty = 0.9;    // cost of a camera that should see the point and has no tip near it
  double no_finger_penalty = 1.5; // cost of a camera that should see the point and shows no finger colour there (0: off)
  double evidence_change_grey = 6; // ... a finger's colour counts fully only where the image differs this much from that camera's background, else three quarters (0: colour alone)
  double max_width_mm = 28;       // a hypothesis every view of which sees a finger wider than this, at the point's distance, is a hand's broad end (0: off)
  // Throws std::invalid_argument naming the first field out of its range.
  void Check() const;
};

// Every threshold of correspondence with its unit, meaning and range: the
// settings file's "correspondence" section and the GUI's sliders.
using CorrespondenceOptionInfo = OptionInfo<CorrespondenceOptions>;
std::span<const CorrespondenceOptionInfo> CorrespondenceOptionTable();

struct Fingertip3d {
  cv::Point3d point_in_display;   // mm
  std::vector<int> detection;     // per camera: index of its detection, or -1
  int views = 0;
  double rms_px = 0;
  double cost = 0;
  // The finger's direction from the cameras' image directions (unit, display
  // frame, knuckle to tip), when two or more views give one.
  std::optional<cv::Vec3d> direction;
};

// The pixels' word where a camera's detector said nothing: how surely camera
// `camera` shows a finger at (around) a pixel, from 0 (no finger's colour:
// background) to 1 (a finger's colour, and not the scene behind). A camera
// that should see a hypothesis but shows no finger where its last 8 mm would
// be speaks against it (no_finger_penalty times 1 - the best of those
// pixels) more than one whose detector just missed a finger it does show.
using FingerEvidence = std::function<double(int camera, const cv::Point2d& px)>;

// cameras[c] sees detections[c]. predicted: where current tracks expect a tip.
// evidence: empty when there are no images (detections from elsewhere).
std::vector<Fingertip3d> Correspond(const std::vector<const CameraModel*>& cameras,
                                    const std::vector<std::vector<ViewDetection>>& detections,
                                    const DisplayGeometry& display, const std::vector<cv::Point3d>& predicted,
                                    const CorrespondenceOptions& options, const FingerEvidence& evidence = {});

}  // namespace mt::stereo
