// The `vehicles` section: one reader per vehicle model (its keys and how they
// fill the model's parameter struct), the keys every vehicle has, and the
// lane. See sections.h. Adding a model: an entry in kReaders (and the model
// in the library's registry, vehicle.h).
#include <algorithm>
#include <functional>

#include "brvean/vehicle.h"
#include "config/sections.h"

namespace brvean {
namespace {

const Range kMass = Between(1, 2e5, "SI units expected (kg)");
const Range kStiffness = Between(1e2, 1e10, "SI units expected (N/m)");

// The per-axle masses and springs of n axles (one value applies to every
// axle), each unsprung mass below its axle's mass.
void ReadAxleUnits(const MapReader& r, size_t n, RigidTruckParameters* t) {
  t->axle_mass = r.per_item("axle_mass", n, kMass, "axle");
  t->unsprung_mass = r.per_item("unsprung_mass", n, kMass, "axle");
  for (size_t a = 0; a < n; ++a)
    if (t->unsprung_mass[a] >= t->axle_mass[a])
      r.fail("unsprung_mass", "must be smaller than axle_mass of axle " + std::to_string(a + 1));
  t->tire_stiffness = r.per_item("tire_stiffness", n, kStiffness, "axle");
  t->suspension_stiffness = r.per_item("suspension_stiffness", n, kStiffness, "axle");
}

// The optional dampers (per axle) and radii of gyration.
void ReadDampersAndGyration(const MapReader& r, size_t n, RigidTruckParameters* t) {
  const Range damping = Between(0, 1e7, "N s/m per axle");
  if (r.has("tire_damping")) t->tire_damping = r.per_item("tire_damping", n, damping, "axle");
  if (r.has("suspension_damping")) t->suspension_damping = r.per_item("suspension_damping", n, damping, "axle");
  if (r.has("radius_of_gyration")) {
    const MapReader g = r.map("radius_of_gyration", {"pitch", "roll"});
    t->radius_of_gyration_pitch = g.optional_number("pitch", Between(1e-3, 50, "m"));
    t->radius_of_gyration_roll = g.optional_number("roll", Between(1e-3, 50, "m"));
  }
}

void ReadTwoAxle(const MapReader& r, VehicleConfig* v) {
  RigidTruckParameters t;
  const double spacing = r.number("axle_spacing", Between(0.1, 50, "SI units expected (m)"));
  t.axle_offsets = {0.0, spacing};
  t.track_width = r.number("track_width", Between(0.1, 10, "SI units expected (m)"));
  ReadAxleUnits(r, 2, &t);
  t.interleaf_friction = r.number("interleaf_friction", {0.0, 1.0, false, true, ""}, 0.0);
  ReadDampersAndGyration(r, 2, &t);
  t.cg_height = r.number("cg_height", Between(0.1, 5, "m above the road"), 1.5);
  v->parameters = t;
}

const std::vector<std::string> kBodyKeys = {"track_width",        "axle_offsets",         "axle_mass",
                                            "unsprung_mass",      "tire_stiffness",       "suspension_stiffness",
                                            "interleaf_friction", "radius_of_gyration",   "cg_height",
                                            "tire_damping",       "suspension_damping"};

// One rigid body on N axles at axle_offsets (front_at_zero: the first is 0);
// per-axle lists (one value applies to every axle); interleaf_friction and
// the dampers one value or one per axle.
RigidTruckParameters ReadRigidBody(const MapReader& r, bool front_at_zero, double cg_height) {
  RigidTruckParameters t;
  t.axle_offsets = r.list("axle_offsets", Between(0, 50, "m behind the front axle"));
  const size_t n = t.axle_offsets.size();
  if (n < (front_at_zero ? 2u : 1u) || n > 8)
    r.fail("axle_offsets", std::string("expected ") + (front_at_zero ? "2" : "1") + " to 8 axles, got " +
                               std::to_string(n));
  if (front_at_zero && t.axle_offsets.front() != 0.0) r.fail("axle_offsets", "the first offset (front axle) must be 0");
  for (size_t k = 1; k < n; ++k)
    if (!(t.axle_offsets[k] > t.axle_offsets[k - 1]))
      r.fail("axle_offsets", "offsets must increase strictly (front axle first)");
  t.track_width = r.number("track_width", Between(0.1, 10, "SI units expected (m)"));
  ReadAxleUnits(r, n, &t);
  const Range mu{0.0, 1.0, false, true, ""};
  if (r.has("interleaf_friction") && r.get("interleaf_friction").IsSequence()) {
    t.interleaf_friction_per_axle = r.per_item("interleaf_friction", n, mu, "axle");
    t.interleaf_friction = t.interleaf_friction_per_axle.front();
  } else {
    t.interleaf_friction = r.number("interleaf_friction", mu, 0.0);
  }
  ReadDampersAndGyration(r, n, &t);
  t.cg_height = r.number("cg_height", Between(0.1, 5, "m above the road"), cg_height);
  return t;
}

// rigid_truck_3d: N axles (2..8).
void ReadRigidTruck(const MapReader& r, VehicleConfig* v) { v->parameters = ReadRigidBody(r, true, 1.5); }

// tractor_semitrailer_3d: the tractor's and the trailer's bodies (offsets
// behind the tractor's front axle), the kingpin. Default heights of the
// centres of gravity: tractor 1.1 m, laden trailer 1.9 m (assumptions:
// typical of a laden 3S2 with a 1.2 m fifth wheel).
void ReadTractorSemitrailer(const MapReader& r, VehicleConfig* v) {
  TractorSemitrailerParameters ts;
  std::vector<std::string> tractor_keys = kBodyKeys;
  tractor_keys.push_back("body_mass");
  ts.tractor = ReadRigidBody(r.map("tractor", tractor_keys), true, 1.1);
  ts.tractor.body_mass = r.map("tractor", tractor_keys).optional_number("body_mass", kMass);
  ts.trailer = ReadRigidBody(r.map("trailer", kBodyKeys), false, 1.9);
  ts.kingpin = r.number("kingpin", Between(0, 50, "m behind the tractor's front axle"));
  if (!(ts.kingpin > 0 && ts.kingpin < ts.trailer.axle_offsets.front()))
    r.fail("kingpin", "must lie behind the tractor's front axle and ahead of the trailer's first axle (at " +
                          FormatNumber(ts.trailer.axle_offsets.front()) + " m)");
  if (ts.tractor.axle_offsets.size() + ts.trailer.axle_offsets.size() > 8)
    r.fail("trailer", "tractor and trailer have more than 8 axles together");
  ts.kingpin_height = r.number("kingpin_height", Between(0.1, 5, "m above the road"), 1.2);
  v->parameters = ts;
}

void ReadMovingForce(const MapReader& r, VehicleConfig* v) {
  MovingForceParameters m;
  m.axle_offsets = r.list("axle_offsets", Between(0, 200, "m behind the front axle"));
  if (m.axle_offsets.front() != 0.0) r.fail("axle_offsets", "the first offset (front axle) must be 0");
  for (size_t k = 1; k < m.axle_offsets.size(); ++k)
    if (m.axle_offsets[k] < m.axle_offsets[k - 1]) r.fail("axle_offsets", "offsets must not decrease (front axle first)");
  m.axle_load = r.per_item("axle_load", m.axle_offsets.size(), Between(1e-9, 1e7, "SI units expected (N)"), "axle");
  m.track_width = r.number("track_width", Between(0, 10, "SI units expected (m)"), 0.0);
  v->parameters = m;
}

void ReadSprungMass(const MapReader& r, VehicleConfig* v) {
  SprungMassParameters s;
  s.mass = r.number("mass", kMass);
  s.stiffness = r.number("stiffness", kStiffness);
  s.damping = r.number("damping", Between(0, 1e9, "N s/m"), 0.0);
  v->parameters = s;
}

struct ModelReader {
  const char* name;
  std::vector<std::string> keys;  // besides the keys every vehicle has
  void (*read)(const MapReader&, VehicleConfig*);
  double track_width(const VehicleConfig& v) const {
    if (const auto* t = v.get<RigidTruckParameters>()) return t->track_width;
    if (const auto* m = v.get<MovingForceParameters>()) return m->track_width;
    if (const auto* ts = v.get<TractorSemitrailerParameters>())
      return std::max(ts->tractor.track_width, ts->trailer.track_width);
    return 0.0;
  }
};

const std::vector<ModelReader>& Readers() {
  static const std::vector<ModelReader> kReaders = {
      {"two_axle_3d",
       {"track_width", "axle_spacing", "axle_mass", "unsprung_mass", "tire_stiffness", "suspension_stiffness",
        "interleaf_friction", "radius_of_gyration", "cg_height", "tire_damping", "suspension_damping"},
       &ReadTwoAxle},
      {"rigid_truck_3d", kBodyKeys, &ReadRigidTruck},
      {"tractor_semitrailer_3d", {"tractor", "trailer", "kingpin", "kingpin_height"}, &ReadTractorSemitrailer},
      {"moving_force", {"track_width", "axle_offsets", "axle_load"}, &ReadMovingForce},
      {"sprung_mass", {"mass", "stiffness", "damping"}, &ReadSprungMass},
  };
  return kReaders;
}

const std::vector<std::string> kCommonKeys = {"model",     "speed",        "entry_time",   "centreline_y",
                                              "direction", "acceleration", "speed_profile", "axle_hop"};

// speed_profile: [[x, speed], ...], front-axle x (m) and speed (m/s); the
// order and the speeds are the library's to judge (CheckSpeedProfile).
void ReadSpeedProfile(const MapReader& r, VehicleConfig* v) {
  if (r.has("speed")) r.fail("speed", "not with speed_profile (the profile gives the speed)");
  if (r.has("acceleration")) r.fail("acceleration", "not with speed_profile (the profile gives the speed)");
  const YAML::Node list = r.get("speed_profile");
  const std::string path = r.path("speed_profile");
  if (!list.IsSequence() || list.size() < 2)
    r.fail("speed_profile", "expected a list of at least two [x, speed] pairs, e.g. [[0.0, 20.0], [25.0, 15.0]]");
  for (size_t k = 0; k < list.size(); ++k) {
    const std::string at = path + "[" + std::to_string(k) + "]";
    if (!list[k].IsSequence() || list[k].size() != 2) Fail(r.ctx(), list[k], at, "expected [x, speed] (m, m/s)");
    v->speed_profile_x.push_back(ToNumber(r.ctx(), list[k][0], at + "[0]", Between(-1e6, 1e6, "m")));
    v->speed_profile_v.push_back(ToNumber(r.ctx(), list[k][1], at + "[1]", Between(0, 150, "m/s")));
  }
  v->speed = v->speed_profile_v.front();  // the estimators' starting value; the run follows the profile
}

}  // namespace

void ParseVehicle(const Context& ctx, const YAML::Node& node, const std::string& path, const BridgeConfig& bridge,
                  VehicleConfig* v) {
  std::vector<std::string> all = kCommonKeys, names;
  for (const ModelReader& m : Readers()) {
    names.push_back(m.name);
    for (const auto& k : m.keys)
      if (std::find(all.begin(), all.end(), k) == all.end()) all.push_back(k);
  }
  std::sort(names.begin(), names.end());
  const MapReader probe(ctx, node, path, all);
  const std::string model = probe.choice("model", names);
  const ModelReader& reader = *std::find_if(Readers().begin(), Readers().end(),
                                            [&](const ModelReader& m) { return model == m.name; });
  std::vector<std::string> allowed = kCommonKeys;
  allowed.insert(allowed.end(), reader.keys.begin(), reader.keys.end());
  RefuseKeysOutside(ctx, node, path, allowed, "not used by vehicle model " + model, true);
  const MapReader r(ctx, node, path, allowed);
  v->model = model;
  if (r.has("speed_profile")) {
    ReadSpeedProfile(r, v);
  } else {
    v->speed = r.number("speed", {0.0, 150.0, true, false, "m/s expected (e.g. 10 for 36 km/h)"});
    v->acceleration =
        r.number("acceleration", Between(-10, 10, "m/s^2 along the direction of travel (braking < 0)"), 0.0);
  }
  v->entry_time = r.number("entry_time", Between(0, 1e5, "s"), 0.0);
  v->direction = r.choice("direction", {"forward", "backward"}, "forward") == "backward" ? Direction::kBackward
                                                                                       : Direction::kForward;
  reader.read(r, v);
  if (r.has("axle_hop")) {
    if (model != "two_axle_3d" && model != "rigid_truck_3d" && model != "tractor_semitrailer_3d")
      r.fail("axle_hop", "needs a rigid-body truck (two_axle_3d, rigid_truck_3d, tractor_semitrailer_3d)");
    v->axle_hop = r.boolean("axle_hop", false);
  }
  const double track = reader.track_width(*v);
  if (bridge.type == BridgeType::kSlabOnGirder) {
    const double cy = r.number("centreline_y", Between(0, bridge.width, "on the deck: 0 <= y <= width"), bridge.width / 2);
    v->centreline_y = cy;
    if (cy - track / 2 < 0 || cy + track / 2 > bridge.width)
      r.fail(r.has("centreline_y") ? "centreline_y" : "track_width",
             "wheels at y = " + FormatNumber(cy - track / 2) + " and " + FormatNumber(cy + track / 2) +
                 " are off the deck (width " + FormatNumber(bridge.width) + ")");
  } else if (r.has("centreline_y")) {
    r.fail("centreline_y", "not used on a beam bridge (every wheel acts on the beam axis)");
  }
}

std::string VehicleYamlField(const VehicleConfig& vehicle, const std::string& field) {
  if (vehicle.model == "two_axle_3d" && field.rfind("axle_offsets", 0) == 0) return "axle_spacing";
  return field;
}

}  // namespace brvean
