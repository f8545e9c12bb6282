add_library(gaitspace_motion
  body_measures.cc
  bvh_reader.cc
  bvh_writer.cc
  conventions.cc
  euler.cc
  forward_kinematics.cc
  motion.cc
  skeleton.cc
  walker_skeleton.cc
  procedural_walker.cc
  root_motion.cc
)
target_include_directories(gaitspace_motion PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(gaitspace_motion PUBLIC gaitspace_base Eigen3::Eigen)
gaitspace_target_defaults(gaitspace_motion)
