# ctest's downstream_package: install BUILD into a fresh prefix, configure and
# build tests/downstream against it, run the program.
set(prefix ${BUILD}/downstream_test/prefix)
set(work ${BUILD}/downstream_test/build)
file(REMOVE_RECURSE ${BUILD}/downstream_test)
# Runs each step (a ;-list: the command and its arguments) in turn; the
# first that fails ends the test with its output.
# (ARGV<i>, not ARGN: ARGN would split the steps at their own semicolons.)
function(run_steps what)
  math(EXPR last "${ARGC} - 1")
  foreach(i RANGE 1 ${last})
    set(step "${ARGV${i}}")
    execute_process(COMMAND ${step} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "${what} step failed (${rc}): ${step}\n${out}\n${err}")
    endif()
    message(STATUS "${out}")
  endforeach()
endfunction()

run_steps("downstream"
          "${CMAKE_COMMAND};--install;${BUILD};--prefix;${prefix}"
          "${CMAKE_COMMAND};-S;${SOURCE}/tests/downstream;-B;${work};-G;${GENERATOR};-DCMAKE_PREFIX_PATH=${prefix};-DCMAKE_BUILD_TYPE=Release"
          "${CMAKE_COMMAND};--build;${work}"
          "${work}/downstream")

# The C++ examples (examples/cpp) against the same prefix: built and run;
# each checks its own result (exit 0).
set(examples ${BUILD}/downstream_test/examples)
run_steps("C++ example"
          "${CMAKE_COMMAND};-S;${SOURCE}/examples/cpp;-B;${examples};-G;${GENERATOR};-DCMAKE_PREFIX_PATH=${prefix};-DCMAKE_BUILD_TYPE=Release"
          "${CMAKE_COMMAND};--build;${examples}"
          "${examples}/simulate_crossing" "${examples}/calibrate_bridge" "${examples}/identify_axle_loads")

# Without Ceres (hidden from find_package): the forward example still
# configures, builds and runs with COMPONENTS forward, and the package
# honours QUIET, optional and required components.
set(forward_only ${BUILD}/downstream_test/forward_only)
run_steps("forward-only"
          "${CMAKE_COMMAND};-S;${SOURCE}/examples/cpp;-B;${forward_only};-G;${GENERATOR};-DCMAKE_PREFIX_PATH=${prefix};-DCMAKE_BUILD_TYPE=Release;-DBRVEAN_EXAMPLES_FORWARD_ONLY=ON;-DCMAKE_DISABLE_FIND_PACKAGE_Ceres=TRUE"
          "${CMAKE_COMMAND};--build;${forward_only}"
          "${forward_only}/simulate_crossing")
foreach(mode quiet_inverse optional_inverse required_inverse unknown)
  execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE}/tests/downstream/find -B ${BUILD}/downstream_test/find_${mode}
                          -G ${GENERATOR} -DCMAKE_PREFIX_PATH=${prefix} -DMODE=${mode}
                          -DCMAKE_DISABLE_FIND_PACKAGE_Ceres=TRUE
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(mode MATCHES "^(quiet|optional)_inverse$")
    if(NOT rc EQUAL 0 OR NOT out MATCHES "find-check: " OR err MATCHES "brvean")
      message(FATAL_ERROR "find_package(brvean) ${mode}: exit ${rc}\n${out}\n${err}")
    endif()
  else()
    set(expect "inverse needs Ceres")
    if(mode STREQUAL "unknown")
      set(expect "has no component 'solver'")
    endif()
    if(rc EQUAL 0 OR NOT err MATCHES "${expect}")
      message(FATAL_ERROR "find_package(brvean) ${mode}: expected a failure saying '${expect}', exit ${rc}\n${out}\n${err}")
    endif()
  endif()
  message(STATUS "find_package(brvean) ${mode}: as expected")
endforeach()

# The installed Python module, from the prefix alone.
if(PYTHON)
  file(GLOB_RECURSE init ${prefix}/*.py)
  list(FILTER init INCLUDE REGEX "/brvean/__init__.py$")
  list(GET init 0 init)
  get_filename_component(package ${init} DIRECTORY)
  get_filename_component(site ${package} DIRECTORY)
  execute_process(COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${site} ${PYTHON} -c
                  "import brvean; c = brvean.load_config({'bridge': {'type': 'beam', 'span': 20.0, 'flexural_rigidity': 1.0e10, 'mass_per_length': 5000}}); f = brvean.modes(c, count=1)['frequencies_hz'][0]; print('installed module: f1 = %.4f Hz' % f); assert abs(f / 5.5536 - 1) < 2e-3"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "installed Python module failed (${rc}):\n${out}\n${err}")
  endif()
  message(STATUS "${out}")
endif()
