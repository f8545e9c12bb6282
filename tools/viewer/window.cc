#include "window.h"

#define GL_GLEXT_PROTOTYPES
#include <GLFW/glfw3.h>
#include <GL/glext.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl2.h>
#include <imgui.h>

namespace gaitspace::viewer {

namespace {

// MuJoCo's renderer leaves fixed-function state that ImGui's GL2 backend does not set itself:
// vertex buffers bound (the backend draws from client memory), the shadow-map texture unit
// active, texture coordinate generation on (planes), its texture environment. Without this
// reset the panel is not drawn at all.
void ResetMuJoCoState() {
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, 0);
  glDisableClientState(GL_NORMAL_ARRAY);
  for (GLenum unit : {GL_TEXTURE1, GL_TEXTURE0}) {
    glActiveTexture(unit);
    glDisable(GL_TEXTURE_GEN_S);
    glDisable(GL_TEXTURE_GEN_T);
    glDisable(GL_TEXTURE_GEN_R);
    glDisable(GL_TEXTURE_GEN_Q);
    glDisable(GL_TEXTURE_2D);
    glDisable(GL_TEXTURE_CUBE_MAP);
    glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);
  }
  glClientActiveTexture(GL_TEXTURE0);
  glUseProgram(0);
}

}  // namespace

Expected<std::unique_ptr<Window>> Window::Open(int width, int height, const std::string& title) {
  if (!glfwInit()) return Error{"view: cannot open a window (no display? run under xvfb-run)"};
  glfwWindowHint(GLFW_SAMPLES, 4);
  glfwWindowHint(GLFW_VISIBLE, GLFW_TRUE);
  std::unique_ptr<Window> w(new Window);
  w->window_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  if (!w->window_) return Error{"view: cannot create an OpenGL window"};
  glfwMakeContextCurrent(w->window_);
  glfwSwapInterval(1);
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini in the working directory
  ImGui::StyleColorsDark();
  // Installs ImGui's callbacks, chaining to any the App installed before.
  w->imgui_glfw_ = ImGui_ImplGlfw_InitForOpenGL(w->window_, true);
  w->imgui_gl_ = ImGui_ImplOpenGL2_Init();
  if (!w->imgui_glfw_ || !w->imgui_gl_) return Error{"view: cannot start Dear ImGui"};
  return w;
}

Window::~Window() {
  if (imgui_gl_) ImGui_ImplOpenGL2_Shutdown();
  if (imgui_glfw_) ImGui_ImplGlfw_Shutdown();
  if (ImGui::GetCurrentContext()) ImGui::DestroyContext();
  if (window_) glfwDestroyWindow(window_);
  glfwTerminate();
}

bool Window::ShouldClose() const { return glfwWindowShouldClose(window_); }
void Window::RequestClose() { glfwSetWindowShouldClose(window_, GLFW_TRUE); }
void Window::FramebufferSize(int* width, int* height) const { glfwGetFramebufferSize(window_, width, height); }

void Window::BeginFrame() {
  glfwPollEvents();
  ImGui_ImplOpenGL2_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
}

void Window::EndFrame(std::vector<unsigned char>* pixels) {
  ImGui::Render();
  ResetMuJoCoState();
  ImGui_ImplOpenGL2_RenderDrawData(ImGui::GetDrawData());
  if (pixels) {
    int w = 0, h = 0;
    FramebufferSize(&w, &h);
    pixels->resize(static_cast<size_t>(3) * static_cast<size_t>(w) * static_cast<size_t>(h));
    glReadBuffer(GL_BACK);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, pixels->data());
  }
  glfwSwapBuffers(window_);
}

}  // namespace gaitspace::viewer

