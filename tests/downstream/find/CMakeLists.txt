# find_package(brvean ...) as a downstream project would call it, one way per
# MODE (tests/downstream/run.cmake runs each with Ceres hidden):
#   quiet_inverse     QUIET COMPONENTS inverse: not found, nothing printed by
#                     the package, configuring goes on
#   optional_inverse  COMPONENTS forward OPTIONAL_COMPONENTS inverse: found,
#                     brvean::forward there, brvean_inverse_FOUND false
#   required_inverse  REQUIRED COMPONENTS inverse: configuring fails, saying
#                     that inverse needs Ceres
#   unknown           REQUIRED COMPONENTS solver: fails naming the components
cmake_minimum_required(VERSION 3.18)
project(brvean_find LANGUAGES CXX)
if(MODE STREQUAL "quiet_inverse")
  find_package(brvean QUIET COMPONENTS inverse)
  if(brvean_FOUND)
    message(FATAL_ERROR "brvean found without Ceres for COMPONENTS inverse")
  endif()
  message(STATUS "find-check: quiet, not found")
elseif(MODE STREQUAL "optional_inverse")
  find_package(brvean REQUIRED COMPONENTS forward OPTIONAL_COMPONENTS inverse)
  if(NOT TARGET brvean::forward OR brvean_inverse_FOUND OR TARGET brvean::inverse)
    message(FATAL_ERROR "forward with an optional inverse: forward ${brvean_forward_FOUND}, inverse ${brvean_inverse_FOUND}")
  endif()
  message(STATUS "find-check: forward found, inverse not")
elseif(MODE STREQUAL "required_inverse")
  find_package(brvean REQUIRED COMPONENTS inverse)
elseif(MODE STREQUAL "unknown")
  find_package(brvean REQUIRED COMPONENTS solver)
else()
  message(FATAL_ERROR "MODE: quiet_inverse, optional_inverse, required_inverse or unknown")
endif()
