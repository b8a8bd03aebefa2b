// Validation of the config structs. See validation.h.
#include "brvean/validation.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "brvean/bridge_model.h"
#include "brvean/errors.h"
#include "brvean/trajectory.h"
#include "brvean/vehicle.h"

namespace brvean {
namespace {

std::string Num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

class Checker {
 public:
  explicit Checker(std::vector<ConfigProblem>* out) : out_(out) {}
  void fail(const std::string& path, const std::string& what) { out_->push_back({path, what}); }
  void positive(double v, const std::string& path) {
    if (!(std::isfinite(v) && v > 0)) fail(path, "must be positive (got " + Num(v) + ")");
  }
  void not_negative(double v, const std::string& path) {
    if (!(std::isfinite(v) && v >= 0)) fail(path, "must not be negative (got " + Num(v) + ")");
  }
  void finite(double v, const std::string& path) {
    if (!std::isfinite(v)) fail(path, "must be a finite number (got " + Num(v) + ")");
  }
  // One value per girder, each checked.
  void per_girder(const std::vector<double>& v, size_t n, const std::string& path, bool positive_values) {
    if (v.size() != n) {
      fail(path, "expected " + std::to_string(n) + " values (one per girder), got " + std::to_string(v.size()));
      return;
    }
    for (size_t k = 0; k < n; ++k) {
      const std::string p = path + "[" + std::to_string(k) + "]";
      positive_values ? positive(v[k], p) : not_negative(v[k], p);
    }
  }
  bool ok() const { return out_->empty(); }

 private:
  std::vector<ConfigProblem>* out_;
};

void CheckGirders(const BridgeConfig& b, Checker& c) {
  const GirderConfig& g = b.girders;
  const size_t n = g.count();
  if (n == 0) {
    c.fail("bridge.girders.y", "a slab-on-girder deck needs at least one girder");
    return;
  }
  for (size_t k = 0; k < n; ++k) {
    const std::string p = "bridge.girders.y[" + std::to_string(k) + "]";
    if (!(g.y[k] >= 0 && g.y[k] <= b.width)) c.fail(p, "girder lines must lie on the deck (0 <= y <= width)");
    if (k > 0 && !(g.y[k] > g.y[k - 1])) c.fail(p, "girder positions must be strictly increasing");
  }
  // Signed: negative is an upstand above the mid-plane (a parapet, a kerb).
  if (g.eccentricity.size() != n)
    c.fail("bridge.girders.eccentricity",
           "expected " + std::to_string(n) + " values (one per girder), got " + std::to_string(g.eccentricity.size()));
  else
    for (size_t k = 0; k < n; ++k) c.finite(g.eccentricity[k], "bridge.girders.eccentricity[" + std::to_string(k) + "]");
  c.per_girder(g.area, n, "bridge.girders.area", true);
  c.per_girder(g.inertia, n, "bridge.girders.inertia", true);
  c.per_girder(g.inertia_lateral, n, "bridge.girders.inertia_lateral", true);
  c.per_girder(g.youngs_modulus, n, "bridge.girders.youngs_modulus", true);
  c.per_girder(g.density, n, "bridge.girders.density", true);
  c.per_girder(g.bottom_fibre, n, "bridge.girders.bottom_fibre", false);
  if (!g.shear_modulus.empty()) c.per_girder(g.shear_modulus, n, "bridge.girders.shear_modulus", true);
  if (g.torsion_ratio.empty() == g.torsion_constant.empty())
    c.fail("bridge.girders.torsion_ratio", "give torsion_ratio or torsion_constant (one of them)");
  else if (!g.torsion_ratio.empty())
    c.per_girder(g.torsion_ratio, n, "bridge.girders.torsion_ratio", true);
  else
    c.per_girder(g.torsion_constant, n, "bridge.girders.torsion_constant", true);
}

// bearings.rotational_stiffness: one value, one per support line, or (decks)
// one list per line with one value per girder; each >= 0 (0: pinned) or +inf
// (clamped).
void CheckRotationalRestraint(const BridgeConfig& b, size_t lines, Checker& c) {
  const std::string p = "bridge.bearings.rotational_stiffness";
  auto value = [&](double k, const std::string& at) {
    if (!(k >= 0))
      c.fail(at, "must be a rotational stiffness >= 0 (N m/rad; 0 pinned, .inf clamped), got " + Num(k));
  };
  const auto& list = b.rotational_stiffness;
  if (!list.empty() && list.size() != 1 && list.size() != lines)
    c.fail(p, "one value, or one per support line (" + std::to_string(lines) + "), got " + std::to_string(list.size()));
  for (size_t k = 0; k < list.size(); ++k) value(list[k], p + "[" + std::to_string(k) + "]");
  if (b.rotational_stiffness_per_girder.empty()) return;
  if (b.type != BridgeType::kSlabOnGirder) c.fail(p, "one value per girder needs a slab_on_girder deck");
  if (!list.empty()) c.fail(p, "give one value, one per support line, or one list per support line, not two");
  if (b.rotational_stiffness_per_girder.size() != lines)
    c.fail(p, "one list per support line (" + std::to_string(lines) + "), got " +
                  std::to_string(b.rotational_stiffness_per_girder.size()));
  for (size_t k = 0; k < b.rotational_stiffness_per_girder.size(); ++k) {
    const auto& line = b.rotational_stiffness_per_girder[k];
    const std::string at = p + "[" + std::to_string(k) + "]";
    if (line.size() != b.girders.count())
      c.fail(at, "one value per girder (" + std::to_string(b.girders.count()) + "), got " + std::to_string(line.size()));
    for (size_t g = 0; g < line.size(); ++g) value(line[g], at + "[" + std::to_string(g) + "]");
  }
}

// Spans, continuity, bearings, segments, skew and diaphragms.
void CheckSpansAndBearings(const BridgeConfig& b, Checker& c) {
  double sum = 0;
  for (size_t k = 0; k < b.spans.size(); ++k) {
    c.positive(b.spans[k], "bridge.spans[" + std::to_string(k) + "]");
    sum += b.spans[k];
  }
  if (!b.spans.empty() && std::isfinite(sum) && !(std::abs(sum - b.span) <= 1e-9 * sum))
    c.fail("bridge.span", "must be the sum of bridge.spans (" + Num(sum) + "), got " + Num(b.span));
  const BridgeExtent extent = b.extent();
  const size_t lines = extent.supports().size();
  if (!b.bearing_stiffness.empty() && b.bearing_stiffness.size() != 1 && b.bearing_stiffness.size() != lines)
    c.fail("bridge.bearings.stiffness", "one value, or one per support line (" + std::to_string(lines) + "), got " +
                                            std::to_string(b.bearing_stiffness.size()));
  for (size_t k = 0; k < b.bearing_stiffness.size(); ++k)
    if (!(b.bearing_stiffness[k] > 0 && std::isfinite(b.bearing_stiffness[k])))
      c.fail("bridge.bearings.stiffness[" + std::to_string(k) + "]", "must be a positive stiffness (N/m)");
  const double length = extent.length();
  // Overhangs: cantilever ends, each at most as long as the span it leans on.
  const std::vector<double> spans = b.spans.empty() ? std::vector<double>{b.span} : b.spans;
  if (!(std::isfinite(b.overhang_left) && b.overhang_left >= 0 && b.overhang_left <= spans.front()))
    c.fail("bridge.overhangs[0]", "must be in [0, " + Num(spans.front()) + "] m (at most the first span)");
  if (!(std::isfinite(b.overhang_right) && b.overhang_right >= 0 && b.overhang_right <= spans.back()))
    c.fail("bridge.overhangs[1]", "must be in [0, " + Num(spans.back()) + "] m (at most the last span)");
  for (size_t k = 0; k < b.segments.size(); ++k) {
    const auto& seg = b.segments[k];
    const std::string p = "bridge.segments[" + std::to_string(k) + "]";
    if (!(seg.from >= extent.start() && seg.from < seg.to && seg.to <= extent.end()))
      c.fail(p, "needs " + Num(extent.start()) + " <= from < to <= " + Num(extent.end()) + " (got from " + Num(seg.from) +
                    ", to " + Num(seg.to) + ")");
    if (!(seg.stiffness_factor > 0 && seg.stiffness_factor <= 10))
      c.fail(p + ".stiffness_factor", "must be in (0, 10] (a multiplier of EI, e.g. 0.8 for a 20% loss)");
    if (!(seg.mass_factor > 0 && seg.mass_factor <= 10))
      c.fail(p + ".mass_factor", "must be in (0, 10] (a multiplier of the mass, e.g. 1.1 for 10% more)");
  }
  const bool deck = b.type == BridgeType::kSlabOnGirder;
  if (!std::isfinite(b.skew) || std::abs(b.skew) > 60)
    c.fail("bridge.skew", "out of range: |skew| <= 60 degrees (got " + Num(b.skew) + ")");
  if (!deck && b.skew != 0) c.fail("bridge.skew", "a skew needs a slab_on_girder deck");
  if (!deck && b.support_twist_free) c.fail("bridge.support_twist", "a slab_on_girder deck's option");
  if (!b.bearing_stiffness_per_girder.empty()) {
    if (!deck) c.fail("bridge.bearings.stiffness", "one value per girder needs a slab_on_girder deck");
    if (!b.bearing_stiffness.empty())
      c.fail("bridge.bearings.stiffness", "give one value, one per support line, or one list per support line, not two");
    if (b.bearing_stiffness_per_girder.size() != lines)
      c.fail("bridge.bearings.stiffness", "one list per support line (" + std::to_string(lines) + "), got " +
                                              std::to_string(b.bearing_stiffness_per_girder.size()));
    for (size_t k = 0; k < b.bearing_stiffness_per_girder.size(); ++k) {
      const auto& line = b.bearing_stiffness_per_girder[k];
      const std::string p = "bridge.bearings.stiffness[" + std::to_string(k) + "]";
      if (deck && line.size() != b.girders.count())
        c.fail(p, "one bearing per girder (" + std::to_string(b.girders.count()) + "), got " + std::to_string(line.size()));
      for (size_t g = 0; g < line.size(); ++g)
        if (!(line[g] > 0 && std::isfinite(line[g])))
          c.fail(p + "[" + std::to_string(g) + "]", "must be a positive stiffness (N/m)");
    }
  }
  CheckRotationalRestraint(b, lines, c);
  if (deck && b.has_bearings() && b.girders.count() < 2)
    c.fail("bridge.bearings", "a deck on bearings needs at least two girders (one bearing line cannot resist roll)");
  for (size_t k = 0; k < b.diaphragms.size(); ++k) {
    const auto& d = b.diaphragms[k];
    const std::string p = "bridge.diaphragms[" + std::to_string(k) + "]";
    if (!deck) {
      c.fail("bridge.diaphragms", "diaphragms need a slab_on_girder deck");
      break;
    }
    if (!(d.x >= 0 && d.x <= length)) c.fail(p + ".x", "on the bridge: 0 <= x <= " + Num(length));
    for (const auto& [v, name] : {std::pair{d.area, "area"}, {d.inertia, "inertia"}, {d.inertia_lateral, "inertia_lateral"},
                                  {d.youngs_modulus, "youngs_modulus"}, {d.density, "density"}})
      if (!(v > 0 && std::isfinite(v))) c.fail(p + "." + name, "must be positive");
    if (!(d.eccentricity >= 0 && std::isfinite(d.eccentricity))) c.fail(p + ".eccentricity", "must be >= 0 (m)");
    if (!(d.shear_modulus >= 0 && std::isfinite(d.shear_modulus))) c.fail(p + ".shear_modulus", "must be positive");
    if (!(d.torsion_constant > 0 || d.torsion_ratio > 0) || !std::isfinite(d.torsion_constant + d.torsion_ratio))
      c.fail(p, "needs a positive torsion_ratio or torsion_constant");
  }
}

void CheckBridge(const BridgeConfig& b, Checker& c) {
  c.positive(b.span, "bridge.span");
  CheckSpansAndBearings(b, c);
  if (b.mesh_longitudinal < 1) c.fail("bridge.mesh_longitudinal", "must be at least 1");
  if (!(b.damping.ratio >= 0 && b.damping.ratio < 1)) c.fail("bridge.damping.ratio", "must be in [0, 1)");
  if (b.damping.modes[0] < 1 || b.damping.modes[1] < 1 || b.damping.modes[0] == b.damping.modes[1])
    c.fail("bridge.damping.modes", "two different mode numbers, 1-based");
  if (b.type == BridgeType::kBeam) {
    c.positive(b.flexural_rigidity, "bridge.flexural_rigidity");
    c.positive(b.mass_per_length, "bridge.mass_per_length");
    c.not_negative(b.bottom_fibre, "bridge.bottom_fibre");
    return;
  }
  c.positive(b.width, "bridge.width");
  if (b.mesh_transverse < 1) c.fail("bridge.mesh_transverse", "must be at least 1");
  c.positive(b.deck.thickness, "bridge.deck.thickness");
  c.positive(b.deck.youngs_modulus, "bridge.deck.youngs_modulus");
  c.positive(b.deck.density, "bridge.deck.density");
  if (!(b.deck.poisson_ratio > -1 && b.deck.poisson_ratio < 0.5)) c.fail("bridge.deck.poisson_ratio", "must be in (-1, 0.5)");
  c.not_negative(b.added_mass, "bridge.added_mass");
  CheckGirders(b, c);
}

// Meshes that would not fit in memory, refused with an estimate. The lines
// are the model's own (output sections, gauges and deflection points add
// x lines; girders add y lines). Measured peak memory of assembly plus
// factorisation on Ma Tau Wai meshes (2000 x 10, 4000 x 10, 2000 x 20):
// 12.9, 13.0 and 15.8 kB per node, i.e. about 8.3 kB + 0.29 kB per node
// across; the estimate is 1.1 x that.
void CheckMeshMemory(const BridgeConfig& b, const OutputsConfig& outputs, Checker& c) {
  if (b.type != BridgeType::kSlabOnGirder || !(b.span > 0) || !(b.width > 0)) return;
  const double along = b.mesh_longitudinal + 1.0 + RequiredMeshLinesX(outputs).size();
  const double across = b.mesh_transverse + 1.0 + b.girders.count();
  const double nodes = along * across;
  const double bytes = nodes * (9.1e3 + 320 * across);
  if (bytes > kMaxFactorBytes) {
    char what[220];
    std::snprintf(what, sizeof what,
                  "a %d x %d mesh (with the outputs' and girders' lines) would need about %.0f GB for its "
                  "factorization (limit %.0f GB); use fewer elements",
                  b.mesh_longitudinal, b.mesh_transverse, bytes / 1e9, kMaxFactorBytes / 1e9);
    c.fail("bridge.mesh_longitudinal", what);
  }
}

void CheckOutputs(const BridgeConfig& b, const OutputsConfig& o, Checker& c) {
  const BridgeExtent extent = b.extent();
  const bool beam = b.type == BridgeType::kBeam;
  auto along = [&](double x, const std::string& path) {
    if (!(std::isfinite(x) && extent.contains(x)))
      c.fail(path, "on the bridge: " + Num(extent.start()) + " <= x <= " + Num(extent.end()));
  };
  // A point of a skewed deck lies between the first and the last support
  // line along its row: its centre-line X = x - (y - width/2) tan(skew) is.
  const double tan_skew = std::tan(b.skew * 3.14159265358979323846 / 180.0);
  auto on_skewed_deck = [&](double x, double y, const std::string& path) {
    if (b.skew == 0 || !std::isfinite(x + y)) return;
    const double xc = x - (y - b.width / 2) * tan_skew;
    if (!(xc >= extent.start() && xc <= extent.end()))
      c.fail(path, "(" + Num(x) + ", " + Num(y) + ") is off the skewed deck: at y = " + Num(y) + " it runs from x = " +
                       Num(extent.start() + (y - b.width / 2) * tan_skew) + " to " +
                       Num(extent.end() + (y - b.width / 2) * tan_skew));
  };
  auto named = [&](const std::string& name, const std::string& path) {
    if (name.empty()) c.fail(path, "every output needs a name");
  };
  for (size_t k = 0; k < o.sections.size(); ++k) {
    const std::string p = "outputs.sections[" + std::to_string(k) + "]";
    named(o.sections[k].name, p + ".name");
    along(o.sections[k].x, p + ".x");
    if (!beam) on_skewed_deck(o.sections[k].x, b.width / 2, p + ".x");
  }
  for (size_t k = 0; k < o.deflections.size(); ++k) {
    const std::string p = "outputs.deflections[" + std::to_string(k) + "]";
    named(o.deflections[k].name, p + ".name");
    along(o.deflections[k].x, p + ".x");
    if (!beam && !(o.deflections[k].y >= 0 && o.deflections[k].y <= b.width))
      c.fail(p + ".y", "on the deck: 0 <= y <= width");
    else if (!beam) on_skewed_deck(o.deflections[k].x, o.deflections[k].y, p + ".x");
  }
  for (size_t k = 0; k < o.gauges.size(); ++k) {
    const std::string p = "outputs.gauges[" + std::to_string(k) + "]";
    named(o.gauges[k].name, p + ".name");
    along(o.gauges[k].x, p + ".x");
    if (beam) {
      if (!(b.bottom_fibre > 0)) c.fail(p + ".x", "a strain gauge on a beam needs bridge.bottom_fibre > 0");
      continue;
    }
    if (o.gauges[k].girders.empty()) c.fail(p + ".girders", "a gauge averages at least one girder");
    for (int gi : o.gauges[k].girders)
      if (gi < 0 || static_cast<size_t>(gi) >= b.girders.count())
        c.fail(p + ".girders", "girder index " + std::to_string(gi) + " is not a girder of the deck (0-based)");
      else on_skewed_deck(o.gauges[k].x, b.girders.y[gi], p + ".x");
  }
  for (size_t k = 0; k < o.accelerations.size(); ++k) {
    const std::string p = "outputs.accelerations[" + std::to_string(k) + "]";
    named(o.accelerations[k].name, p + ".name");
    along(o.accelerations[k].x, p + ".x");
    if (!beam && !(o.accelerations[k].y >= 0 && o.accelerations[k].y <= b.width))
      c.fail(p + ".y", "on the deck: 0 <= y <= width");
    else if (!beam) on_skewed_deck(o.accelerations[k].x, o.accelerations[k].y, p + ".x");
  }
  for (size_t k = 0; k < o.shears.size(); ++k) {
    const std::string p = "outputs.shears[" + std::to_string(k) + "]";
    named(o.shears[k].name, p + ".name");
    along(o.shears[k].x, p + ".x");
    if (!beam) on_skewed_deck(o.shears[k].x, b.width / 2, p + ".x");
  }
  for (size_t k = 0; k < o.rotations.size(); ++k) {
    const std::string p = "outputs.rotations[" + std::to_string(k) + "]";
    named(o.rotations[k].name, p + ".name");
    along(o.rotations[k].x, p + ".x");
    if (!beam && !(o.rotations[k].y >= 0 && o.rotations[k].y <= b.width))
      c.fail(p + ".y", "on the deck: 0 <= y <= width");
    else if (!beam) on_skewed_deck(o.rotations[k].x, o.rotations[k].y, p + ".x");
  }
  const int lines = static_cast<int>(extent.supports().size());
  for (size_t k = 0; k < o.reactions.size(); ++k) {
    const std::string p = "outputs.reactions[" + std::to_string(k) + "]";
    named(o.reactions[k].name, p + ".name");
    if (o.reactions[k].support < 0 || o.reactions[k].support >= lines)
      c.fail(p + ".support", "the bridge has support lines 0 .. " + std::to_string(lines - 1) + " (0 at x = 0), got " +
                                 std::to_string(o.reactions[k].support));
  }
}

void CheckAnalysis(const AnalysisConfig& a, Checker& c) {
  c.positive(a.time_step, "analysis.time_step");
  if (!(a.newmark_beta > 0 && a.newmark_beta <= 0.5)) c.fail("analysis.newmark_beta", "must be in (0, 0.5]");
  if (!(a.newmark_gamma >= 0.5 && a.newmark_gamma <= 1)) c.fail("analysis.newmark_gamma", "must be in [0.5, 1]");
  if (!(a.coupling_tolerance > 0 && a.coupling_tolerance < 1))
    c.fail("analysis.coupling_tolerance", "must be in (0, 1)");
  if (a.coupling_max_iterations < 1) c.fail("analysis.coupling_max_iterations", "must be at least 1");
  if (a.modes < 1) c.fail("analysis.modes", "must be at least 1");
  c.not_negative(a.free_vibration, "analysis.free_vibration");
}

// A speed profile: knots in the order the vehicle reaches them, speeds in
// [0, 150] m/s, a zero only at the last knot (it stops there: a zero inside
// would end the run there too), and not with a constant acceleration.
void CheckSpeedProfile(const VehicleConfig& v, const std::string& p, Checker& c) {
  const std::vector<double>&x = v.speed_profile_x, &s = v.speed_profile_v;
  const std::string path = p + ".speed_profile";
  if (x.size() != s.size() || x.size() < 2) {
    c.fail(path, "expected at least two [x, speed] pairs (got " + std::to_string(std::min(x.size(), s.size())) + ")");
    return;
  }
  for (size_t k = 0; k < x.size(); ++k) {
    const std::string at = path + "[" + std::to_string(k) + "]";
    if (!std::isfinite(x[k])) c.fail(at, "x must be finite");
    if (!(s[k] >= 0 && s[k] <= 150)) c.fail(at, "speed must be in [0, 150] m/s (got " + Num(s[k]) + ")");
    else if (s[k] == 0 && k + 1 < x.size()) c.fail(at, "only the last speed may be 0 (where the vehicle stops)");
    if (k > 0 && !(v.sign() * (x[k] - x[k - 1]) > 0))
      c.fail(at, std::string("x must be ") + (v.sign() > 0 ? "ascending" : "descending") +
                     " (the order the vehicle reaches them, driving " + (v.sign() > 0 ? "forward" : "backward") + ")");
  }
  if (v.acceleration != 0.0) c.fail(p + ".acceleration", "not with a speed_profile (the profile gives the speed)");
}

void CheckVehicle(const Config& config, size_t index, Checker& c) {
  const VehicleConfig& v = config.vehicles[index];
  const std::string p = "vehicles[" + std::to_string(index) + "]";
  const VehicleModelInfo* model = FindVehicleModel(v.model);
  if (!model) {
    c.fail(p + ".model", "'" + v.model + "' is not a vehicle model");
    return;
  }
  if (v.parameters.index() != model->parameters_index) {
    c.fail(p + ".model", "the parameters are of another model than '" + v.model + "'");
    return;
  }
  if (v.axle_hop && v.model != "two_axle_3d" && v.model != "rigid_truck_3d" && v.model != "tractor_semitrailer_3d")
    c.fail(p + ".axle_hop", "needs a rigid-body truck (two_axle_3d, rigid_truck_3d, tractor_semitrailer_3d)");
  if (v.has_speed_profile()) {
    CheckSpeedProfile(v, p, c);
  } else {
    c.positive(v.speed, p + ".speed");
  }
  if (!(std::isfinite(v.acceleration) && std::abs(v.acceleration) <= 10))
    c.fail(p + ".acceleration", "must be in [-10, 10] m/s^2 (got " + Num(v.acceleration) + ")");
  if (const auto* t = v.get<RigidTruckParameters>(); t && !(t->cg_height > 0 && std::isfinite(t->cg_height)))
    c.fail(p + ".cg_height", "must be positive (m above the road)");
  // (A negative entry time is a vehicle already moving at t = 0, as the
  // kinematics estimate may find; the config file asks for >= 0.)
  c.finite(v.entry_time, p + ".entry_time");
  std::vector<std::pair<std::string, std::string>> own;
  model->validate(v, &own);
  for (const auto& [field, what] : own) c.fail(p + "." + field, what);
  if (!own.empty() || config.bridge.type == BridgeType::kBeam) return;
  // The wheels on the deck.
  const double width = config.bridge.width;
  for (const WheelLoad& w : StaticWheelLoads(v, config.bridge))
    if (!(w.y >= 0 && w.y <= width)) {
      c.fail(p + (v.centreline_y ? ".centreline_y" : ".track_width"),
             "a wheel at y = " + Num(w.y) + " is off the deck (width " + Num(width) + ")");
      return;
    }
}

void CheckRoad(const RoadConfig& r, Checker& c) {
  c.not_negative(r.approach, "road.approach");
  const RoughnessConfig& q = r.roughness;
  for (size_t k = 0; k < q.features.size(); ++k) {
    const RoadFeature& f = q.features[k];
    const std::string p = "road.features[" + std::to_string(k) + "]";
    c.finite(f.x, p + ".x");
    if (!(std::abs(f.height) <= 0.5)) c.fail(p, "height (amplitude) must be within +-0.5 m (got " + Num(f.height) + ")");
    if (f.type != RoadFeature::Type::kStep && !(f.length > 0 && std::isfinite(f.length)))
      c.fail(p + ".length", "must be positive (got " + Num(f.length) + ")");
    if (f.type == RoadFeature::Type::kSine && !(f.wavelength > 0 && std::isfinite(f.wavelength)))
      c.fail(p + ".wavelength", "must be positive (got " + Num(f.wavelength) + ")");
  }
  switch (q.model) {
    case RoughnessModel::kNone:
      return;
    default:
      break;
  }
  if (!(std::isfinite(q.tyre_patch) && q.tyre_patch >= 0 && q.tyre_patch <= 2))
    c.fail("road.roughness.tyre_patch", "must be in [0, 2] m (got " + Num(q.tyre_patch) + ")");
  if (q.tyre_patch > 0 && q.model == RoughnessModel::kKnots)
    c.fail("road.roughness.tyre_patch", "not with calibration knots (the fitted profile is what the tyres feel)");
  if (q.random_level && (q.model != RoughnessModel::kIso8608 || q.gd0))
    c.fail("road.roughness.random_level", "applies to an ISO 8608 class without gd0");
  switch (q.model) {
    case RoughnessModel::kNone:
      return;
    case RoughnessModel::kPsd:
      c.positive(q.coefficient, "road.roughness.coefficient");
      c.positive(q.exponent, "road.roughness.exponent");
      break;
    case RoughnessModel::kIso8608:
      if (q.gd0) c.positive(*q.gd0, "road.roughness.gd0");
      else if (q.iso_class.size() != 1 || q.iso_class[0] < 'A' || q.iso_class[0] > 'H')
        c.fail("road.roughness.iso_class", "one of A..H");
      break;
    case RoughnessModel::kProfile:
    case RoughnessModel::kKnots: {
      const auto& x = q.profile_x;
      if (x.size() < 2 || q.profile_elevation.size() != x.size()) {
        c.fail("road.roughness.profile_x", "at least two points, with one elevation each");
        return;
      }
      for (size_t k = 0; k < x.size(); ++k) {
        c.finite(q.profile_elevation[k], "road.roughness.profile_elevation[" + std::to_string(k) + "]");
        if (!std::isfinite(x[k]) || (k > 0 && !(x[k] > x[k - 1])))
          c.fail("road.roughness.profile_x[" + std::to_string(k) + "]", "positions must increase strictly");
      }
      return;
    }
  }
  if (!(q.band[0] > 0 && q.band[1] > q.band[0] && std::isfinite(q.band[1])))
    c.fail("road.roughness.band", "expected 0 < Omega_min < Omega_max (cycles/m)");
  if (q.terms < 1) c.fail("road.roughness.terms", "must be at least 1");
}

[[noreturn]] void Throw(const Config& config, const ConfigProblem& p) {
  throw InputError((config.source_file.empty() ? std::string("config") : config.source_file) + ": " + p.path + ": " +
                   p.message);
}

}  // namespace

double RunSteps(const Config& config) {
  return std::ceil(SimulationEndTime(config) / config.analysis.time_step - 1e-9);
}

std::vector<ConfigProblem> BridgeConfigProblems(const Config& config) {
  std::vector<ConfigProblem> problems;
  Checker c(&problems);
  CheckBridge(config.bridge, c);
  if (c.ok()) CheckOutputs(config.bridge, config.outputs, c);
  if (c.ok()) CheckMeshMemory(config.bridge, config.outputs, c);
  CheckAnalysis(config.analysis, c);
  return problems;
}

std::vector<ConfigProblem> ConfigProblems(const Config& config) {
  std::vector<ConfigProblem> problems = BridgeConfigProblems(config);
  Checker c(&problems);
  const bool bridge_ok = problems.empty();
  if (bridge_ok)
    for (size_t v = 0; v < config.vehicles.size(); ++v) CheckVehicle(config, v, c);
  CheckRoad(config.road, c);
  if (c.ok() && !config.vehicles.empty()) {
    const double steps = RunSteps(config);
    // The run's histories in memory: per step and wheel its load site
    // (~300 B), per step the outputs (dynamic and static), wheel and axle
    // forces, vehicle responses and their CSV text (~40 B a value). Measured
    // on Ma Tau Wai modal, 4 wheels, 9 outputs: 1.5 kB a step (this
    // estimate: 2.4 kB).
    double wheels = 0;
    for (const VehicleConfig& v : config.vehicles)
      wheels += v.get<RigidTruckParameters>() || v.get<TractorSemitrailerParameters>()
                    ? 2.0 * AxleLayoutOf(v, config.bridge).axles.size()
                    : static_cast<double>(StaticWheelLoads(v, config.bridge).size());
    const double outputs = config.outputs.sections.size() + config.outputs.deflections.size() +
                           config.outputs.gauges.size() + config.outputs.accelerations.size() +
                           config.outputs.reactions.size();
    const double bytes = steps * (300 * wheels + 40 * (2 * outputs + 2 * wheels + 4.0 * config.vehicles.size()));
    if (!(steps <= kMaxSteps)) {
      char what[220];
      std::snprintf(what, sizeof what,
                    "the run would take %.3g steps of %.3g s (limit %.0e): a vehicle this slow or a step this short "
                    "is not a crossing; use a larger time_step, a higher speed or a shorter free_vibration",
                    steps, config.analysis.time_step, kMaxSteps);
      c.fail("analysis.time_step", what);
    } else if (bytes > kMaxRunBytes) {
      char what[260];
      std::snprintf(what, sizeof what,
                    "the run's %.3g steps would hold about %.1f GB of histories (limit %.0f GB): use a larger "
                    "time_step, a higher speed or a shorter free_vibration",
                    steps, bytes / 1e9, kMaxRunBytes / 1e9);
      c.fail("analysis.time_step", what);
    }
  }
  return problems;
}

void ValidateBridgeConfig(const Config& config) {
  const std::vector<ConfigProblem> p = BridgeConfigProblems(config);
  if (!p.empty()) Throw(config, p.front());
}

void ValidateConfig(const Config& config) {
  const std::vector<ConfigProblem> p = ConfigProblems(config);
  if (!p.empty()) Throw(config, p.front());
}

}  // namespace brvean
