// CameraInput: mouse and keyboard of the 3D view, through GLFW callbacks that reach this
// object via the window's user pointer (no globals). Left drag orbits, right drag zooms, the
// wheel zooms; the camera keeps following the walker (lookat is the App's). Keys: space play /
// pause, right arrow step, P toggles the panel, Esc quits. Input that ImGui wants is left to it.
#pragma once

#include <mujoco/mujoco.h>

#include "viewer_state.h"

struct GLFWwindow;

namespace gaitspace::viewer {

class CameraInput {
 public:
  CameraInput(GLFWwindow* window, ViewerState* state, mjvCamera* camera);

  void OnMouseButton(int button, int action);
  void OnCursor(double x, double y);
  void OnScroll(double dy);
  void OnKey(int key, int action);

 private:
  GLFWwindow* window_;
  ViewerState* state_;
  mjvCamera* camera_;
  bool left_ = false, right_ = false;
  double last_x_ = 0, last_y_ = 0;
};

}  // namespace gaitspace::viewer
