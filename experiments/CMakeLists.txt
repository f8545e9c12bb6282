# The sweep engine (issue 5): samplers, limit search, parallel evaluation of the pipeline
# (controllers/subject.h), results CSV and summary, plots and reports. Links controllers one way:
# controllers <- experiments. Headers are included as "experiments/<file>.h" (the
# top-level folder DESIGN §1 fixes, beside the experiment configs).
find_package(Threads REQUIRED)
find_package(tomlplusplus REQUIRED)
# Plots as PNG: stb_easy_font (libstb-dev) draws text, base/png_file.h encodes.
find_path(GAITSPACE_STB_INCLUDE stb/stb_easy_font.h)
if(NOT GAITSPACE_STB_INCLUDE)
  message(FATAL_ERROR "experiments: plots need stb_easy_font: apt-get install libstb-dev")
endif()

add_library(gaitspace_experiments
  experiment_config.cc
  experiment_report.cc
  filtered_export.cc
  html_report.cc
  limit_search.cc
  plot_canvas.cc
  plot_charts.cc
  plot_results.cc
  plausible_region.cc
  point_result.cc
  presets.cc
  results_csv.cc
  results_merge.cc
  sweep.cc
  sweep_metadata.cc
  sweep_shapes.cc
  sweep_summary.cc
  weight_sampler.cc
  weight_shape.cc
  weight_shape_kinds.cc
)
target_link_libraries(gaitspace_experiments PUBLIC gaitspace_controllers gaitspace_physics Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus)
target_include_directories(gaitspace_experiments SYSTEM PRIVATE ${GAITSPACE_STB_INCLUDE})
gaitspace_public_headers(gaitspace_experiments experiments ${PROJECT_SOURCE_DIR}
  limit_search.h point_result.h presets.h results_csv.h sweep.h sweep_metadata.h weight_sampler.h
  weight_shape.h)
gaitspace_target_defaults(gaitspace_experiments)
