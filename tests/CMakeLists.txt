find_package(GTest REQUIRED)
include(GoogleTest)

set(GAITSPACE_SHARED_CLIPS "${GAITSPACE_SHARED_DATA}/bandai-namco-walk")

add_library(gaitspace_test_support STATIC support/random_skeleton.cc support/rerig.cc support/edits.cc support/test_paths.cc support/walks.cc
  support/synthetic_gaits.cc)
target_link_libraries(gaitspace_test_support PUBLIC gaitspace_gait_runtime GTest::gtest)
target_include_directories(gaitspace_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(gaitspace_test_support PRIVATE
  GAITSPACE_SHARED_CLIPS_DIR="${GAITSPACE_SHARED_CLIPS}"
  GAITSPACE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gaitspace_target_defaults(gaitspace_test_support)

function(gaitspace_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE gaitspace_test_support GTest::gmock GTest::gtest_main)
  gaitspace_target_defaults(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

gaitspace_add_test(base_test
  base/base64_test.cc
  base/png_file_test.cc
  base/text_file_test.cc
  base/xml_escape_test.cc
)
target_link_libraries(base_test PRIVATE gaitspace_base)

gaitspace_add_test(motion_test
  motion/body_measures_test.cc
  motion/bvh_reader_test.cc
  motion/bvh_writer_test.cc
  motion/conventions_test.cc
  motion/euler_test.cc
  motion/forward_kinematics_test.cc
  motion/gltf_writer_test.cc
  motion/procedural_walker_test.cc
  motion/shared_clips_test.cc
  motion/shipped_data_test.cc
  motion/skeleton_test.cc
)
target_link_libraries(motion_test PRIVATE nlohmann_json::nlohmann_json)  # the glTF test reads the JSON chunk
gaitspace_add_test(gait_test
  gait/crowd_baseline_test.cc
  gait/crowd_joints_test.cc
  gait/crowd_pose_test.cc
  gait/foot_contact_test.cc
  gait/fourier_fit_test.cc
  gait/gait_blend_test.cc
  gait/gait_cycles_test.cc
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
  physics/foot_fit_test.cc
  physics/humanoid_test.cc
  physics/inverse_dynamics_test.cc
  physics/judged_motion_test.cc
  physics/kinematic_metrics_test.cc
  physics/metrics_test.cc
  physics/nnls_test.cc
  physics/reference_test.cc
  physics/support_polygon_test.cc
  physics/verdict_test.cc
  physics/zero_moment_point_test.cc
)
target_link_libraries(physics_test PRIVATE gaitspace_physics)

gaitspace_add_test(controllers_test
  controllers/forward_check_test.cc
  controllers/rollout_test.cc
  controllers/subject_test.cc
  controllers/whole_body_controller_test.cc
)
target_link_libraries(controllers_test PRIVATE gaitspace_controllers)

add_executable(make_edits support/make_edits.cc)
target_link_libraries(make_edits PRIVATE gaitspace_test_support gaitspace_gait)
gaitspace_target_defaults(make_edits)

add_executable(make_test_rigs support/make_test_rigs.cc)
target_link_libraries(make_test_rigs PRIVATE gaitspace_test_support)
gaitspace_target_defaults(make_test_rigs)
target_link_libraries(gait_test PRIVATE gaitspace_gait)

# The floors of docs/architecture.md: no include points up a floor.
add_test(NAME layout.floors COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/check_floors.py ${PROJECT_SOURCE_DIR})

# The installed library (issue 17): install into a temporary prefix, then an out-of-tree
# program through the CMake package and through pkg-config (tests/install/install_test.sh). Not
# under the sanitizers: the consumer is a plain build, and the sanitized libraries would need
# its link to carry the sanitizer runtime.
if(NOT GAITSPACE_SANITIZE)
  add_test(NAME install.consumer
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
            ${GAITSPACE_SHARED_DATA})
endif()

# The Python module (GAITSPACE_PYTHON): pytest on the shared takes, against the tool's outputs.
if(GAITSPACE_PYTHON)
  add_test(NAME python.pytest
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python.pytest PROPERTIES ENVIRONMENT
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python;GAITSPACE_BIN=$<TARGET_FILE:gaitspace>;GAITSPACE_SHARED_DATA=${GAITSPACE_SHARED_DATA}")
endif()

# glTF output through the Khronos validator (npm ci --prefix tests/gltf: scripts/setup.sh).
add_test(NAME gltf.validator
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/gltf/gltf_test.sh $<TARGET_FILE:gaitspace>
          ${CMAKE_CURRENT_SOURCE_DIR}/gltf/node_modules ${GAITSPACE_SHARED_DATA})

# The CLI contract (exit codes, one-line errors) checked on the real binary.
add_test(NAME cli.contract
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.sh $<TARGET_FILE:gaitspace> ${GAITSPACE_SHARED_CLIPS}
          $<TARGET_FILE:make_test_rigs> $<TARGET_FILE:make_edits>)

gaitspace_add_test(experiments_test
  experiments/experiment_config_test.cc
  experiments/filtered_export_test.cc
  experiments/html_report_test.cc
  experiments/limit_search_test.cc
  experiments/parallel_runner_test.cc
  experiments/plausible_region_test.cc
  experiments/plot_test.cc
  experiments/presets_test.cc
  experiments/results_csv_test.cc
  experiments/results_merge_test.cc
  experiments/sweep_metadata_test.cc
  experiments/sweep_shapes_test.cc
  experiments/sweep_summary_test.cc
  experiments/sweep_test.cc
  experiments/weight_sampler_test.cc
  experiments/weight_shape_test.cc
)
target_link_libraries(experiments_test PRIVATE gaitspace_experiments nlohmann_json::nlohmann_json ${GAITSPACE_LODEPNG})

# Kill -9 / SIGINT and --resume on the real binary; the sweep's errors and exit codes.
add_test(NAME cli.sweep_resume
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/sweep_resume_test.sh $<TARGET_FILE:gaitspace> ${PROJECT_SOURCE_DIR}/data)
set_tests_properties(cli.sweep_resume PROPERTIES TIMEOUT 600)
# Rendering and the viewer (issue 6). One gait set of the shipped walker's walks, fitted once.
# Not gaitspace_add_test: under the sanitizers its OpenGL tests need the leak check off (Mesa keeps
# allocations to process exit, as render.headless below).
add_executable(render_test render/crowd_walk_test.cc render/instanced_bones_test.cc render/render_job_test.cc)
target_link_libraries(render_test PRIVATE gaitspace_render gaitspace_gait gaitspace_test_support GTest::gmock
  GTest::gtest_main ${OPENGL_LIBRARY})
gaitspace_target_defaults(render_test)
if(GAITSPACE_SANITIZE)
  gtest_discover_tests(render_test DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
else()
  gtest_discover_tests(render_test DISCOVERY_TIMEOUT 60)
endif()
add_executable(png_probe render/png_probe.cc)
target_link_libraries(png_probe PRIVATE gaitspace_render)
gaitspace_target_defaults(png_probe)
set(GAITSPACE_RENDER_SET "${CMAKE_CURRENT_BINARY_DIR}/render_data/walks.json")
add_test(NAME render.walker_set
  COMMAND ${CMAKE_COMMAND} -E env bash -c
    "mkdir -p render_data && cp '${PROJECT_SOURCE_DIR}/data/walk_normal.bvh' render_data/ && \
     '$<TARGET_FILE:gaitspace>' fit '${PROJECT_SOURCE_DIR}/data/walk_normal.bvh' '${PROJECT_SOURCE_DIR}/data/walk_tired.bvh' \
       '${PROJECT_SOURCE_DIR}/data/walk_brisk.bvh' --name normal tired brisk -o '${GAITSPACE_RENDER_SET}' >/dev/null"
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(render.walker_set PROPERTIES FIXTURES_SETUP render_set)
add_test(NAME render.headless
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/render/render_test.sh $<TARGET_FILE:gaitspace> $<TARGET_FILE:png_probe>
          ${GAITSPACE_RENDER_SET})
set_tests_properties(render.headless PROPERTIES FIXTURES_REQUIRED render_set)
if(GAITSPACE_SANITIZE)
  # Mesa (llvmpipe), EGL and X keep allocations to process exit that LeakSanitizer reports; they
  # are not ours. ASan and UBSan still stop on any error.
  set_tests_properties(render.headless PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endif()
# The gait runtime alone (no Ceres, no MuJoCo): it blends a set as `gaitspace blend --feet raw`
# does, byte for byte, and its binary loads neither library.
add_executable(runtime_blend runtime/runtime_blend.cc)
target_link_libraries(runtime_blend PRIVATE gaitspace_gait_runtime)
gaitspace_target_defaults(runtime_blend)
add_test(NAME runtime.blend_without_ceres_or_mujoco
  COMMAND bash -c "set -e; '$<TARGET_FILE:runtime_blend>' '${GAITSPACE_RENDER_SET}' tired=1.5,brisk=-0.5 rt.bvh >/dev/null && \
    '$<TARGET_FILE:gaitspace>' blend '${GAITSPACE_RENDER_SET}' --weights tired=1.5,brisk=-0.5 --feet raw --bvh full.bvh >/dev/null && \
    cmp rt.bvh full.bvh && ! ldd '$<TARGET_FILE:runtime_blend>' | grep -E 'libceres|libmujoco|libglog'"
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/render_data)
set_tests_properties(runtime.blend_without_ceres_or_mujoco PROPERTIES FIXTURES_REQUIRED render_set)
if(GAITSPACE_BUILD_VIEWER)
  add_test(NAME viewer.xvfb
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer_test.sh $<TARGET_FILE:gaitspace> $<TARGET_FILE:png_probe>
            ${GAITSPACE_RENDER_SET})
  set_tests_properties(viewer.xvfb PROPERTIES FIXTURES_REQUIRED render_set SKIP_RETURN_CODE 77)
  if(GAITSPACE_SANITIZE)
    set_tests_properties(viewer.xvfb PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
  endif()
endif()

# The HTML report in headless Chromium (Debian's chromium; skipped only where it is missing).
add_test(NAME report.chromium
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/report/report_test.sh $<TARGET_FILE:gaitspace> $<TARGET_FILE:png_probe>
          ${GAITSPACE_RENDER_SET})
set_tests_properties(report.chromium PROPERTIES FIXTURES_REQUIRED render_set SKIP_RETURN_CODE 77 TIMEOUT 600)
if(GAITSPACE_SANITIZE)
  set_tests_properties(report.chromium PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endif()

# Shard + merge, plot, export, presets (JUnit) and experiment configs on the real binary.
add_test(NAME cli.sweep_outputs
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/sweep_outputs_test.sh $<TARGET_FILE:gaitspace> ${PROJECT_SOURCE_DIR}/data)
set_tests_properties(cli.sweep_outputs PROPERTIES TIMEOUT 600)
if(GAITSPACE_SANITIZE)
  # The scripts check fewer of their exported files under the sanitizers (GAITSPACE_SANITIZED).
  set_tests_properties(cli.contract cli.sweep_outputs PROPERTIES ENVIRONMENT "GAITSPACE_SANITIZED=1")
endif()

if(GAITSPACE_MPI)
  # Two ranks on localhost: one shard each, rank 0 merges; equals a one-process run, also after a
  # rank was killed and the sweep resumed.
  add_test(NAME cli.sweep_mpi
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/sweep_mpi_test.sh $<TARGET_FILE:gaitspace> ${PROJECT_SOURCE_DIR}/data
            ${MPIEXEC_EXECUTABLE})
  set_tests_properties(cli.sweep_mpi PROPERTIES TIMEOUT 600)
  if(GAITSPACE_SANITIZE)
    # OpenMPI keeps its allocations to process exit, which LeakSanitizer reports; not ours.
    set_tests_properties(cli.sweep_mpi PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
  endif()
endif()
