# Rendering (DESIGN §1: only the viewer and the renderer link GL): scenes of the physics check's
# humanoid drawn by MuJoCo's renderer, headless through EGL (Mesa surfaceless), PNG through
# base/png_file.h, video through the ffmpeg program. Links physics <- controllers <- render.
find_library(EGL_LIBRARY NAMES EGL REQUIRED)
find_library(OPENGL_LIBRARY NAMES OpenGL GL REQUIRED)

add_library(gaitspace_render
  crowd_walk.cc
  image_output.cc
  instanced_bones.cc
  offscreen_context.cc
  plausible_blends.cc
  playback.cc
  render_job.cc
  scene_renderer.cc
  tracked_motion.cc
  walk_scene.cc
)
target_link_libraries(gaitspace_render PUBLIC gaitspace_controllers gaitspace_physics
  PRIVATE ${EGL_LIBRARY} ${OPENGL_LIBRARY})
target_include_directories(gaitspace_render PUBLIC ${PROJECT_SOURCE_DIR}/src)
gaitspace_target_defaults(gaitspace_render)
