# A downstream project: finds the installed brvean package and links it.
cmake_minimum_required(VERSION 3.18)
project(brvean_downstream LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(brvean REQUIRED)
add_executable(downstream main.cpp)
target_link_libraries(downstream PRIVATE brvean::forward)
