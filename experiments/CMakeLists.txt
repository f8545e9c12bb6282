# The sweep engine (issue 5): samplers, limit search, parallel evaluation of physics::CheckGait,
# results CSV and summary. Links physics one way: physics <- experiments. Headers are included
# as "experiments/<file>.h".
find_package(Threads REQUIRED)
find_package(tomlplusplus REQUIRED)

add_library(gaitspace_experiments
  exact_number.cc
  experiment_config.cc
  experiment_report.cc
  filtered_export.cc
  limit_search.cc
  plot_canvas.cc
  plot_charts.cc
  plot_results.cc
  plausible_region.cc
  presets.cc
  results_csv.cc
  results_merge.cc
  sweep.cc
  sweep_metadata.cc
  sweep_summary.cc
  weight_sampler.cc
  xml_escape.cc
)
target_link_libraries(gaitspace_experiments PUBLIC gaitspace_physics Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus lodepng)
target_include_directories(gaitspace_experiments PUBLIC ${PROJECT_SOURCE_DIR})
gaitspace_target_defaults(gaitspace_experiments)
