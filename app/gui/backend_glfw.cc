#include <stdexcept>

#include "app/gui/backend.h"
#include "widgets/gl_api.h"

#include <GLFW/glfw3.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

namespace mt::gui {
namespace {

class GlfwBackend : public Backend {
 public:
  GlfwBackend(int width, int height, const std::string& title) {
    glfwSetErrorCallback([](int, const char* msg) { last_error_ = msg; });
    if (!glfwInit())
      throw std::runtime_error("cannot open a window: " + last_error_ +
                               " (no display? run under Xvfb, or use `mirrortrack snapshot`)");
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    window_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
    if (!window_) {
      glfwTerminate();
      throw std::runtime_error("cannot create an OpenGL 3.3 window: " + last_error_);
    }
    glfwMakeContextCurrent(window_);
    glfwSwapInterval(1);
    std::string missing;
    if (!gl::LoadFunctions(reinterpret_cast<gl::GetProc>(glfwGetProcAddress), &missing))
      throw std::runtime_error("OpenGL function missing: " + missing);
    ImGui_ImplGlfw_InitForOpenGL(window_, true);
    ImGui_ImplOpenGL3_Init("#version 330 core");
  }
  ~GlfwBackend() override {
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    glfwDestroyWindow(window_);
    glfwTerminate();
  }
  bool NewFrame() override {
    if (glfwWindowShouldClose(window_)) return false;
    glfwPollEvents();
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    return true;
  }
  void EndFrame() override {
    ImGui::Render();
    int w, h;
    glfwGetFramebufferSize(window_, &w, &h);
    glViewport(0, 0, w, h);
    glClearColor(0.08f, 0.08f, 0.1f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    glfwSwapBuffers(window_);
  }
  ImVec2 Size() const override {
    int w, h;
    glfwGetWindowSize(window_, &w, &h);
    return ImVec2(static_cast<float>(w), static_cast<float>(h));
  }

 private:
  GLFWwindow* window_ = nullptr;
  static inline std::string last_error_;
};

}  // namespace

std::unique_ptr<Backend> MakeWindowBackend(int width, int height, const std::string& title) {
  return std::make_unique<GlfwBackend>(width, height, title);
}

}  // namespace mt::gui
