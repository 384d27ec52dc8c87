#pragma once
// The built-in simulated rig as a live-like camera source: renders each
// frame set on demand (cameras in parallel), looping over its motion script.

#include <memory>

#include "engine/io/source.h"
#include "engine/sim/renderer.h"
#include "engine/sim/rig.h"
#include "engine/sim/scene.h"

namespace mt::sim {

struct SimSourceOptions {
  RigOptions rig;
  SceneOptions scene;
  RenderOptions render;
  int loop_frames = 600;  // the script repeats after this many frames
  double fps = 30;
  uint64_t seed = 1;
};

class SimSource : public FrameSource {
 public:
  explicit SimSource(const SimSourceOptions& options);
  std::vector<std::string> CameraNames() const override;
  int FrameCount() const override { return options_.loop_frames; }
  std::optional<FrameSet> Next() override;
  bool Seek(int index) override;
  double Fps() const override { return options_.fps; }

  FrameSet Render(int index) const;
  SceneState StateAt(int index) const { return scene_->At(index / options_.fps); }
  const Rig& rig() const { return rig_; }
  const MirrorRenderer& renderer() const { return *renderer_; }

 private:
  SimSourceOptions options_;
  Rig rig_;
  std::unique_ptr<MirrorScene> scene_;
  std::unique_ptr<MirrorRenderer> renderer_;
  int next_ = 0;
};

}  // namespace mt::sim
