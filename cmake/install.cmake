# cmake --install: the brvean executable, the forward and inverse libraries
# with their public headers, and a CMake package so that a downstream project
# writes
#   find_package(brvean REQUIRED)                       # or COMPONENTS forward (no Ceres)
#   target_link_libraries(app PRIVATE brvean::forward)   # or brvean::inverse
# (tests/downstream is such a project; ctest label `install` builds it
# against an installed tree).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS brvean RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(TARGET brvean_mpi)  # found by bin/brvean as ../lib/brvean/libbrvean_mpi.so (distributed.cpp)
  install(TARGETS brvean_mpi LIBRARY DESTINATION lib/brvean)  # not LIBDIR: multiarch would move it
endif()
# One export set per component, so that brvean::forward's file names no
# Ceres (brveanConfig.cmake reads the inverse file only when asked for).
install(TARGETS brvean_forward EXPORT brveanForwardTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS brvean_inverse EXPORT brveanInverseTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/forward/include/brvean ${PROJECT_SOURCE_DIR}/inverse/include/brvean
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(BRVEAN_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/brvean)
install(EXPORT brveanForwardTargets NAMESPACE brvean:: DESTINATION ${BRVEAN_CMAKE_DIR})
install(EXPORT brveanInverseTargets NAMESPACE brvean:: DESTINATION ${BRVEAN_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/brveanConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/brveanConfig.cmake INSTALL_DESTINATION ${BRVEAN_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/brveanConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/brveanConfig.cmake ${CMAKE_BINARY_DIR}/brveanConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/FindCHOLMOD.cmake DESTINATION ${BRVEAN_CMAKE_DIR})

# The downstream project built against a fresh install of this build.
# With the Python module: the installed module imports and runs from the prefix.
set(BRVEAN_TEST_PYTHON "")
if(BRVEAN_PYTHON AND Python3_FOUND AND pybind11_FOUND)
  set(BRVEAN_TEST_PYTHON ${Python3_EXECUTABLE})
endif()
add_test(NAME downstream_package
         COMMAND ${CMAKE_COMMAND} -DBUILD=${CMAKE_BINARY_DIR} -DSOURCE=${PROJECT_SOURCE_DIR}
                 -DGENERATOR=${CMAKE_GENERATOR} -DPYTHON=${BRVEAN_TEST_PYTHON}
                 -P ${PROJECT_SOURCE_DIR}/tests/downstream/run.cmake)
set_tests_properties(downstream_package PROPERTIES LABELS install)
