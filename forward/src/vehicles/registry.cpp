// The vehicle registry: model name -> parameters, factory, static axle loads,
// validation. See vehicle.h.
#include <cmath>
#include <sstream>
#include <type_traits>
#include <variant>

#include "brvean/errors.h"
#include "brvean/rigid_truck.h"
#include "vehicles/models.h"

namespace brvean {
namespace vehicles {

namespace {
std::string Num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}
std::string Got(double v) { return " (got " + Num(v) + ")"; }
// The index of alternative P in VehicleParameters (at compile time, no value made).
template <class P, class... Ts>
constexpr size_t IndexIn(const std::variant<Ts...>*) {
  constexpr bool match[] = {std::is_same_v<P, Ts>...};
  for (size_t i = 0; i < sizeof...(Ts); ++i)
    if (match[i]) return i;
  return sizeof...(Ts);
}
template <class P>
constexpr size_t IndexOf() {
  return IndexIn<P>(static_cast<const VehicleParameters*>(nullptr));
}
void ValidateTwoAxle(const VehicleConfig& c, Problems* problems) { ValidateRigidTruck(c, 2, problems); }
void ValidateAnyAxles(const VehicleConfig& c, Problems* problems) { ValidateRigidTruck(c, 0, problems); }
bool Always(const VehicleConfig&) { return true; }
bool Never(const VehicleConfig&) { return false; }
}  // namespace

void CheckPositive(double v, const std::string& field, Problems* problems) {
  if (!(std::isfinite(v) && v > 0)) problems->emplace_back(field, "must be positive" + Got(v));
}
void CheckNotNegative(double v, const std::string& field, Problems* problems) {
  if (!(std::isfinite(v) && v >= 0)) problems->emplace_back(field, "must not be negative" + Got(v));
}
void CheckPerAxle(const std::vector<double>& v, size_t axles, const std::string& field, bool positive,
                  Problems* problems) {
  if (v.size() != axles) {
    problems->emplace_back(field, "expected " + std::to_string(axles) + " values (one per axle), got " +
                                      std::to_string(v.size()));
    return;
  }
  for (size_t k = 0; k < v.size(); ++k) {
    const std::string f = field + "[" + std::to_string(k) + "]";
    positive ? CheckPositive(v[k], f, problems) : CheckNotNegative(v[k], f, problems);
  }
}

std::unique_ptr<Vehicle> MakeRigidTruck(const VehicleConfig& c, const BridgeConfig& b, const NewmarkParameters& nm) {
  return std::make_unique<RigidTruckVehicle>(c, b, nm);
}

void RigidTruckAxles(const VehicleConfig& c, std::vector<double>* offsets, std::vector<double>* forces,
                     std::vector<double>* track_widths) {
  const RigidTruckParameters& t = *c.get<RigidTruckParameters>();
  *offsets = t.axle_offsets;
  forces->clear();
  for (double m : t.axle_mass) forces->push_back(m * kGravity);
  track_widths->assign(t.axle_offsets.size(), t.track_width);
}

namespace {
bool Undamped(const RigidTruckParameters& t) {
  for (size_t k = 0; k < t.axle_mass.size(); ++k)
    if (t.tire_damper(k) != 0.0 || t.suspension_damper(k) != 0.0) return false;
  return true;
}
}  // namespace

// The paper's unit has a tangent-linear model without dampers; axle hop has
// one with or without (rigid_truck.h).
bool RigidTruckTangent(const VehicleConfig& c) { return c.axle_hop || Undamped(*c.get<RigidTruckParameters>()); }

void ValidateRigidTruck(const VehicleConfig& c, int axles, Problems* problems) {
  const RigidTruckParameters& t = *c.get<RigidTruckParameters>();
  ValidateRigidBody(t, "", axles, true, problems);
  if (t.body_mass)
    problems->emplace_back("body_mass", "a rigid truck's body mass is its axle loads minus the unsprung masses");
}

void ValidateRigidBody(const RigidTruckParameters& t, const std::string& prefix, int axles, bool front_at_zero,
                       Problems* problems) {
  const size_t n = t.axle_mass.size();
  const int max_axles = RigidTruckVehicle::kMaxAxles;
  if (axles > 0 && static_cast<int>(n) != axles) {
    problems->emplace_back(prefix + "axle_mass",
                           "expected " + std::to_string(axles) + " axles, got " + std::to_string(n));
    return;
  }
  if (n < 1 || static_cast<int>(n) > max_axles || (front_at_zero && n < 2)) {
    problems->emplace_back(prefix + "axle_mass", std::string("a rigid body has ") + (front_at_zero ? "2" : "1") +
                                                     " to " + std::to_string(max_axles) + " axles, got " +
                                                     std::to_string(n));
    return;
  }
  if (t.axle_offsets.size() != n) {
    problems->emplace_back(prefix + "axle_offsets", "expected " + std::to_string(n) +
                                                        " offsets (one per axle), got " +
                                                        std::to_string(t.axle_offsets.size()));
    return;
  }
  if (front_at_zero && t.axle_offsets[0] != 0.0)
    problems->emplace_back(prefix + "axle_offsets[0]", "the front axle's offset must be 0");
  if (!(std::isfinite(t.axle_offsets[0]) && t.axle_offsets[0] >= 0))
    problems->emplace_back(prefix + "axle_offsets[0]", "must not be negative" + Got(t.axle_offsets[0]));
  for (size_t k = 1; k < n; ++k)
    if (!(std::isfinite(t.axle_offsets[k]) && t.axle_offsets[k] > t.axle_offsets[k - 1]))
      problems->emplace_back(prefix + "axle_offsets[" + std::to_string(k) + "]",
                             "axle offsets must increase strictly (front axle first)" + Got(t.axle_offsets[k]));
  CheckPerAxle(t.axle_mass, n, prefix + "axle_mass", true, problems);
  CheckPerAxle(t.unsprung_mass, n, prefix + "unsprung_mass", true, problems);
  CheckPerAxle(t.tire_stiffness, n, prefix + "tire_stiffness", true, problems);
  CheckPerAxle(t.suspension_stiffness, n, prefix + "suspension_stiffness", true, problems);
  if (t.unsprung_mass.size() == n)
    for (size_t k = 0; k < n; ++k)
      if (!(t.unsprung_mass[k] < t.axle_mass[k]))
        problems->emplace_back(prefix + "unsprung_mass[" + std::to_string(k) + "]",
                               "must be smaller than axle_mass of axle " + std::to_string(k + 1));
  if (!(t.interleaf_friction >= 0 && t.interleaf_friction < 1))
    problems->emplace_back(prefix + "interleaf_friction", "must be in [0, 1)" + Got(t.interleaf_friction));
  if (!t.interleaf_friction_per_axle.empty()) {
    CheckPerAxle(t.interleaf_friction_per_axle, n, prefix + "interleaf_friction", false, problems);
    for (size_t k = 0; k < t.interleaf_friction_per_axle.size(); ++k)
      if (!(t.interleaf_friction_per_axle[k] < 1))
        problems->emplace_back(prefix + "interleaf_friction[" + std::to_string(k) + "]",
                               "must be in [0, 1)" + Got(t.interleaf_friction_per_axle[k]));
  }
  if (!t.tire_damping.empty()) CheckPerAxle(t.tire_damping, n, prefix + "tire_damping", false, problems);
  if (!t.suspension_damping.empty())
    CheckPerAxle(t.suspension_damping, n, prefix + "suspension_damping", false, problems);
  CheckPositive(t.track_width, prefix + "track_width", problems);
  if (t.radius_of_gyration_pitch)
    CheckPositive(*t.radius_of_gyration_pitch, prefix + "radius_of_gyration.pitch", problems);
  if (t.radius_of_gyration_roll)
    CheckPositive(*t.radius_of_gyration_roll, prefix + "radius_of_gyration.roll", problems);
}

std::unique_ptr<Vehicle> MakeTractorSemitrailer(const VehicleConfig& c, const BridgeConfig& b,
                                                const NewmarkParameters& nm) {
  return std::make_unique<TractorSemitrailerVehicle>(c, b, nm);
}

void TractorSemitrailerAxles(const VehicleConfig& c, std::vector<double>* offsets, std::vector<double>* forces,
                             std::vector<double>* track_widths) {
  const TractorSemitrailerParameters& ts = *c.get<TractorSemitrailerParameters>();
  offsets->clear();
  forces->clear();
  track_widths->clear();
  for (const RigidTruckParameters* b : {&ts.tractor, &ts.trailer})
    for (size_t k = 0; k < b->axle_offsets.size(); ++k) {
      offsets->push_back(b->axle_offsets[k]);
      forces->push_back(b->axle_mass[k] * kGravity);
      track_widths->push_back(b->track_width);
    }
}

bool TractorSemitrailerTangent(const VehicleConfig& c) {
  const TractorSemitrailerParameters& ts = *c.get<TractorSemitrailerParameters>();
  return c.axle_hop || (Undamped(ts.tractor) && Undamped(ts.trailer));
}

void ValidateTractorSemitrailer(const VehicleConfig& c, Problems* problems) {
  const TractorSemitrailerParameters& ts = *c.get<TractorSemitrailerParameters>();
  const size_t before = problems->size();
  ValidateRigidBody(ts.tractor, "tractor.", 0, true, problems);
  ValidateRigidBody(ts.trailer, "trailer.", 0, false, problems);
  if (problems->size() > before) return;
  const size_t nt = ts.tractor.axle_mass.size(), ns = ts.trailer.axle_mass.size();
  if (static_cast<int>(nt + ns) > RigidTruckVehicle::kMaxAxles)
    problems->emplace_back("trailer.axle_mass", "tractor and trailer have " + std::to_string(nt + ns) +
                                                    " axles; at most " +
                                                    std::to_string(RigidTruckVehicle::kMaxAxles));
  if (!(std::isfinite(ts.kingpin) && ts.kingpin > 0 && ts.kingpin < ts.trailer.axle_offsets.front()))
    problems->emplace_back("kingpin", "must lie behind the tractor's front axle and ahead of the trailer's first axle" +
                                          Got(ts.kingpin));
  CheckPositive(ts.kingpin_height, "kingpin_height", problems);
  CheckPositive(ts.tractor.cg_height, "tractor.cg_height", problems);
  CheckPositive(ts.trailer.cg_height, "trailer.cg_height", problems);
  if (ts.trailer.body_mass)
    problems->emplace_back("trailer.body_mass", "follows from the trailer's axle loads and the kingpin load");
  double share = 0;
  for (size_t k = 0; k < nt; ++k) share += ts.tractor.axle_mass[k] - ts.tractor.unsprung_mass[k];
  if (ts.tractor.body_mass &&
      !(std::isfinite(*ts.tractor.body_mass) && *ts.tractor.body_mass > 0 && *ts.tractor.body_mass < share))
    problems->emplace_back("tractor.body_mass",
                           "must be positive and smaller than the sprung load on the tractor's axles (" +
                               Num(share) + " kg), so that the kingpin carries a load" +
                               Got(*ts.tractor.body_mass));
}

}  // namespace vehicles

const std::vector<VehicleModelInfo>& VehicleModels() {
  using namespace vehicles;
  static const std::vector<VehicleModelInfo> kModels = {
      {"moving_force", IndexOf<MovingForceParameters>(), &Always, &MakeMovingForce, &MovingForceAxles,
       &ValidateMovingForce},
      {"sprung_mass", IndexOf<SprungMassParameters>(), &Never, &MakeSprungMass, &SprungMassAxles,
       &ValidateSprungMass},
      {"two_axle_3d", IndexOf<RigidTruckParameters>(), &RigidTruckTangent, &MakeRigidTruck, &RigidTruckAxles,
       &ValidateTwoAxle},
      {"rigid_truck_3d", IndexOf<RigidTruckParameters>(), &RigidTruckTangent, &MakeRigidTruck, &RigidTruckAxles,
       &ValidateAnyAxles},
      {"tractor_semitrailer_3d", IndexOf<TractorSemitrailerParameters>(), &TractorSemitrailerTangent,
       &MakeTractorSemitrailer, &TractorSemitrailerAxles, &ValidateTractorSemitrailer},
  };
  return kModels;
}

const VehicleModelInfo* FindVehicleModel(const std::string& name) {
  for (const VehicleModelInfo& m : VehicleModels())
    if (name == m.name) return &m;
  return nullptr;
}

const VehicleModelInfo& VehicleModelOf(const VehicleConfig& vehicle) {
  const VehicleModelInfo* m = FindVehicleModel(vehicle.model);
  if (!m) {
    std::string names;
    for (const VehicleModelInfo& k : VehicleModels()) names += (names.empty() ? "" : ", ") + std::string(k.name);
    throw InputError("vehicle model '" + vehicle.model + "' is not one of " + names);
  }
  if (vehicle.parameters.index() != m->parameters_index)
    throw InputError("vehicle model '" + vehicle.model + "' is given another model's parameters");
  return *m;
}

std::unique_ptr<Vehicle> MakeVehicle(const VehicleConfig& c, const BridgeConfig& b, const NewmarkParameters& nm) {
  return VehicleModelOf(c).make(c, b, nm);
}

}  // namespace brvean
