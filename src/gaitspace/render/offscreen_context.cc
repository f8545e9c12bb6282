#include "gaitspace/render/offscreen_context.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/gl.h>

#include <cstdio>

namespace gaitspace::render {

namespace {

Error EglError(const char* step) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "offscreen OpenGL: %s failed (EGL error 0x%04x)", step, eglGetError());
  return Error{buf};
}

}  // namespace

Expected<std::unique_ptr<OffscreenContext>> OffscreenContext::Create() {
  auto get_platform_display =
      reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (!get_platform_display) return Error{"offscreen OpenGL: EGL has no eglGetPlatformDisplayEXT"};
  EGLDisplay display = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (display == EGL_NO_DISPLAY) return EglError("eglGetPlatformDisplayEXT(surfaceless)");
  EGLint major = 0, minor = 0;
  if (!eglInitialize(display, &major, &minor)) return EglError("eglInitialize");
  std::unique_ptr<OffscreenContext> out(new OffscreenContext);
  out->display_ = display;
  if (!eglBindAPI(EGL_OPENGL_API)) return EglError("eglBindAPI(OpenGL)");
  // EGL_SURFACE_TYPE defaults to EGL_WINDOW_BIT, which the surfaceless platform has none of.
  const EGLint config_attribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8,
                                   EGL_BLUE_SIZE, 8, EGL_DEPTH_SIZE, 24, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint num_configs = 0;
  if (!eglChooseConfig(display, config_attribs, &config, 1, &num_configs) || num_configs < 1) {
    return EglError("eglChooseConfig");
  }
  // No profile attributes: a compatibility-profile context, which MuJoCo's renderer needs.
  EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, nullptr);
  if (context == EGL_NO_CONTEXT) return EglError("eglCreateContext");
  out->context_ = context;
  if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) return EglError("eglMakeCurrent");
  return out;
}

OffscreenContext::~OffscreenContext() {
  if (!display_) return;
  eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  if (context_) eglDestroyContext(display_, context_);
  eglTerminate(display_);
}

std::string OffscreenContext::renderer() const {
  const auto* name = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  return name ? name : "unknown";
}

}  // namespace gaitspace::render
