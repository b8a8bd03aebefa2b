# inverse/: calibration (Ceres) and moving-force identification, built on
# forward/'s public API only. Ceres headers are included here and nowhere else.
add_library(brvean_inverse
  src/baseline.cpp
  src/calibration.cpp
  src/calibration_evaluator.cpp
  src/calibration_uncertainty.cpp
  src/force_identification.cpp
  src/identification_score.cpp
  src/identification_bound.cpp
  src/instrumentation_plan.cpp
  src/kinematics.cpp
  src/model_adequacy.cpp
  src/known_vehicle_prior.cpp
  src/moving_force_gram.cpp
  src/moving_force_operator.cpp
  src/record.cpp
  src/smooth_prior.cpp
  src/spectral_prior.cpp
  src/static_weighing.cpp
  src/synthetic_record.cpp
  src/rigid_vehicle.cpp
  src/vehicle_prior.cpp
  src/wim_accuracy.cpp
  src/wim_detect.cpp
  src/wim_weigh.cpp
)
target_include_directories(brvean_inverse PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                 $<INSTALL_INTERFACE:include>)
set_target_properties(brvean_inverse PROPERTIES EXPORT_NAME inverse)
# Debian's Ceres package names its static archive, whose Eigen template
# instantiations are built without the sanitizers: under AddressSanitizer
# Eigen allocates differently (handmade alignment), and whichever copy of an
# instantiation the linker meets first serves the whole program (mismatched
# frees when Ceres' copy wins, as it did once the link order changed).
# Sanitizer builds therefore link Ceres' shared library instead
# (-DBRVEAN_CERES_SHARED=ON, set by .ci/run and tools/tsan.sh), whose
# instantiations stay inside it.
option(BRVEAN_CERES_SHARED "Link Ceres' shared library rather than the static archive its package names" OFF)
if(BRVEAN_CERES_SHARED)
  find_library(BRVEAN_CERES_SO NAMES ceres.so.3 libceres.so.3 ceres NAMES_PER_DIR)
  get_filename_component(brvean_ceres_real "${BRVEAN_CERES_SO}" REALPATH)
  if(NOT brvean_ceres_real MATCHES "\\.so")
    message(FATAL_ERROR "BRVEAN_CERES_SHARED: no shared Ceres library found (got '${BRVEAN_CERES_SO}')")
  endif()
  set_target_properties(Ceres::ceres PROPERTIES IMPORTED_LOCATION "${brvean_ceres_real}"
                                                IMPORTED_LOCATION_RELEASE "${brvean_ceres_real}")
  message(STATUS "brvean: Ceres linked as ${brvean_ceres_real}")
endif()
target_link_libraries(brvean_inverse PUBLIC brvean_forward PRIVATE Ceres::ceres Threads::Threads)
