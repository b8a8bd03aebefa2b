# Tests, run through ctest (GoogleTest), in three labels:
#   unit  components against closed forms, published tables and independent
#         algorithms; the whole set in well under a minute (ctest -L unit);
#   e2e   the executable as a user runs it (CLI, bad-input catalogue, plotting)
#         and the golden outputs that guard every refactor (golden_digest.h);
#   slow  calibration and identification studies on the shipped records.
# The README's test command runs all of them.
find_package(GTest REQUIRED)
include(GoogleTest)

function(brvean_test_executable name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE brvean_config brvean_io brvean_inverse GTest::gtest_main)
  # White-box tests also see forward/'s and inverse/'s internal headers
  # (element kernels, the identification priors).
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/forward/src ${PROJECT_SOURCE_DIR}/inverse/src)
  target_compile_definitions(${name} PRIVATE BRVEAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             BRVEAN_EXE="$<TARGET_FILE:brvean>")
  target_compile_definitions(${name} PRIVATE BRVEAN_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
  add_dependencies(${name} brvean make_wim_record)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${label})
endfunction()

brvean_test_executable(brvean_unit_tests unit
  beam_model_test.cpp
  shell_element_test.cpp
  eccentric_girder_test.cpp
  slab_girder_equilibrium_test.cpp
  shipped_configs_test.cpp
  config_loader_test.cpp
  calibration_setup_test.cpp
  hysteretic_spring_test.cpp
  vehicle_test.cpp
  dynamics_test.cpp
  perturbed_preparation_test.cpp
  multispan_beam_test.cpp
  multispan_deck_test.cpp
  rotational_bearing_test.cpp
  structural_outputs_test.cpp
  speed_profile_test.cpp
  axle_hop_test.cpp
  overhang_test.cpp
  baseline_test.cpp
  column_names_test.cpp
  skew_deck_test.cpp
  traffic_test.cpp
  articulated_test.cpp
  road_profile_test.cpp
  validation_test.cpp
  csv_table_test.cpp
  wim_test.cpp
  vehicle_prior_test.cpp
  rigid_vehicle_test.cpp
)

brvean_test_executable(brvean_e2e_tests e2e
  cli_test.cpp
  batch_test.cpp
  wim_cli_test.cpp
  bad_input_catalogue_test.cpp
  golden_digest.cpp
  golden_test.cpp
  golden_library_test.cpp
  output_set_test.cpp
)

brvean_test_executable(brvean_slow_tests slow
  calibration_test.cpp
  force_identification_test.cpp
  dynamic_load_test.cpp
  field_record_test.cpp
  field_deck_test.cpp
  lateral_position_test.cpp
  instrumentation_plan_test.cpp
)

# Thread safety, a separate small executable so that tools/tsan.sh can build
# it alone with ThreadSanitizer.
add_executable(brvean_thread_tests thread_safety_test.cpp)
target_link_libraries(brvean_thread_tests PRIVATE brvean_config brvean_inverse GTest::gtest_main)
target_compile_definitions(brvean_thread_tests PRIVATE BRVEAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(brvean_thread_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# The plotting tool on real outputs (figures are looked at by people; here we
# check that every kind is produced from a short run).
add_test(NAME PlotTool.DrawsEveryFigureKind
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/plot_tool_test.sh $<TARGET_FILE:brvean> ${PROJECT_SOURCE_DIR})
set_tests_properties(PlotTool.DrawsEveryFigureKind PROPERTIES LABELS e2e)

# sweep and batch across MPI processes (label mpi), when built with MPI and
# mpirun is there (tools/setup.sh installs openmpi-bin).
get_property(brvean_mpi_built GLOBAL PROPERTY BRVEAN_MPI_BUILT)
if(brvean_mpi_built AND MPIEXEC_EXECUTABLE)
  add_test(NAME Mpi.SweepAndBatchAcrossRanksEqualOneProcess
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpi_test.sh $<TARGET_FILE:brvean> ${PROJECT_SOURCE_DIR})
  set_tests_properties(Mpi.SweepAndBatchAcrossRanksEqualOneProcess PROPERTIES LABELS mpi PROCESSORS 2)
endif()
