# ctest's downstream_package: install BUILD into a fresh prefix, configure and
# build tests/downstream against it, run the program.
set(prefix ${BUILD}/downstream_test/prefix)
set(work ${BUILD}/downstream_test/build)
file(REMOVE_RECURSE ${BUILD}/downstream_test)
foreach(step
        "${CMAKE_COMMAND};--install;${BUILD};--prefix;${prefix}"
        "${CMAKE_COMMAND};-S;${SOURCE}/tests/downstream;-B;${work};-G;${GENERATOR};-DCMAKE_PREFIX_PATH=${prefix};-DCMAKE_BUILD_TYPE=Release"
        "${CMAKE_COMMAND};--build;${work}"
        "${work}/downstream")
  execute_process(COMMAND ${step} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "downstream step failed (${rc}): ${step}\n${out}\n${err}")
  endif()
  message(STATUS "${out}")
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
