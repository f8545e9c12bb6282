add_executable(gaitspace
  main.cc
  export.cc
  merge.cc
  mpi_ranks.cc
  plot.cc
  report.cc
  experiment.cc
  blend.cc
  check.cc
  cli_util.cc
  convert.cc
  crowd.cc
  demo.cc
  fit.cc
  info.cc
  judge_flags.cc
  sweep.cc
  synth.cc
  render.cc
  view.cc
)
set_target_properties(gaitspace PROPERTIES OUTPUT_NAME gaitspace)
target_link_libraries(gaitspace PRIVATE gaitspace_experiments gaitspace_render gaitspace_controllers gaitspace_physics
                      gaitspace_gait CLI11::CLI11 nlohmann_json::nlohmann_json)
gaitspace_target_defaults(gaitspace)

# mpirun -n N gaitspace sweep ...: one shard per rank, rank 0 merges (OpenMPI from Debian).
if(GAITSPACE_MPI)
  target_link_libraries(gaitspace PRIVATE MPI::MPI_CXX)
  target_compile_definitions(gaitspace PRIVATE GAITSPACE_MPI=1)
endif()
