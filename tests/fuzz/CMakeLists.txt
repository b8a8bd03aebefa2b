# libFuzzer targets for the config loader and the CSV reader (clang only:
# configure with CXX=clang++ -DBRVEAN_FUZZ=ON; see tools/fuzz.sh). Everything
# is built with -fsanitize=fuzzer-no-link,address,undefined from the top level;
# only these executables get the libFuzzer main.
include(${PROJECT_SOURCE_DIR}/tools/config/sources.cmake)
add_library(brvean_fuzz_config STATIC
  ${BRVEAN_CONFIG_SOURCES}
  ${PROJECT_SOURCE_DIR}/tools/io/csv_table.cpp
  ${PROJECT_SOURCE_DIR}/tools/io/output_set.cpp)
target_include_directories(brvean_fuzz_config PUBLIC ${PROJECT_SOURCE_DIR}/tools ${PROJECT_SOURCE_DIR}/inverse/include)
target_link_libraries(brvean_fuzz_config PUBLIC brvean_forward yaml-cpp)

foreach(target fuzz_config fuzz_csv)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE brvean_fuzz_config)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endforeach()
