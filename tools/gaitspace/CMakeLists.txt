add_executable(gaitspace
  main.cc
  export.cc
  merge.cc
  plot.cc
  experiment.cc
  blend.cc
  check.cc
  cli_util.cc
  convert.cc
  demo.cc
  fit.cc
  info.cc
  sweep.cc
  synth.cc
)
set_target_properties(gaitspace PROPERTIES OUTPUT_NAME gaitspace)
target_link_libraries(gaitspace PRIVATE gaitspace_experiments gaitspace_controllers gaitspace_physics gaitspace_gait
                      CLI11::CLI11 nlohmann_json::nlohmann_json)
gaitspace_target_defaults(gaitspace)
