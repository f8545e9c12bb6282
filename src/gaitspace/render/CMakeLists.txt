# Rendering (DESIGN §1: only the viewer and the renderer link GL): scenes of the physics check's
# humanoid drawn by MuJoCo's renderer, headless through EGL (Mesa surfaceless), PNG through
# lodepng, video through the ffmpeg program. Links physics <- controllers <- render.
find_library(EGL_LIBRARY NAMES EGL REQUIRED)
find_library(OPENGL_LIBRARY NAMES OpenGL GL REQUIRED)
find_library(LODEPNG_LIBRARY NAMES lodepng REQUIRED)
find_path(LODEPNG_INCLUDE_DIR lodepng.h REQUIRED)

add_library(gaitspace_render
  image_output.cc
  offscreen_context.cc
  playback.cc
  render_job.cc
  scene_renderer.cc
  support_polygon.cc
  tracked_motion.cc
  walk_scene.cc
  zero_moment_point.cc
)
target_link_libraries(gaitspace_render PUBLIC gaitspace_controllers gaitspace_physics
  PRIVATE ${EGL_LIBRARY} ${OPENGL_LIBRARY} ${LODEPNG_LIBRARY})
target_include_directories(gaitspace_render PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_include_directories(gaitspace_render SYSTEM PRIVATE ${LODEPNG_INCLUDE_DIR})
gaitspace_target_defaults(gaitspace_render)
