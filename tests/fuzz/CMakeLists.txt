# libFuzzer targets, one per parser of user files (issue 16). Run them with
# tests/fuzz/run_fuzzers.sh, which seeds each from corpus/<name>/ and real files.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "GAITSPACE_BUILD_FUZZ needs clang (the 'asan' and 'fuzz' presets use it)")
endif()

function(gaitspace_add_fuzzer name library)
  add_executable(${name} ${name}.cc)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${name} PRIVATE ${library})
  gaitspace_target_defaults(${name})
endfunction()

gaitspace_add_fuzzer(bvh_parser_fuzz gaitspace_motion)
gaitspace_add_fuzzer(gait_set_json_fuzz gaitspace_gait)
gaitspace_add_fuzzer(config_toml_fuzz gaitspace_experiments)
gaitspace_add_fuzzer(results_csv_fuzz gaitspace_experiments)
gaitspace_add_fuzzer(text_fields_fuzz gaitspace_experiments)

# Coverage feedback inside the parsers only (and the JSON / TOML headers they instantiate): the
# rest of each library keeps its plain sanitizer build, so that the sanitized test suite, which
# links the same libraries, is not slowed by a coverage callback at every comparison.
set(parsers
  src/gaitspace/motion/bvh_reader.cc gaitspace_motion
  src/gaitspace/motion/bvh_writer.cc gaitspace_motion
  src/gaitspace/gait/gait_set.cc gaitspace_gait_runtime
  src/gaitspace/gait/gait_blend.cc gaitspace_gait_runtime
  src/gaitspace/physics/verdict.cc gaitspace_physics
  src/gaitspace/base/exact_number.cc gaitspace_base
  experiments/experiment_config.cc gaitspace_experiments
  experiments/presets.cc gaitspace_experiments
  experiments/results_csv.cc gaitspace_experiments
  experiments/sweep_metadata.cc gaitspace_experiments)
while(parsers)
  list(POP_FRONT parsers file library)
  set_source_files_properties(${PROJECT_SOURCE_DIR}/${file} TARGET_DIRECTORY ${library}
    PROPERTIES COMPILE_OPTIONS "-fsanitize=fuzzer-no-link")
endwhile()
