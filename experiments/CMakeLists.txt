# The sweep engine (issue 5): samplers, limit search, parallel evaluation of physics::CheckGait,
# results CSV and summary. Links physics one way: physics <- experiments. Headers are included
# as "experiments/<file>.h".
find_package(Threads REQUIRED)

add_library(gaitspace_experiments
  exact_number.cc
  limit_search.cc
  results_csv.cc
  sweep.cc
  sweep_summary.cc
  weight_sampler.cc
)
target_link_libraries(gaitspace_experiments PUBLIC gaitspace_physics Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json)
target_include_directories(gaitspace_experiments PUBLIC ${PROJECT_SOURCE_DIR})
gaitspace_target_defaults(gaitspace_experiments)
