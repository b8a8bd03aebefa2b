# Unit and command-line tests, run through ctest (GoogleTest).
find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(brvean_tests
  beam_model_test.cpp
  shell_element_test.cpp
  eccentric_girder_test.cpp
  slab_girder_equilibrium_test.cpp
  shipped_configs_test.cpp
  config_loader_test.cpp
  cli_test.cpp
  bad_input_catalogue_test.cpp
  hysteretic_spring_test.cpp
  vehicle_test.cpp
  dynamics_test.cpp
  road_profile_test.cpp
  calibration_test.cpp
  force_identification_test.cpp
)
target_link_libraries(brvean_tests PRIVATE brvean_config brvean_io brvean_inverse GTest::gtest_main)
target_compile_definitions(brvean_tests PRIVATE
  BRVEAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  BRVEAN_EXE="$<TARGET_FILE:brvean>")
add_dependencies(brvean_tests brvean)
gtest_discover_tests(brvean_tests DISCOVERY_TIMEOUT 60)

# Thread safety, a separate small executable so that tools/tsan.sh can build
# it alone with ThreadSanitizer.
add_executable(brvean_thread_tests thread_safety_test.cpp)
target_link_libraries(brvean_thread_tests PRIVATE brvean_config GTest::gtest_main)
target_compile_definitions(brvean_thread_tests PRIVATE BRVEAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(brvean_thread_tests DISCOVERY_TIMEOUT 60)

# The plotting tool on real outputs (figures are looked at by people; here we
# check that every kind is produced from a short run).
add_test(NAME PlotTool.DrawsEveryFigureKind
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/plot_tool_test.sh $<TARGET_FILE:brvean> ${PROJECT_SOURCE_DIR})
