# forward/: the simulator library (bridge FE models, vehicles, road, time
# integration, output recovery). Public headers in include/brvean/ (the API a
# caller sees); element kernels, the bridge operators and the crossing's
# pieces are internal headers in src/.
add_library(brvean_forward
  src/beam_model.cpp
  src/bridge_model.cpp
  src/bridge_dynamics.cpp
  src/crossing.cpp
  src/girder_element.cpp
  src/hysteretic_spring.cpp
  src/impulse_response.cpp
  src/interaction_solver.cpp
  src/interrupt.cpp
  src/perturbed_preparation.cpp
  src/influence.cpp
  src/natural_modes.cpp
  src/outputs.cpp
  src/preparation_key.cpp
  src/road_profile.cpp
  src/shell_element.cpp
  src/slab_girder_model.cpp
  src/spectrum.cpp
  src/sparse_solver.cpp
  src/trajectory.cpp
  src/validation.cpp
  src/vehicles/moving_force.cpp
  src/vehicles/registry.cpp
  src/vehicles/rigid_body.cpp
  src/vehicles/axle_hop.cpp
  src/vehicles/rigid_truck.cpp
  src/vehicles/sprung_mass.cpp
  src/vehicles/tractor_semitrailer.cpp
)
target_include_directories(brvean_forward PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                 $<INSTALL_INTERFACE:include>
                                          PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
set_target_properties(brvean_forward PROPERTIES EXPORT_NAME forward)
target_link_libraries(brvean_forward PUBLIC Eigen3::Eigen PRIVATE CHOLMOD::CHOLMOD Spectra::Spectra
                      PkgConfig::FFTW3)
