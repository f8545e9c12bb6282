// OffscreenContext: an OpenGL context with no display, window or X server, for headless
// rendering (DESIGN §1: only the viewer and the renderer link GL).
//
// EGL on Mesa's surfaceless platform (EGL_MESA_platform_surfaceless): a desktop OpenGL
// (compatibility profile) context made current without a surface. MuJoCo's renderer then draws
// into its own offscreen framebuffer (mjr_setBuffer(mjFB_OFFSCREEN)); it needs the
// compatibility profile (fixed-function calls), which Mesa's llvmpipe provides.
#pragma once

#include <memory>
#include <string>

#include "gaitspace/base/expected.h"

namespace gaitspace::render {

class OffscreenContext {
 public:
  // Creates the context and makes it current on the calling thread. Errors name the EGL step.
  static Expected<std::unique_ptr<OffscreenContext>> Create();
  ~OffscreenContext();
  OffscreenContext(const OffscreenContext&) = delete;
  OffscreenContext& operator=(const OffscreenContext&) = delete;

  // GL_RENDERER of the context (e.g. "llvmpipe (LLVM 15.0.6, 256 bits)").
  std::string renderer() const;

 private:
  OffscreenContext() = default;
  void* display_ = nullptr;  // EGLDisplay
  void* context_ = nullptr;  // EGLContext
};

}  // namespace gaitspace::render
