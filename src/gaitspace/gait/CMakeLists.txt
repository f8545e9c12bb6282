find_package(Ceres 2.1 REQUIRED)

# The runtime (issue 15; ozz-animation's runtime / offline split): read a gait set, blend, sample
# and evaluate crowds, with neither Ceres nor MuJoCo: what an engine that only plays gaits links.
# Its headers only name the fit's plain summaries (gait_fit.h's structs), never its code.
add_library(gaitspace_gait_runtime
  crowd_baseline.cc
  crowd_joints.cc
  crowd_pose.cc
  gait_blend.cc
  gait_model.cc
  gait_sampling.cc
  gait_set.cc
  posture_series.cc
  posture_space.cc
)
target_link_libraries(gaitspace_gait_runtime PUBLIC gaitspace_motion PRIVATE nlohmann_json::nlohmann_json)
gaitspace_target_defaults(gaitspace_gait_runtime)
gaitspace_public_headers(gaitspace_gait_runtime gait_runtime ${PROJECT_SOURCE_DIR}/src
  crowd_joints.h crowd_pose.h gait_blend.h gait_model.h gait_sampling.h gait_set.h posture_series.h
  posture_space.h)

# The offline part: finding the gait in a clip and fitting models (PCA, Fourier fit with Ceres).
add_library(gaitspace_gait
  foot_contact.cc
  fourier_fit.cc
  gait_fit.cc
  pca.cc
  phase_alignment.cc
  gait_cycles.cc
  gait_events.cc
  stride_period.cc
  walk_segment.cc
)
target_link_libraries(gaitspace_gait PUBLIC gaitspace_gait_runtime PRIVATE Ceres::ceres nlohmann_json::nlohmann_json)
gaitspace_target_defaults(gaitspace_gait)
gaitspace_public_headers(gaitspace_gait gait ${PROJECT_SOURCE_DIR}/src
  fourier_fit.h gait_cycles.h gait_events.h gait_fit.h walk_segment.h)
