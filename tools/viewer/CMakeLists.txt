# The interactive viewer (DESIGN §1: tools/viewer/, the only program linking GLFW): GLFW window,
# MuJoCo rendering (gaitspace_render), Dear ImGui from Debian's libimgui-dev (a static library
# with its backends; imgui_impl_glfw + imgui_impl_opengl2 are used). `gaitspace view` runs it.
find_package(glfw3 3.3 REQUIRED)
find_library(IMGUI_LIBRARY NAMES libimgui.a imgui REQUIRED)
find_path(IMGUI_INCLUDE_DIR imgui.h PATH_SUFFIXES imgui REQUIRED)
# Debian builds imgui against its packaged stb (imgui.pc: Requires: stb).
find_library(STB_LIBRARY NAMES stb REQUIRED)
find_library(VIEWER_GL_LIBRARY NAMES GL REQUIRED)
find_package(Threads REQUIRED)

add_executable(gaitspace-viewer
  main.cc
  app.cc
  camera_input.cc
  panel.cc
  simulation.cc
  verdict_worker.cc
  window.cc
)
target_include_directories(gaitspace-viewer SYSTEM PRIVATE ${IMGUI_INCLUDE_DIR})
target_link_libraries(gaitspace-viewer PRIVATE gaitspace_render ${IMGUI_LIBRARY} ${STB_LIBRARY} glfw ${VIEWER_GL_LIBRARY}
  Threads::Threads CLI11::CLI11)
gaitspace_target_defaults(gaitspace-viewer)
