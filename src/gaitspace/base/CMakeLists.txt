# The base floor (issue 15): what every other floor uses and that knows nothing of motion:
# Expected/Status, whole text files (bounded reads, atomic writes), XML escaping, Base64, exact
# numbers, PNG files. No Eigen, MuJoCo or Ceres. Headers are included as "gaitspace/base/<file>.h".
find_library(GAITSPACE_LODEPNG lodepng REQUIRED)
find_path(GAITSPACE_LODEPNG_INCLUDE lodepng.h REQUIRED)
add_library(gaitspace_base
  base64.cc
  exact_number.cc
  png_file.cc
  text_file.cc
  xml_escape.cc
)
gaitspace_public_headers(gaitspace_base base ${PROJECT_SOURCE_DIR}/src
  expected.h text_file.h)
target_include_directories(gaitspace_base SYSTEM PRIVATE ${GAITSPACE_LODEPNG_INCLUDE})
target_link_libraries(gaitspace_base PRIVATE ${GAITSPACE_LODEPNG})
gaitspace_target_defaults(gaitspace_base)
