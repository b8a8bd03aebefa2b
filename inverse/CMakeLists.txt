# inverse/: calibration (Ceres) and moving-force identification, built on
# forward/'s public API only. Ceres headers are included here and nowhere else.
add_library(brvean_inverse
  src/calibration.cpp
  src/calibration_evaluator.cpp
  src/calibration_uncertainty.cpp
  src/force_identification.cpp
  src/kinematics.cpp
  src/moving_force_operator.cpp
  src/profile_fit.cpp
  src/record.cpp
  src/smooth_prior.cpp
  src/spectral_prior.cpp
  src/static_weighing.cpp
  src/synthetic_record.cpp
)
target_include_directories(brvean_inverse PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(brvean_inverse PUBLIC brvean_forward PRIVATE Ceres::ceres Threads::Threads)
