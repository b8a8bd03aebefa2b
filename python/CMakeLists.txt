# The Python module `brvean` (pybind11): python/brvean/ (pure Python) and the
# compiled _brvean, both put in ${CMAKE_BINARY_DIR}/python/brvean so that
# PYTHONPATH=build/python imports it from the build tree; installed by
# cmake --install under the interpreter's site-packages.
pybind11_add_module(_brvean brvean_module.cpp)
target_compile_definitions(_brvean PRIVATE BRVEAN_VERSION="${PROJECT_VERSION}")
target_link_libraries(_brvean PRIVATE brvean_commands brvean_config brvean_inverse brvean_io)
set_target_properties(_brvean PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/brvean)
foreach(f __init__.py __init__.pyi py.typed)  # the package's Python side, its type stub and PEP 561 marker
  configure_file(brvean/${f} ${CMAKE_BINARY_DIR}/python/brvean/${f} COPYONLY)
endforeach()

# site-packages relative to the install prefix (Debian: lib/python3.11/dist-packages,
# which its python3 reads under /usr/local).
execute_process(COMMAND ${Python3_EXECUTABLE} -c
                "import os, sysconfig; p = sysconfig.get_paths(); print(os.path.relpath(p['platlib'], p['data']))"
                OUTPUT_VARIABLE BRVEAN_PYTHON_SITE OUTPUT_STRIP_TRAILING_WHITESPACE)
install(TARGETS _brvean LIBRARY DESTINATION ${BRVEAN_PYTHON_SITE}/brvean)
install(FILES brvean/__init__.py brvean/__init__.pyi brvean/py.typed DESTINATION ${BRVEAN_PYTHON_SITE}/brvean)

add_test(NAME python_module
         COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
set_tests_properties(python_module PROPERTIES LABELS python
                     ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;BRVEAN_EXE=$<TARGET_FILE:brvean>;BRVEAN_SOURCE_DIR=${PROJECT_SOURCE_DIR}")

# pip install . into a fresh virtual environment, then the examples from it
# (label install, beside the CMake package's test).
add_test(NAME pip_install
         COMMAND ${PROJECT_SOURCE_DIR}/tests/pip_install_test.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR} $<TARGET_FILE:brvean>)
set_tests_properties(pip_install PROPERTIES LABELS install)
