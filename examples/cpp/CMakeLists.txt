# A project of its own that uses an installed ctp: build it with
#   cmake -S examples/cpp -B build/example-cpp -DCMAKE_PREFIX_PATH=<ctp's install prefix>
#   cmake --build build/example-cpp && build/example-cpp/left_turn
cmake_minimum_required(VERSION 3.25)
project(ctp_example_left_turn LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(ctp 0.1 REQUIRED)

add_executable(left_turn left_turn.cc)
target_link_libraries(left_turn PRIVATE ctp::planner)
