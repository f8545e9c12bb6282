# The Python module `gaitspace` (issue 17): pybind11 from Debian, built for Debian's python3
# (whose numpy and pytest tests/python uses). Output: build/python/gaitspace*.so; tests and
# docs/python.md put that folder on PYTHONPATH.
# Python itself is found in the top CMakeLists.txt (the tests run its interpreter).
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 CONFIG REQUIRED)
pybind11_add_module(gaitspace_python gaitspace_module.cc)
set_target_properties(gaitspace_python PROPERTIES OUTPUT_NAME gaitspace LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_link_libraries(gaitspace_python PRIVATE gaitspace_api)
gaitspace_target_defaults(gaitspace_python)
