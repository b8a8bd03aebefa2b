# brvean: bridge-vehicle interaction, forward simulation and inverse identification.
# Layout: forward/ (simulator library) <- inverse/ (Ceres-based) <- tools/ (CLI).
cmake_minimum_required(VERSION 3.18)
project(brvean VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

# ccache unless the caller chose a launcher (e.g. one that times each file).
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

add_compile_options(-Wall -Wextra -Wpedantic)

# Fuzzing build (clang): only the forward library and the libFuzzer targets of
# tests/fuzz, everything instrumented. tools/fuzz.sh configures and runs it.
option(BRVEAN_FUZZ "Build the libFuzzer targets only (needs clang)" OFF)
if(BRVEAN_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  find_package(Eigen3 3.3 REQUIRED NO_MODULE)
  find_package(CHOLMOD REQUIRED)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
  find_package(yaml-cpp REQUIRED)
  find_package(spectra REQUIRED)
  add_subdirectory(forward)
  add_subdirectory(tests/fuzz)
  return()
endif()


find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CHOLMOD REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spectra REQUIRED)
find_package(Ceres REQUIRED)
find_package(Threads REQUIRED)

# The Python module (python/) when pybind11 and Python's headers are found
# (Debian: python3-pybind11, python3-dev); every library is then built
# position-independent so that the module can link them.
option(BRVEAN_PYTHON "Build the Python module when pybind11 is found" ON)
if(BRVEAN_PYTHON)
  # The system interpreter, whose packages (numpy, pytest, pybind11) Debian
  # installs, unless the caller names another (a pyenv one earlier on PATH
  # would have none of them).
  if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development QUIET)
  find_package(pybind11 CONFIG QUIET)
endif()
if(BRVEAN_PYTHON AND Python3_FOUND AND pybind11_FOUND)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

enable_testing()
add_subdirectory(forward)
add_subdirectory(inverse)
add_subdirectory(tools)
add_subdirectory(tests)
include(cmake/install.cmake)
if(BRVEAN_PYTHON AND Python3_FOUND AND pybind11_FOUND)
  add_subdirectory(python)
  message(STATUS "brvean: Python module enabled (PYTHONPATH=${CMAKE_BINARY_DIR}/python)")
else()
  message(STATUS "brvean: Python module off (pybind11 or Python headers not found)")
endif()
