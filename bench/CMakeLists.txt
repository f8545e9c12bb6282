find_package(benchmark REQUIRED)

# gaitspace_bench(NAME LIBRARY [SHARED_CLIPS]): NAME.cc linked with LIBRARY and Google Benchmark;
# SHARED_CLIPS gives it the shared Bandai clips' folder as GAITSPACE_SHARED_CLIPS_DIR.
function(gaitspace_bench name library)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${library} benchmark::benchmark)
  if("SHARED_CLIPS" IN_LIST ARGN)
    target_compile_definitions(${name} PRIVATE GAITSPACE_SHARED_CLIPS_DIR="${GAITSPACE_SHARED_DATA}/bandai-namco-walk")
  endif()
  gaitspace_target_defaults(${name})
endfunction()

gaitspace_bench(bvh_parse_bench gaitspace_motion SHARED_CLIPS)
gaitspace_bench(fourier_fit_bench gaitspace_gait)
gaitspace_bench(crowd_bench gaitspace_gait SHARED_CLIPS)
gaitspace_bench(nnls_bench gaitspace_physics)
gaitspace_bench(check_bench gaitspace_physics SHARED_CLIPS)
gaitspace_bench(rollout_bench gaitspace_controllers SHARED_CLIPS)
gaitspace_bench(sweep_bench gaitspace_experiments SHARED_CLIPS)
