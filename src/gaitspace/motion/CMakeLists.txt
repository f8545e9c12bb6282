add_library(gaitspace_motion
  body_measures.cc
  bvh_reader.cc
  bvh_writer.cc
  conventions.cc
  euler.cc
  forward_kinematics.cc
  gltf_writer.cc
  motion.cc
  skeleton.cc
  walker_skeleton.cc
  procedural_walker.cc
  root_motion.cc
)
gaitspace_public_headers(gaitspace_motion motion ${PROJECT_SOURCE_DIR}/src
  bvh_document.h bvh_reader.h bvh_writer.h clip.h conventions.h forward_kinematics.h gltf_writer.h motion.h
  procedural_walker.h skeleton.h walker_skeleton.h)
target_link_libraries(gaitspace_motion PUBLIC gaitspace_base Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)
gaitspace_target_defaults(gaitspace_motion)
