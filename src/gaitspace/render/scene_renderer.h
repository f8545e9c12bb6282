// SceneRenderer: MuJoCo's OpenGL renderer (mjrContext) drawing a WalkScene into the current
// context's window framebuffer (viewer) or MuJoCo's offscreen framebuffer (headless), plus text
// overlays and reading the pixels back.
//
// Needs a current OpenGL context (GLFW window or OffscreenContext) for its whole life. The
// offscreen framebuffer has the size of the model's vis.global.offwidth x offheight
// (MakeDisplayModel sets it).
#pragma once

#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "gaitspace/render/walk_scene.h"

namespace gaitspace::render {

class SceneRenderer {
 public:
  // offscreen: draw into MuJoCo's offscreen framebuffer, else into the window's.
  SceneRenderer(const mjModel* m, bool offscreen);
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  // Size of the offscreen buffer MuJoCo made (0 x 0 when it could not).
  int offscreen_width() const { return context_.offWidth; }
  int offscreen_height() const { return context_.offHeight; }

  void Render(const mjrRect& viewport, WalkScene& scene);
  // Text in the top-left (left column: labels, right column: values; lines split by '\n').
  void Text(const mjrRect& viewport, const std::string& left, const std::string& right);
  // RGB rows bottom-up (OpenGL order), (3 x width x height) bytes.
  void ReadPixels(const mjrRect& viewport, std::vector<unsigned char>* rgb);

 private:
  mjrContext context_;
  bool offscreen_;
};

}  // namespace gaitspace::render
