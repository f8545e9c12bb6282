# Tracking controllers, the forward-simulation tier (DESIGN §4 tier 3) and the one pipeline
# (subject.h). Links physics one way: physics <- controllers. Headers are included as
# "controllers/<file>.h" (the top-level folder DESIGN §1 fixes).
add_library(gaitspace_controllers
  balance_feedback_controller.cc
  controller.cc
  controller_registry.cc
  forward_check.cc
  forward_metrics.cc
  pd_controller.cc
  root_assist_controller.cc
  rollout.cc
  stable_pd_controller.cc
  subject.cc
  whole_body_controller.cc
)
target_link_libraries(gaitspace_controllers PUBLIC gaitspace_physics)
gaitspace_public_headers(gaitspace_controllers controllers ${PROJECT_SOURCE_DIR}
  balance_feedback_controller.h controller.h controller_registry.h forward_check.h
  forward_metrics.h pd_controller.h rollout.h root_assist_controller.h stable_pd_controller.h
  subject.h whole_body_controller.h)
gaitspace_target_defaults(gaitspace_controllers)
