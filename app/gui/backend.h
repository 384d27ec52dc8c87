#pragma once
// Where the GUI draws: a real window (GLFW + GLX) or an offscreen OSMesa
// buffer for snapshots and GUI tests. Both give a GL 3.3 core context and
// load widgets/gl_api.h's table from it.

#include <memory>
#include <string>

#include <imgui.h>
#include <opencv2/core.hpp>

namespace mt::gui {

class Backend {
 public:
  virtual ~Backend() = default;
  // Starts an ImGui frame; false when the user closed the window.
  virtual bool NewFrame() = 0;
  // Renders the ImGui draw data and shows it.
  virtual void EndFrame() = 0;
  virtual ImVec2 Size() const = 0;
};

// Throws std::runtime_error with a clear reason when no window can be opened.
std::unique_ptr<Backend> MakeWindowBackend(int width, int height, const std::string& title);

// Offscreen; input is whatever the caller puts into ImGuiIO before NewFrame().
class OffscreenBackend : public Backend {
 public:
  OffscreenBackend(int width, int height);
  ~OffscreenBackend() override;
  bool NewFrame() override;
  void EndFrame() override;
  ImVec2 Size() const override { return ImVec2(static_cast<float>(width_), static_cast<float>(height_)); }
  // The last rendered frame, 8-bit BGR, top row first.
  cv::Mat ReadPixels() const;
  // Seconds between frames as ImGui sees them (fixed, so output repeats).
  double frame_dt_s = 1.0 / 60;

 private:
  int width_, height_;
  void* ctx_ = nullptr;
  std::vector<unsigned char> buffer_;
};

}  // namespace mt::gui
