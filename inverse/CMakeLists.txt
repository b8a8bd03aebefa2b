# inverse/: calibration (Ceres) and moving-force identification, built on
# forward/'s public API only. Ceres headers are included here and nowhere else.
add_library(brvean_inverse src/calibration.cpp src/force_identification.cpp src/profile_fit.cpp src/synthetic_record.cpp)
target_include_directories(brvean_inverse PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(brvean_inverse PUBLIC brvean_forward PRIVATE Ceres::ceres Threads::Threads)
