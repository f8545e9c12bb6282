find_package(benchmark REQUIRED)

add_executable(bvh_parse_bench bvh_parse_bench.cc)
target_link_libraries(bvh_parse_bench PRIVATE gaitspace_motion benchmark::benchmark)
target_compile_definitions(bvh_parse_bench PRIVATE
  GAITSPACE_SHARED_CLIPS_DIR="${GAITSPACE_SHARED_DATA}/bandai-namco-walk")
gaitspace_target_defaults(bvh_parse_bench)

add_executable(fourier_fit_bench fourier_fit_bench.cc)
target_link_libraries(fourier_fit_bench PRIVATE gaitspace_gait benchmark::benchmark)
gaitspace_target_defaults(fourier_fit_bench)

add_executable(crowd_bench crowd_bench.cc)
target_link_libraries(crowd_bench PRIVATE gaitspace_gait benchmark::benchmark)
target_compile_definitions(crowd_bench PRIVATE
  GAITSPACE_SHARED_CLIPS_DIR="${GAITSPACE_SHARED_DATA}/bandai-namco-walk")
gaitspace_target_defaults(crowd_bench)

add_executable(nnls_bench nnls_bench.cc)
target_link_libraries(nnls_bench PRIVATE gaitspace_physics benchmark::benchmark)
gaitspace_target_defaults(nnls_bench)

add_executable(check_bench check_bench.cc)
target_link_libraries(check_bench PRIVATE gaitspace_physics benchmark::benchmark)
target_compile_definitions(check_bench PRIVATE
  GAITSPACE_SHARED_CLIPS_DIR="${GAITSPACE_SHARED_DATA}/bandai-namco-walk")
gaitspace_target_defaults(check_bench)

add_executable(rollout_bench rollout_bench.cc)
target_link_libraries(rollout_bench PRIVATE gaitspace_controllers benchmark::benchmark)
target_compile_definitions(rollout_bench PRIVATE
  GAITSPACE_SHARED_CLIPS_DIR="${GAITSPACE_SHARED_DATA}/bandai-namco-walk")
gaitspace_target_defaults(rollout_bench)

add_executable(sweep_bench sweep_bench.cc)
target_link_libraries(sweep_bench PRIVATE gaitspace_experiments benchmark::benchmark)
target_compile_definitions(sweep_bench PRIVATE
  GAITSPACE_SHARED_CLIPS_DIR="${GAITSPACE_SHARED_DATA}/bandai-namco-walk")
gaitspace_target_defaults(sweep_bench)
