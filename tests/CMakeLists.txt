find_package(GTest REQUIRED)
include(GoogleTest)

set(GAITSPACE_SHARED_CLIPS "${GAITSPACE_SHARED_DATA}/bandai-namco-walk")

add_library(gaitspace_test_support STATIC support/random_skeleton.cc support/rerig.cc support/edits.cc support/test_paths.cc support/walks.cc)
target_link_libraries(gaitspace_test_support PUBLIC gaitspace_motion GTest::gtest)
target_include_directories(gaitspace_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(gaitspace_test_support PRIVATE
  GAITSPACE_SHARED_CLIPS_DIR="${GAITSPACE_SHARED_CLIPS}"
  GAITSPACE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gaitspace_target_defaults(gaitspace_test_support)

function(gaitspace_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE gaitspace_test_support GTest::gtest_main)
  gaitspace_target_defaults(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

gaitspace_add_test(motion_test
  motion/body_measures_test.cc
  motion/bvh_reader_test.cc
  motion/bvh_writer_test.cc
  motion/conventions_test.cc
  motion/euler_test.cc
  motion/forward_kinematics_test.cc
  motion/procedural_walker_test.cc
  motion/shared_clips_test.cc
  motion/shipped_data_test.cc
  motion/skeleton_test.cc
)
gaitspace_add_test(gait_test
  gait/crowd_pose_test.cc
  gait/foot_contact_test.cc
  gait/fourier_fit_test.cc
  gait/gait_blend_test.cc
  gait/gait_fit_test.cc
  gait/gait_sampling_test.cc
  gait/gait_set_test.cc
  gait/other_rigs_test.cc
  gait/pca_test.cc
  gait/phase_alignment_test.cc
  gait/posture_space_test.cc
  gait/stride_period_test.cc
  gait/walk_segment_test.cc
)

gaitspace_add_test(physics_test
  physics/contact_cleanup_test.cc
  physics/check_test.cc
  physics/humanoid_test.cc
  physics/inverse_dynamics_test.cc
  physics/kinematic_metrics_test.cc
  physics/metrics_test.cc
  physics/nnls_test.cc
  physics/reference_test.cc
  physics/verdict_test.cc
)
target_link_libraries(physics_test PRIVATE gaitspace_physics)

gaitspace_add_test(controllers_test
  controllers/rollout_test.cc
)
target_link_libraries(controllers_test PRIVATE gaitspace_controllers)

add_executable(make_edits support/make_edits.cc)
target_link_libraries(make_edits PRIVATE gaitspace_test_support)
gaitspace_target_defaults(make_edits)

add_executable(make_test_rigs support/make_test_rigs.cc)
target_link_libraries(make_test_rigs PRIVATE gaitspace_test_support)
gaitspace_target_defaults(make_test_rigs)
target_link_libraries(gait_test PRIVATE gaitspace_gait)

# The CLI contract (exit codes, one-line errors) checked on the real binary.
add_test(NAME cli.contract
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.sh $<TARGET_FILE:gaitspace> ${GAITSPACE_SHARED_CLIPS}
          $<TARGET_FILE:make_test_rigs> $<TARGET_FILE:make_edits>)

gaitspace_add_test(experiments_test
  experiments/experiment_config_test.cc
  experiments/filtered_export_test.cc
  experiments/limit_search_test.cc
  experiments/plausible_region_test.cc
  experiments/plot_test.cc
  experiments/presets_test.cc
  experiments/results_csv_test.cc
  experiments/results_merge_test.cc
  experiments/sweep_metadata_test.cc
  experiments/sweep_summary_test.cc
  experiments/sweep_test.cc
  experiments/weight_sampler_test.cc
)
target_link_libraries(experiments_test PRIVATE gaitspace_experiments nlohmann_json::nlohmann_json ${GAITSPACE_LODEPNG})

# Kill -9 / SIGINT and --resume on the real binary; the sweep's errors and exit codes.
add_test(NAME cli.sweep_resume
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/sweep_resume_test.sh $<TARGET_FILE:gaitspace> ${PROJECT_SOURCE_DIR}/data)
set_tests_properties(cli.sweep_resume PROPERTIES TIMEOUT 600)

# Shard + merge, plot, export, presets (JUnit) and experiment configs on the real binary.
add_test(NAME cli.sweep_outputs
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/sweep_outputs_test.sh $<TARGET_FILE:gaitspace> ${PROJECT_SOURCE_DIR}/data)
set_tests_properties(cli.sweep_outputs PROPERTIES TIMEOUT 600)

if(GAITSPACE_MPI)
  # Two ranks on localhost: one shard each, rank 0 merges; equals a one-process run.
  add_test(NAME cli.sweep_mpi
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/sweep_mpi_test.sh $<TARGET_FILE:gaitspace> ${PROJECT_SOURCE_DIR}/data
            ${MPIEXEC_EXECUTABLE})
  set_tests_properties(cli.sweep_mpi PROPERTIES TIMEOUT 600)
endif()
