// The vehicle models' entry points for the registry (registry.cpp): one
// factory, static axle loads and validation per model, each defined in the
// model's own file.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "brvean/vehicle.h"

namespace brvean::vehicles {

using Problems = std::vector<std::pair<std::string, std::string>>;

std::unique_ptr<Vehicle> MakeMovingForce(const VehicleConfig&, const BridgeConfig&, const NewmarkParameters&);
void MovingForceAxles(const VehicleConfig&, std::vector<double>* offsets, std::vector<double>* forces,
                      std::vector<double>* track_widths);
void ValidateMovingForce(const VehicleConfig&, Problems* problems);

std::unique_ptr<Vehicle> MakeSprungMass(const VehicleConfig&, const BridgeConfig&, const NewmarkParameters&);
void SprungMassAxles(const VehicleConfig&, std::vector<double>* offsets, std::vector<double>* forces,
                     std::vector<double>* track_widths);
void ValidateSprungMass(const VehicleConfig&, Problems* problems);

std::unique_ptr<Vehicle> MakeRigidTruck(const VehicleConfig&, const BridgeConfig&, const NewmarkParameters&);
void RigidTruckAxles(const VehicleConfig&, std::vector<double>* offsets, std::vector<double>* forces,
                     std::vector<double>* track_widths);
// `axles`: the number of axles the model name fixes (two_axle_3d: 2), or 0 for any.
void ValidateRigidTruck(const VehicleConfig&, int axles, Problems* problems);
// The parameters of one rigid body on its axles (a rigid truck, a tractor or
// a semitrailer): fields prefixed with `prefix`; `axles` as above;
// `front_at_zero`: the first offset must be 0.
void ValidateRigidBody(const RigidTruckParameters& t, const std::string& prefix, int axles, bool front_at_zero,
                       Problems* problems);
bool RigidTruckTangent(const VehicleConfig&);

std::unique_ptr<Vehicle> MakeTractorSemitrailer(const VehicleConfig&, const BridgeConfig&, const NewmarkParameters&);
void TractorSemitrailerAxles(const VehicleConfig&, std::vector<double>* offsets, std::vector<double>* forces,
                             std::vector<double>* track_widths);
void ValidateTractorSemitrailer(const VehicleConfig&, Problems* problems);
bool TractorSemitrailerTangent(const VehicleConfig&);

// Helpers for the models' validation.
// "must be positive (got v)" etc. when v is not finite or not in the range.
void CheckPositive(double v, const std::string& field, Problems* problems);
void CheckNotNegative(double v, const std::string& field, Problems* problems);
void CheckPerAxle(const std::vector<double>& v, size_t axles, const std::string& field, bool positive,
                  Problems* problems);

}  // namespace brvean::vehicles
