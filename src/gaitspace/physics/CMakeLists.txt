# MuJoCo 2.2.2 from Debian ships no CMake package: find the library and headers directly.
find_library(MUJOCO_LIBRARY NAMES mujoco REQUIRED)
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
find_package(tomlplusplus REQUIRED)

add_library(gaitspace_physics
  body_topology.cc
  check.cc
  contact_cleanup.cc
  foot_fit.cc
  humanoid.cc
  humanoid_mjcf.cc
  inverse_dynamics.cc
  judged_motion.cc
  kinematic_metrics.cc
  metrics.cc
  nnls.cc
  reference.cc
  segment_table.cc
  support_polygon.cc
  verdict.cc
  zero_moment_point.cc
)
target_link_libraries(gaitspace_physics PUBLIC gaitspace_gait gaitspace_motion ${MUJOCO_LIBRARY}
  PRIVATE tomlplusplus::tomlplusplus)
target_include_directories(gaitspace_physics SYSTEM PUBLIC ${MUJOCO_INCLUDE_DIR})
target_compile_definitions(gaitspace_physics PRIVATE GAITSPACE_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
gaitspace_target_defaults(gaitspace_physics)
gaitspace_public_headers(gaitspace_physics physics ${PROJECT_SOURCE_DIR}/src
  body_topology.h check.h contact_cleanup.h foot_fit.h humanoid.h inverse_dynamics.h
  judged_motion.h kinematic_metrics.h metrics.h nnls.h reference.h segment_table.h verdict.h)
