#include "engine/sim/sim_source.h"

#include <future>

namespace mt::sim {

SimSource::SimSource(const SimSourceOptions& o) : options_(o) {
  options_.rig.seed = options_.scene.seed = options_.render.seed = o.seed;
  options_.scene.duration_s = o.loop_frames / o.fps;
  rig_ = MakeRig(options_.rig);
  scene_ = std::make_unique<MirrorScene>(options_.scene, rig_.display);
  renderer_ = std::make_unique<MirrorRenderer>(rig_, options_.render);
}

std::vector<std::string> SimSource::CameraNames() const {
  std::vector<std::string> n;
  for (const auto& c : rig_.cameras) n.push_back(c.name);
  return n;
}

FrameSet SimSource::Render(int index) const {
  FrameSet set;
  set.index = index;
  set.time_s = index / options_.fps;
  const SceneState s = scene_->At(set.time_s);
  set.frames.resize(rig_.cameras.size());
  std::vector<std::future<cv::Mat>> jobs;
  for (size_t c = 1; c < rig_.cameras.size(); ++c)
    jobs.push_back(std::async(std::launch::async, [this, c, &s, index] { return renderer_->Render(static_cast<int>(c), s, index); }));
  set.frames[0].image = renderer_->Render(0, s, index);
  for (size_t c = 1; c < rig_.cameras.size(); ++c) set.frames[c].image = jobs[c - 1].get();
  for (auto& f : set.frames) f.time_s = set.time_s;
  return set;
}

std::optional<FrameSet> SimSource::Next() {
  FrameSet s = Render(next_);
  next_ = (next_ + 1) % options_.loop_frames;
  return s;
}

bool SimSource::Seek(int index) {
  if (index < 0 || index >= options_.loop_frames) return false;
  next_ = index;
  return true;
}

}  // namespace mt::sim
