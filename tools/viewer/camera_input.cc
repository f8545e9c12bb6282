#include "camera_input.h"

#include <algorithm>

#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <imgui.h>

namespace gaitspace::viewer {

namespace {

CameraInput* Self(GLFWwindow* w) { return static_cast<CameraInput*>(glfwGetWindowUserPointer(w)); }

}  // namespace

CameraInput::CameraInput(GLFWwindow* window, ViewerState* state, mjvCamera* camera)
    : window_(window), state_(state), camera_(camera) {
  glfwSetWindowUserPointer(window, this);
  // These replace the callbacks ImGui installed (Window::Open), so each hands the event to
  // ImGui first; ImGui reads the cursor position itself (1.86 polls it).
  glfwSetMouseButtonCallback(window, [](GLFWwindow* w, int b, int a, int mods) {
    ImGui_ImplGlfw_MouseButtonCallback(w, b, a, mods);
    Self(w)->OnMouseButton(b, a);
  });
  glfwSetCursorPosCallback(window, [](GLFWwindow* w, double x, double y) { Self(w)->OnCursor(x, y); });
  glfwSetScrollCallback(window, [](GLFWwindow* w, double dx, double dy) {
    ImGui_ImplGlfw_ScrollCallback(w, dx, dy);
    Self(w)->OnScroll(dy);
  });
  glfwSetKeyCallback(window, [](GLFWwindow* w, int k, int scancode, int a, int mods) {
    ImGui_ImplGlfw_KeyCallback(w, k, scancode, a, mods);
    Self(w)->OnKey(k, a);
  });
}

void CameraInput::OnMouseButton(int button, int action) {
  const bool down = action == GLFW_PRESS && !ImGui::GetIO().WantCaptureMouse;
  if (button == GLFW_MOUSE_BUTTON_LEFT) left_ = down;
  if (button == GLFW_MOUSE_BUTTON_RIGHT) right_ = down;
  glfwGetCursorPos(window_, &last_x_, &last_y_);
}

void CameraInput::OnCursor(double x, double y) {
  const double dx = x - last_x_, dy = y - last_y_;
  last_x_ = x;
  last_y_ = y;
  if (left_) {
    camera_->azimuth -= 0.3 * dx;
    camera_->elevation = std::clamp(camera_->elevation - 0.3 * dy, -89.0, 89.0);
  } else if (right_) {
    camera_->distance = std::clamp(camera_->distance * (1.0 + 0.005 * dy), 0.5, 30.0);
  }
}

void CameraInput::OnScroll(double dy) {
  if (ImGui::GetIO().WantCaptureMouse) return;
  camera_->distance = std::clamp(camera_->distance * (1.0 - 0.1 * dy), 0.5, 30.0);
}

void CameraInput::OnKey(int key, int action) {
  if (action != GLFW_PRESS || ImGui::GetIO().WantCaptureKeyboard) return;
  switch (key) {
    case GLFW_KEY_SPACE: state_->playing = !state_->playing; break;
    case GLFW_KEY_RIGHT:
      state_->playing = false;
      state_->step_once = true;
      break;
    case GLFW_KEY_P: state_->show_panel = !state_->show_panel; break;
    case GLFW_KEY_ESCAPE: glfwSetWindowShouldClose(window_, GLFW_TRUE); break;
    default: break;
  }
}

}  // namespace gaitspace::viewer
