# brvean's C++ examples, a project of their own against an installed brvean:
#   cmake -S examples/cpp -B build-examples -DCMAKE_PREFIX_PATH=<prefix>
#   cmake --build build-examples && build-examples/simulate_crossing
# -DBRVEAN_EXAMPLES_FORWARD_ONLY=ON builds simulate_crossing alone, with
# find_package(brvean COMPONENTS forward): no Ceres needed.
cmake_minimum_required(VERSION 3.18)
project(brvean_cpp_examples LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
option(BRVEAN_EXAMPLES_FORWARD_ONLY "build the forward example only (find_package(brvean COMPONENTS forward))" OFF)

if(BRVEAN_EXAMPLES_FORWARD_ONLY)
  find_package(brvean 0.1 REQUIRED COMPONENTS forward)
else()
  find_package(brvean 0.1 REQUIRED COMPONENTS forward inverse)
endif()

add_executable(simulate_crossing simulate_crossing.cpp)
target_link_libraries(simulate_crossing PRIVATE brvean::forward)
if(NOT BRVEAN_EXAMPLES_FORWARD_ONLY)
  add_executable(calibrate_bridge calibrate_bridge.cpp)
  target_link_libraries(calibrate_bridge PRIVATE brvean::inverse)
  add_executable(identify_axle_loads identify_axle_loads.cpp)
  target_link_libraries(identify_axle_loads PRIVATE brvean::inverse)
endif()
