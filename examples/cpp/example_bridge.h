// The bridge and truck the C++ examples share: a 20 m simply supported
// beam (EI 14.45e9 N m^2, 8613.5 kg/m: first frequency 5.09 Hz) with three
// bottom-flange strain gauges at L/4, L/2, 3L/4 (0.6 m below the neutral
// axis), and a two-axle truck of 6520 / 8860 kg (the seed paper's test
// truck: tyre and leaf-spring units with interleaf friction) on a class A
// road. Everything a config file would say, as the library's plain structs.
#pragma once

#include <brvean/forward.h>

#include <cstdio>

namespace example {

inline brvean::Config Beam(double flexural_rigidity = 14.45e9) {
  brvean::Config c;
  brvean::BridgeConfig& b = c.bridge;
  b.type = brvean::BridgeType::kBeam;
  b.span = 20.0;
  b.flexural_rigidity = flexural_rigidity;
  b.mass_per_length = 8613.5;
  b.bottom_fibre = 0.6;
  b.mesh_longitudinal = 40;
  b.damping.ratio = 0.02;  // Rayleigh on modes 1 and 2 (ASSUMPTION: a typical value)
  c.outputs.gauges = {{"g1", 5.0, {}}, {"g2", 10.0, {}}, {"g3", 15.0, {}}};
  c.outputs.sections = {{"mid", 10.0}};
  c.analysis.time_step = 0.002;
  c.analysis.method = brvean::SolverMethod::kModal;
  c.analysis.modes = 20;
  c.analysis.free_vibration = 0.3;
  return c;
}

inline brvean::VehicleConfig Truck(double speed) {
  brvean::VehicleConfig v;
  v.model = "two_axle_3d";
  v.speed = speed;
  brvean::RigidTruckParameters p;
  p.axle_offsets = {0.0, 4.6};
  p.axle_mass = {6520, 8860};
  p.unsprung_mass = {500, 500};
  p.tire_stiffness = {3.25e6, 3.25e6};
  p.suspension_stiffness = {4.709e5, 7.946e5};
  p.interleaf_friction = 0.1;
  p.track_width = 2.0;
  v.parameters = p;
  return v;
}

// The truck on the beam over a class A road (ISO 8608, seeded).
inline brvean::Config Crossing(double speed, double flexural_rigidity = 14.45e9) {
  brvean::Config c = Beam(flexural_rigidity);
  c.vehicles = {Truck(speed)};
  c.road.approach = 15.0;
  c.road.roughness.model = brvean::RoughnessModel::kIso8608;
  c.road.roughness.iso_class = "A";
  c.road.roughness.seed = 7;
  return c;
}

// An example's main: body()'s exit status, or 2 for bad input (InputError:
// its message names the struct field) and 1 for a run that could not finish
// (RunError), each with its one line on stderr.
template <class Body>
int Run(Body body) {
  try {
    return body();
  } catch (const brvean::InputError& e) {
    std::fprintf(stderr, "input error: %s\n", e.what());
    return 2;
  } catch (const brvean::RunError& e) {
    std::fprintf(stderr, "run error: %s\n", e.what());
    return 1;
  }
}

}  // namespace example
