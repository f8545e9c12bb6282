# An out-of-tree program against the installed gaitspace (tests/install/install_test.sh):
#   cmake -S tests/install/consumer -B B -DCMAKE_PREFIX_PATH=PREFIX && cmake --build B
cmake_minimum_required(VERSION 3.25)
project(gaitspace_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(gaitspace 0.1 CONFIG REQUIRED)
add_executable(consumer consumer.cc)
target_link_libraries(consumer PRIVATE gaitspace::gaitspace)
target_compile_options(consumer PRIVATE -Wall -Wextra -Werror)
