// The N-axle rigid-body truck: its coordinates, node map and mass matrix.
// See rigid_truck.h and docs/vehicle.md.
#include "brvean/rigid_truck.h"

#include <cmath>

#include "brvean/errors.h"

namespace brvean {

RigidTruckVehicle::RigidTruckVehicle(const VehicleConfig& config, const BridgeConfig& bridge,
                                     const NewmarkParameters& nm) {
  const RigidTruckParameters* t = config.get<RigidTruckParameters>();
  BRVEAN_CHECK(t != nullptr, "a rigid truck needs RigidTruckParameters");
  const int axles = static_cast<int>(t->axle_mass.size());
  BRVEAN_CHECK(axles >= 2 && axles <= kMaxAxles && static_cast<int>(t->axle_offsets.size()) == axles,
               "rigid truck axle count");
  n_ = 2 * axles;
  const double tw = t->track_width;
  // Body (sprung) mass and its centre of gravity: where the body's shares of
  // the static axle loads (the weighbridge loads minus the unsprung masses)
  // put it.
  double body = 0, moment = 0;
  for (int k = 0; k < axles; ++k) {
    const double share = t->axle_mass[k] - t->unsprung_mass[k];
    body += share;
    moment += share * t->axle_offsets[k];
  }
  front_to_cg_ = moment / body;
  // Braking or accelerating: the whole vehicle's inertia -M a acts at its
  // centre of gravity, cg_height above the road, against the road's traction
  // at the contacts: a pitch moment -M a h on the body (nose down when
  // braking), docs/vehicle.md.
  double total_mass = 0;
  for (double m : t->axle_mass) total_mass += m;
  accel_force_ << 0.0, -total_mass * t->cg_height, 0.0;
  // Radii of gyration of the body about its CG; if not given, those of a
  // uniform box 1.2 S long with a square cross-section 1.1 S_w wide (S the
  // wheelbase, front to last axle):
  // R_pitch = 1.2 S / sqrt(12) = 0.346 S, R_roll = sqrt(2) 1.1 S_w / sqrt(12) = 0.449 S_w.
  const double wheelbase = t->axle_offsets.back();
  const double r_pitch = t->radius_of_gyration_pitch.value_or(1.2 * wheelbase / std::sqrt(12.0));
  const double r_roll = t->radius_of_gyration_roll.value_or(std::sqrt(2.0) * 1.1 * tw / std::sqrt(12.0));
  // Wheel nodes: 2k left and 2k + 1 right of axle k (front first).
  // z_i = Z + a_i * pitch + s_i * roll (a_i ahead of the CG, s_i = y - centreline).
  a_.resize(n_, 3);
  mass_.setZero();
  mass_.diagonal() << body, body * r_pitch * r_pitch, body * r_roll * r_roll;
  for (int i = 0; i < n_; ++i) {
    const int axle = i / 2;
    const double along = front_to_cg_ - t->axle_offsets[axle];
    const double across = i % 2 == 0 ? -tw / 2 : tw / 2;
    a_.row(i) << 1.0, along, across;
    mass_ += t->unsprung_mass[axle] / 2 * a_.row(i).transpose() * a_.row(i);
  }

  p_static_.resize(n_);
  for (int i = 0; i < n_; ++i) {
    const int axle = i / 2;
    p_static_(i) = t->axle_mass[axle] * kGravity / 2;
    add_wheel(config, bridge, axle + 1, t->axle_offsets[axle], a_(i, 2), p_static_(i));
    add_unit(*t, static_cast<size_t>(axle), p_static_(i), nm.dt);
  }
  axle_hop_ = config.axle_hop;
  finish(nm);
}

}  // namespace brvean
