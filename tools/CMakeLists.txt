# tools/ by role: config/ (the config layer, the only YAML reader), io/
# (atomic output sets, CSV tables), cli/ (the command line and its
# commands), parallel/ (runs across processes, the MPI module), generate/
# (record generators), bench/ (benchmarks that print numbers), scripts/.
add_library(brvean_io io/output_set.cpp io/csv_table.cpp)
target_include_directories(brvean_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(brvean_io PUBLIC brvean_forward)

include(config/sources.cmake)
add_library(brvean_config ${BRVEAN_CONFIG_SOURCES})
target_include_directories(brvean_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# The config layer maps YAML onto the forward and inverse layers' plain
# structs; it knows the inverse layer from its headers only (spec types, the
# inline profile-fit parametrisation), so that code without calibration or
# identification does not link Ceres. Code that runs them links
# brvean_inverse itself.
target_include_directories(brvean_config PUBLIC ${PROJECT_SOURCE_DIR}/inverse/include)
target_link_libraries(brvean_config PUBLIC brvean_forward brvean_io yaml-cpp)

# The commands, shared by the CLI (cli/main.cpp: the command line) and the
# Python module.
add_library(brvean_commands cli/identify_run.cpp cli/spectrum_table.cpp cli/commands.cpp cli/simulate_command.cpp
  cli/plan_command.cpp cli/spectrum_command.cpp cli/calibrate_command.cpp cli/identify_command.cpp
  cli/sweep_command.cpp cli/sweep_journal.cpp cli/batch_command.cpp cli/batch_manifest.cpp cli/wim_command.cpp)
target_compile_definitions(brvean_commands PRIVATE BRVEAN_VERSION="${PROJECT_VERSION}")
target_link_libraries(brvean_commands PUBLIC brvean_config brvean_inverse brvean_io brvean_distributed)

# Runs across processes (distributed.h): MPI when found (Debian:
# libopenmpi-dev), else the same commands on one process. MPI lives in the
# module libbrvean_mpi.so beside the executable (installed in lib/brvean/),
# which brvean loads only under an MPI launcher: the executable itself does
# not link MPI (its libraries were a third of every command's start-up).
option(BRVEAN_MPI "build brvean with MPI when it is found" ON)
add_library(brvean_distributed STATIC parallel/distributed.cpp)
target_include_directories(brvean_distributed PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(brvean_distributed PUBLIC brvean_forward yaml-cpp PRIVATE ${CMAKE_DL_LIBS})
if(BRVEAN_MPI)
  find_package(MPI COMPONENTS CXX QUIET)
endif()
if(BRVEAN_MPI AND MPI_CXX_FOUND)
  add_library(brvean_mpi MODULE parallel/mpi_module.cpp)
  target_include_directories(brvean_mpi PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(brvean_mpi PRIVATE MPI::MPI_CXX)
  set_target_properties(brvean_mpi PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin
                                              CXX_VISIBILITY_PRESET hidden)
  set_property(GLOBAL PROPERTY BRVEAN_MPI_BUILT TRUE)
  message(STATUS "brvean: MPI found (${MPI_CXX_LIBRARIES}): sweep, batch and wim run across mpirun's ranks")
else()
  message(STATUS "brvean: built without MPI (sweep and batch use the local cores)")
endif()

add_executable(brvean cli/main.cpp)
target_compile_definitions(brvean PRIVATE BRVEAN_VERSION="${PROJECT_VERSION}")
target_link_libraries(brvean PRIVATE brvean_commands brvean_config brvean_inverse brvean_io brvean_distributed CLI11::CLI11)
set_target_properties(brvean PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
if(TARGET brvean_mpi)
  add_dependencies(brvean brvean_mpi)
endif()

add_executable(bench_bridge bench/bench_bridge.cpp)
target_link_libraries(bench_bridge PRIVATE brvean_config)
target_compile_definitions(bench_bridge PRIVATE BRVEAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(bench_bridge PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

add_executable(bench_simulate bench/bench_simulate.cpp)
target_link_libraries(bench_simulate PRIVATE brvean_config)
target_compile_definitions(bench_simulate PRIVATE BRVEAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(bench_simulate PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

add_executable(make_record generate/make_record.cpp)
target_link_libraries(make_record PRIVATE brvean_config brvean_inverse brvean_io CLI11::CLI11)
set_target_properties(make_record PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

add_executable(make_wim_record generate/make_wim_record.cpp)
target_link_libraries(make_wim_record PRIVATE brvean_config brvean_io CLI11::CLI11)
set_target_properties(make_wim_record PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

add_executable(bench_dynamic_loads bench/bench_dynamic_loads.cpp)
target_link_libraries(bench_dynamic_loads PRIVATE brvean_config brvean_inverse)
target_compile_definitions(bench_dynamic_loads PRIVATE BRVEAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(bench_dynamic_loads PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_executable(bench_identify bench/bench_identify.cpp)
target_link_libraries(bench_identify PRIVATE brvean_config brvean_inverse)
target_compile_definitions(bench_identify PRIVATE BRVEAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(bench_identify PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
