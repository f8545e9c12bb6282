cmake_minimum_required(VERSION 3.25)
project(gaitspace VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
# Position-independent static libraries: the Python module and users' shared libraries link them.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(GAITSPACE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GAITSPACE_BUILD_VIEWER "Build the GLFW + Dear ImGui viewer (tools/viewer/)" ON)
option(GAITSPACE_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(GAITSPACE_BUILD_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(GAITSPACE_MPI "Run sweeps under mpirun, one shard per rank (needs OpenMPI: libopenmpi-dev openmpi-bin)" OFF)
option(GAITSPACE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GAITSPACE_PYTHON "Build the Python module (python/: needs pybind11-dev python3-dev python3-numpy)" OFF)
set(GAITSPACE_SHARED_DATA "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH
    "Folder holding the shared real motion-capture clips (read by tests and benchmarks)")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

if(GAITSPACE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    # The crowd evaluator asks clang to vectorise its lane loops; instrumented code cannot be,
    # and clang warns that the hint was not followed.
    add_compile_options(-Wno-pass-failed)
  endif()
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
if(GAITSPACE_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)  # here, so that tests/ sees MPIEXEC_EXECUTABLE
endif()

# Warnings are errors on our own targets only (not on system headers).
function(gaitspace_target_defaults target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Werror)
endfunction()

include(GNUInstallDirs)
# gaitspace_public_headers(TARGET EXPORT_NAME BASE_DIR HEADER...): the target's public headers
# (paths relative to its folder; installed below BASE_DIR's layout, and all in the umbrella
# src/gaitspace/gaitspace.h) and its installed name, gaitspace::EXPORT_NAME. BASE_DIR is its
# include root. Headers of its folder not listed are internals: never installed, and no public
# header may include one (tests/install).
function(gaitspace_public_headers target export_name base)
  target_sources(${target} PUBLIC FILE_SET HEADERS BASE_DIRS ${base} FILES ${ARGN})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${export_name})
endfunction()

# The floors, each linking only those before it (docs/architecture.md).
add_subdirectory(src/gaitspace/base)
add_subdirectory(src/gaitspace/motion)
add_subdirectory(src/gaitspace/gait)
add_subdirectory(src/gaitspace/physics)
add_subdirectory(controllers)
add_subdirectory(experiments)
add_subdirectory(src/gaitspace/render)
add_subdirectory(tools/gaitspace)
if(GAITSPACE_BUILD_VIEWER)
  add_subdirectory(tools/viewer)
endif()
include(cmake/install.cmake)
if(GAITSPACE_PYTHON)
  # Debian's python3 (its numpy and pytest), not a pyenv or venv interpreter found first.
  if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python 3 COMPONENTS Interpreter Development.Module REQUIRED)
  add_subdirectory(python)
endif()

if(GAITSPACE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GAITSPACE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(GAITSPACE_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
