find_package(Ceres 2.1 REQUIRED)

add_library(gaitspace_gait
  crowd_pose.cc
  foot_contact.cc
  fourier_fit.cc
  gait_blend.cc
  gait_fit.cc
  gait_model.cc
  gait_sampling.cc
  gait_set.cc
  pca.cc
  phase_alignment.cc
  posture_series.cc
  posture_space.cc
  gait_cycles.cc
  gait_events.cc
  stride_period.cc
  walk_segment.cc
)
target_link_libraries(gaitspace_gait PUBLIC gaitspace_motion PRIVATE Ceres::ceres nlohmann_json::nlohmann_json)
gaitspace_target_defaults(gaitspace_gait)
