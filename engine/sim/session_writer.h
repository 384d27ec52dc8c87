#pragma once
// Writes simulated sessions per the spec, with ground truth: a mirror
// session (frames of every camera, calibration.yaml with the true models,
// groundtruth.csv and groundtruth_cameras.csv, and box48.json + clicks.json:
// the shipped box clicked in every camera) or a depth session.

#include <cstdint>
#include <functional>
#include <string>

#include "engine/sim/depth_hand.h"
#include "engine/sim/renderer.h"
#include "engine/sim/rig.h"
#include "engine/sim/scene.h"

namespace mt::sim {

struct MirrorSessionOptions {
  RigOptions rig;
  SceneOptions scene;
  RenderOptions render;
  int frames = 90;
  double fps = 30;
  // One seed for everything: overrides the seeds of rig, scene and render.
  uint64_t seed = 1;
  void Check() const;
};

struct DepthSessionOptions {
  DepthHandOptions hand;
  int frames = 90;
  double fps = 30;
  uint64_t seed = 1;
  void Check() const;
};

// progress(done, total) is called after each frame.
using Progress = std::function<void(int, int)>;

struct SimSessionSummary {
  std::string dir;
  int frames = 0;
  int cameras = 0;
  int tips = 0;          // ground-truth fingertip rows
  int visible_views = 0; // (tip, camera) pairs not hidden
  double render_fps = 0; // frame sets rendered per second (excluding PNG encoding)
  double seconds = 0;    // wall time
};

SimSessionSummary WriteMirrorSession(const std::string& dir, const MirrorSessionOptions& options,
                                     const Progress& progress = {});
SimSessionSummary WriteDepthSession(const std::string& dir, const DepthSessionOptions& options,
                                    const Progress& progress = {});

}  // namespace mt::sim
