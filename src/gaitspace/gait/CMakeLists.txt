add_library(gaitspace_gait
  stride_period.cc
)
target_link_libraries(gaitspace_gait PUBLIC gaitspace_motion)
gaitspace_target_defaults(gaitspace_gait)
