#include <stdexcept>

#include "app/gui/backend.h"
#include "widgets/gl_api.h"

#include <opencv2/imgproc.hpp>

#include "app/gui/osmesa_context.h"
#include <imgui_impl_opengl3.h>

namespace mt::gui {

OffscreenBackend::OffscreenBackend(int width, int height) : width_(width), height_(height) {
  buffer_.resize(static_cast<size_t>(width) * height * 4);
  ctx_ = osmesa::CreateCurrent(buffer_.data(), width, height);
  if (!ctx_) throw std::runtime_error("OSMesa: cannot create a GL 3.3 core context");
  std::string missing;
  if (!gl::LoadFunctions(osmesa::GetProcAddress, &missing))
    throw std::runtime_error("OSMesa: OpenGL function missing: " + missing);
  ImGui_ImplOpenGL3_Init("#version 330 core");
  ImGuiIO& io = ImGui::GetIO();
  io.DisplaySize = Size();
  io.BackendPlatformName = "mirrortrack_offscreen";
}

OffscreenBackend::~OffscreenBackend() {
  ImGui_ImplOpenGL3_Shutdown();
  osmesa::Destroy(ctx_);
}

bool OffscreenBackend::NewFrame() {
  ImGuiIO& io = ImGui::GetIO();
  io.DisplaySize = Size();
  io.DeltaTime = static_cast<float>(frame_dt_s);
  ImGui_ImplOpenGL3_NewFrame();
  ImGui::NewFrame();
  return true;
}

void OffscreenBackend::EndFrame() {
  ImGui::Render();
  glViewport(0, 0, width_, height_);
  glClearColor(0.08f, 0.08f, 0.1f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  glFinish();
}

cv::Mat OffscreenBackend::ReadPixels() const {
  // OSMesa's buffer is RGBA with the bottom row first
  cv::Mat rgba(height_, width_, CV_8UC4, const_cast<unsigned char*>(buffer_.data()));
  cv::Mat flipped, bgr;
  cv::flip(rgba, flipped, 0);
  cv::cvtColor(flipped, bgr, cv::COLOR_RGBA2BGR);
  return bgr;
}

}  // namespace mt::gui
