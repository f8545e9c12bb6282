// Window: the GLFW window with its OpenGL context and the Dear ImGui context bound to it
// (Debian's libimgui-dev backends imgui_impl_glfw and imgui_impl_opengl2: the legacy GL
// backend, because MuJoCo's renderer needs a compatibility-profile context anyway).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "gaitspace/base/expected.h"

struct GLFWwindow;

namespace gaitspace::viewer {

class Window {
 public:
  // Opens a width x height window titled `title`; the context is current afterwards. Errors:
  // no display (GLFW cannot initialise) or no OpenGL context.
  static Expected<std::unique_ptr<Window>> Open(int width, int height, const std::string& title);
  ~Window();
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;

  GLFWwindow* handle() { return window_; }
  bool ShouldClose() const;
  void RequestClose();
  // Framebuffer size in pixels.
  void FramebufferSize(int* width, int* height) const;
  // Polls events and starts an ImGui frame.
  void BeginFrame();
  // Draws the ImGui frame over what was rendered and, before swapping, optionally reads the
  // whole framebuffer (RGB, rows bottom-up) into *pixels.
  void EndFrame(std::vector<unsigned char>* pixels = nullptr);

 private:
  Window() = default;
  GLFWwindow* window_ = nullptr;
  bool imgui_glfw_ = false, imgui_gl_ = false;
};

}  // namespace gaitspace::viewer
