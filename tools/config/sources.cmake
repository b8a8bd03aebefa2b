# The config layer's sources, one file per section (shared by tools/ and the
# fuzzing build in tests/fuzz/).
set(BRVEAN_CONFIG_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/yaml_reader.cpp
  ${CMAKE_CURRENT_LIST_DIR}/config_loader.cpp
  ${CMAKE_CURRENT_LIST_DIR}/bridge_section.cpp
  ${CMAKE_CURRENT_LIST_DIR}/vehicle_section.cpp
  ${CMAKE_CURRENT_LIST_DIR}/road_section.cpp
  ${CMAKE_CURRENT_LIST_DIR}/analysis_section.cpp
  ${CMAKE_CURRENT_LIST_DIR}/measured_section.cpp
  ${CMAKE_CURRENT_LIST_DIR}/calibration_section.cpp
  ${CMAKE_CURRENT_LIST_DIR}/identification_section.cpp
  ${CMAKE_CURRENT_LIST_DIR}/wim_section.cpp
  ${CMAKE_CURRENT_LIST_DIR}/plan_section.cpp
)
