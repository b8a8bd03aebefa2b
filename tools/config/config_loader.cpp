// YAML -> Config mapping and validation. See config_loader.h.
#include "config_loader.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "brvean/errors.h"
#include "csv_table.h"

namespace brvean {
namespace {

std::string FormatNumber(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

int EditDistance(const std::string& a, const std::string& b) {
  std::vector<int> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = static_cast<int>(j);
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = static_cast<int>(i);
    for (size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1])});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

// Everything a reader needs to say where a problem is.
struct Context {
  const std::string* file;
  const std::map<std::string, std::string>* overridden;
};

[[noreturn]] void Fail(const Context& ctx, const YAML::Node& node, const std::string& path,
                       const std::string& what) {
  std::ostringstream s;
  s << *ctx.file;
  const YAML::Mark mark = node.IsDefined() ? node.Mark() : YAML::Mark::null_mark();
  // The value itself or an item/key inside a value given on top of the file.
  auto set_by = ctx.overridden->find(path);
  for (auto it = ctx.overridden->begin(); set_by == ctx.overridden->end() && it != ctx.overridden->end(); ++it)
    if (path.size() > it->first.size() && path.compare(0, it->first.size(), it->first) == 0 &&
        (path[it->first.size()] == '[' || path[it->first.size()] == '.'))
      set_by = it;
  if (set_by == ctx.overridden->end() && mark.line >= 0)
    s << ":" << mark.line + 1;
  else if (set_by != ctx.overridden->end())
    s << " (" << set_by->second << ")";
  s << ": " << path << ": " << what;
  throw InputError(s.str());
}

std::string Join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

// A value range with a message; `lo`/`hi` may be open or closed.
struct Range {
  double lo = -INFINITY, hi = INFINITY;
  bool lo_open = false, hi_open = false;
  std::string hint;  // appended to out-of-range messages (units, typical value)
};
Range Positive(std::string hint = "") { return {0.0, INFINITY, true, false, std::move(hint)}; }
Range Between(double lo, double hi, std::string hint = "") {
  return {lo, hi, false, false, std::move(hint)};
}

double ToNumber(const Context& ctx, const YAML::Node& node, const std::string& path,
                const Range& range) {
  if (!node.IsScalar()) Fail(ctx, node, path, "expected a number");
  double v = 0;
  try {
    v = node.as<double>();
  } catch (const YAML::Exception&) {
    Fail(ctx, node, path, "expected a number, got '" + node.Scalar() + "'");
  }
  if (!std::isfinite(v)) Fail(ctx, node, path, "must be a finite number, got " + node.Scalar());
  const bool below = range.lo_open ? v <= range.lo : v < range.lo;
  const bool above = range.hi_open ? v >= range.hi : v > range.hi;
  if (below || above) {
    std::string what;
    if (range.lo == 0.0 && range.lo_open && range.hi == INFINITY)
      what = "must be positive";
    else if (range.lo == 0.0 && range.hi == INFINITY)
      what = "must not be negative";
    else
      what = std::string("must be in ") + (range.lo_open ? "(" : "[") + FormatNumber(range.lo) +
             ", " + FormatNumber(range.hi) + (range.hi_open ? ")" : "]");
    what += " (got " + FormatNumber(v) + ")";
    if (!range.hint.empty()) what += "; " + range.hint;
    Fail(ctx, node, path, what);
  }
  return v;
}

int ToInteger(const Context& ctx, const YAML::Node& node, const std::string& path, int lo,
              int hi) {
  const double v = ToNumber(ctx, node, path, Between(lo, hi));
  if (v != std::floor(v)) Fail(ctx, node, path, "must be a whole number (got " + node.Scalar() + ")");
  return static_cast<int>(v);
}

std::string ToString(const Context& ctx, const YAML::Node& node, const std::string& path) {
  if (!node.IsScalar()) Fail(ctx, node, path, "expected a text value");
  return node.Scalar();
}

// Reads one YAML mapping: rejects unknown and duplicate keys on construction
// and offers typed accessors for the known ones.
class MapReader {
 public:
  MapReader(const Context& ctx, const YAML::Node& node, std::string path,
            std::vector<std::string> allowed)
      : ctx_(ctx), node_(node), path_(std::move(path)) {
    if (!node.IsMap()) Fail(ctx, node, path_.empty() ? "(top level)" : path_, "expected a mapping of keys");
    std::set<std::string> seen;
    for (const auto& kv : node) {
      const std::string key = kv.first.Scalar();
      if (!seen.insert(key).second) Fail(ctx, kv.first, Join(path_, key), "duplicate key");
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
        std::string what = "unknown key";
        const std::string guess = ClosestMatch(key, allowed);
        if (!guess.empty()) what += " (did you mean '" + guess + "'?)";
        Fail(ctx, kv.first, Join(path_, key), what);
      }
    }
  }

  bool has(const std::string& key) const { return static_cast<bool>(node_[key]); }
  YAML::Node get(const std::string& key) const { return node_[key]; }
  std::string path(const std::string& key) const { return Join(path_, key); }
  const YAML::Node& node() const { return node_; }
  const Context& ctx() const { return ctx_; }

  YAML::Node require(const std::string& key) const {
    const YAML::Node n = node_[key];
    if (!n || n.IsNull()) Fail(ctx_, node_, path(key), "required key is missing");
    return n;
  }
  double number(const std::string& key, const Range& r) const {
    return ToNumber(ctx_, require(key), path(key), r);
  }
  double number(const std::string& key, const Range& r, double fallback) const {
    return has(key) ? number(key, r) : fallback;
  }
  std::optional<double> optional_number(const std::string& key, const Range& r) const {
    if (!has(key)) return std::nullopt;
    return number(key, r);
  }
  int integer(const std::string& key, int lo, int hi, int fallback) const {
    return has(key) ? ToInteger(ctx_, node_[key], path(key), lo, hi) : fallback;
  }
  std::string text(const std::string& key) const { return ToString(ctx_, require(key), path(key)); }
  std::string text(const std::string& key, const std::string& fallback) const {
    return has(key) ? text(key) : fallback;
  }
  std::string choice(const std::string& key, const std::vector<std::string>& options,
                     const std::string& fallback = "") const {
    if (!has(key) && !fallback.empty()) return fallback;
    const std::string v = text(key);
    if (std::find(options.begin(), options.end(), v) == options.end()) {
      std::string list;
      for (const auto& o : options) list += (list.empty() ? "" : ", ") + o;
      std::string what = "'" + v + "' is not one of " + list;
      const std::string guess = ClosestMatch(v, options);
      if (!guess.empty()) what += " (did you mean '" + guess + "'?)";
      Fail(ctx_, node_[key], path(key), what);
    }
    return v;
  }
  // A scalar (applies to all `count` items) or a list of exactly `count`.
  std::vector<double> per_item(const std::string& key, size_t count, const Range& r,
                               const std::string& item) const {
    const YAML::Node n = require(key);
    if (n.IsScalar()) return std::vector<double>(count, ToNumber(ctx_, n, path(key), r));
    if (!n.IsSequence()) Fail(ctx_, n, path(key), "expected a number or a list of numbers");
    if (n.size() != count)
      Fail(ctx_, n, path(key),
           "expected " + std::to_string(count) + " values (one per " + item + "), got " +
               std::to_string(n.size()));
    std::vector<double> v;
    for (size_t k = 0; k < count; ++k)
      v.push_back(ToNumber(ctx_, n[k], path(key) + "[" + std::to_string(k) + "]", r));
    return v;
  }
  std::vector<double> per_item(const std::string& key, size_t count, const Range& r,
                               const std::string& item, double fallback) const {
    return has(key) ? per_item(key, count, r, item) : std::vector<double>(count, fallback);
  }
  std::vector<double> list(const std::string& key, const Range& r) const {
    const YAML::Node n = require(key);
    if (n.IsScalar()) return {ToNumber(ctx_, n, path(key), r)};
    if (!n.IsSequence() || n.size() == 0) Fail(ctx_, n, path(key), "expected a list of numbers");
    std::vector<double> v;
    for (size_t k = 0; k < n.size(); ++k)
      v.push_back(ToNumber(ctx_, n[k], path(key) + "[" + std::to_string(k) + "]", r));
    return v;
  }
  MapReader map(const std::string& key, std::vector<std::string> allowed) const {
    return MapReader(ctx_, require(key), path(key), std::move(allowed));
  }
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    Fail(ctx_, has(key) ? node_[key] : node_, path(key), what);
  }

 private:
  const Context& ctx_;
  YAML::Node node_;
  std::string path_;
};

// Plausibility ranges that catch values given in the wrong unit (GPa for Pa,
// mm for m, tonnes for kg). Wide enough for any real bridge or truck.
const Range kModulus = Between(1e8, 1e12, "SI units expected (Pa), e.g. 3.4e10 for concrete");
const Range kDensity = Between(10, 30000, "SI units expected (kg/m^3), e.g. 2400 for concrete");
const Range kSpan = Between(0.5, 2000, "SI units expected (m)");

void ParseDeck(const MapReader& r, DeckConfig* d) {
  d->thickness = r.number("thickness", Between(1e-3, 5.0, "SI units expected (m)"));
  d->youngs_modulus = r.number("youngs_modulus", kModulus);
  d->poisson_ratio = r.number("poisson_ratio", {-1.0, 0.5, true, true, ""}, 0.2);
  d->density = r.number("density", kDensity);
}

void ParseGirders(const MapReader& r, double width, GirderConfig* g) {
  g->y = r.list("y", Between(0, width, "girder lines must lie on the deck (0 <= y <= width)"));
  for (size_t k = 1; k < g->y.size(); ++k)
    if (g->y[k] <= g->y[k - 1]) r.fail("y", "girder positions must be strictly increasing");
  const size_t n = g->count();
  g->eccentricity = r.per_item("eccentricity", n, Between(0, 20, "SI units expected (m)"), "girder");
  g->area = r.per_item("area", n, Between(1e-6, 100, "SI units expected (m^2)"), "girder");
  g->inertia = r.per_item("inertia", n, Between(1e-12, 1e3, "SI units expected (m^4)"), "girder");
  g->inertia_lateral =
      r.per_item("inertia_lateral", n, Between(1e-12, 1e3, "SI units expected (m^4)"), "girder");
  if (r.has("torsion_ratio") && r.has("torsion_constant"))
    r.fail("torsion_constant", "give torsion_ratio or torsion_constant, not both");
  if (r.has("torsion_constant"))
    g->torsion_constant =
        r.per_item("torsion_constant", n, Between(1e-12, 1e3, "SI units expected (m^4)"), "girder");
  else  // the seed paper's assumption (section 6.1): GJ = 10% of EI
    g->torsion_ratio = r.per_item("torsion_ratio", n, Between(1e-6, 100), "girder", 0.10);
  g->youngs_modulus = r.per_item("youngs_modulus", n, kModulus, "girder");
  if (r.has("shear_modulus")) g->shear_modulus = r.per_item("shear_modulus", n, kModulus, "girder");
  g->density = r.per_item("density", n, kDensity, "girder");
  g->bottom_fibre = r.per_item("bottom_fibre", n, Between(0, 20, "SI units expected (m)"), "girder");
}

void ParseBridge(const MapReader& top, BridgeConfig* b) {
  const YAML::Node node = top.require("bridge");
  // Peek at the type to know which keys are allowed.
  const MapReader probe(top.ctx(), node, "bridge",
                        {"type", "span", "width", "deck", "girders", "added_mass", "mesh",
                         "flexural_rigidity", "youngs_modulus", "inertia", "mass_per_length",
                         "bottom_fibre", "damping"});
  const std::string type = probe.choice("type", {"slab_on_girder", "beam"});
  const bool beam = type == "beam";
  const std::vector<std::string> allowed =
      beam ? std::vector<std::string>{"type", "span", "flexural_rigidity", "youngs_modulus",
                                      "inertia", "mass_per_length", "bottom_fibre", "mesh",
                                      "damping"}
           : std::vector<std::string>{"type", "span", "width", "deck", "girders", "added_mass",
                                      "mesh", "damping"};
  for (const auto& kv : node) {
    const std::string key = kv.first.Scalar();
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
      Fail(top.ctx(), kv.first, "bridge." + key,
           "not used by bridge type " + type + " (see SPEC.md, section bridge)");
  }
  const MapReader r(top.ctx(), node, "bridge", allowed);
  b->type = beam ? BridgeType::kBeam : BridgeType::kSlabOnGirder;
  b->span = r.number("span", kSpan);
  if (beam) {
    if (r.has("flexural_rigidity") && (r.has("youngs_modulus") || r.has("inertia")))
      r.fail("flexural_rigidity", "give flexural_rigidity or youngs_modulus + inertia, not both");
    if (r.has("flexural_rigidity"))
      b->flexural_rigidity = r.number("flexural_rigidity", Between(1e3, 1e16, "SI units expected (N m^2)"));
    else
      b->flexural_rigidity = r.number("youngs_modulus", kModulus) *
                             r.number("inertia", Between(1e-12, 1e4, "SI units expected (m^4)"));
    b->mass_per_length = r.number("mass_per_length", Between(1, 1e7, "SI units expected (kg/m)"));
    b->bottom_fibre = r.number("bottom_fibre", Between(0, 50, "SI units expected (m)"), 0.0);
    if (r.has("mesh")) {
      const MapReader m = r.map("mesh", {"longitudinal"});
      b->mesh_longitudinal = m.integer("longitudinal", 1, 100000, 40);
    } else {
      b->mesh_longitudinal = 40;
    }
  } else {
    b->width = r.number("width", Between(0.1, 500, "SI units expected (m)"));
    ParseDeck(r.map("deck", {"thickness", "youngs_modulus", "poisson_ratio", "density"}), &b->deck);
    ParseGirders(r.map("girders", {"y", "eccentricity", "area", "inertia", "inertia_lateral",
                                   "torsion_ratio", "torsion_constant", "youngs_modulus",
                                   "shear_modulus", "density", "bottom_fibre"}),
                 b->width, &b->girders);
    b->added_mass = r.number("added_mass", Between(0, 1e4, "kg/m^2 over the deck"), 0.0);
    if (r.has("mesh")) {
      const MapReader m = r.map("mesh", {"longitudinal", "transverse"});
      b->mesh_longitudinal = m.integer("longitudinal", 1, 100000, 20);
      b->mesh_transverse = m.integer("transverse", 1, 100000, 8);
      // Refuse meshes that would not fit in memory, with an estimate: 6 dofs a
      // node; with a nested-dissection ordering the Cholesky factor of a grid
      // holds about 6 (transverse + 1) * 6 entries per dof at worst (banded
      // bound), 8 bytes each, plus the element matrices.
      const double nodes = (b->mesh_longitudinal + 1.0) * (b->mesh_transverse + b->girders.count() + 1.0);
      const double bytes = 6 * nodes * 6 * (b->mesh_transverse + b->girders.count() + 1.0) * 8 * 2 + nodes * 6 * 400;
      constexpr double kLimit = 8e9;
      if (bytes > kLimit) {
        char what[200];
        std::snprintf(what, sizeof what,
                      "a %d x %d mesh would need about %.0f GB for its factorization (limit %.0f GB); "
                      "use fewer elements",
                      b->mesh_longitudinal, b->mesh_transverse, bytes / 1e9, kLimit / 1e9);
        m.fail("longitudinal", what);
      }
    }
  }
  if (r.has("damping")) {
    const MapReader d = r.map("damping", {"ratio", "modes"});
    b->damping.ratio = d.number("ratio", {0.0, 1.0, false, true, "a fraction of critical, e.g. 0.02"},
                                0.02);
    if (d.has("modes")) {
      const YAML::Node m = d.get("modes");
      if (!m.IsSequence() || m.size() != 2) d.fail("modes", "expected two mode numbers, e.g. [1, 2]");
      for (int k = 0; k < 2; ++k)
        b->damping.modes[k] = ToInteger(d.ctx(), m[k], d.path("modes") + "[" + std::to_string(k) + "]", 1, 10000);
      if (b->damping.modes[0] == b->damping.modes[1]) d.fail("modes", "the two modes must differ");
    }
  }
}

void ParseVehicle(const Context& ctx, const YAML::Node& node, const std::string& path,
                  const BridgeConfig& bridge, VehicleConfig* v) {
  const MapReader probe(ctx, node, path,
                        {"model", "speed", "entry_time", "centreline_y", "track_width",
                         "axle_spacing", "axle_mass", "unsprung_mass", "tire_stiffness",
                         "suspension_stiffness", "interleaf_friction", "radius_of_gyration",
                         "axle_offsets", "axle_load", "mass", "stiffness", "damping"});
  const std::string model = probe.choice("model", {"moving_force", "sprung_mass", "two_axle_3d"});
  std::vector<std::string> allowed = {"model", "speed", "entry_time", "centreline_y"};
  if (model == "two_axle_3d")
    allowed.insert(allowed.end(), {"track_width", "axle_spacing", "axle_mass", "unsprung_mass",
                                   "tire_stiffness", "suspension_stiffness", "interleaf_friction",
                                   "radius_of_gyration"});
  else if (model == "moving_force")
    allowed.insert(allowed.end(), {"track_width", "axle_offsets", "axle_load"});
  else
    allowed.insert(allowed.end(), {"mass", "stiffness", "damping"});
  for (const auto& kv : node) {
    const std::string key = kv.first.Scalar();
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      std::string what = "not used by vehicle model " + model;
      const std::string guess = ClosestMatch(key, allowed);
      if (!guess.empty()) what += " (did you mean '" + guess + "'?)";
      Fail(ctx, kv.first, Join(path, key), what);
    }
  }
  const MapReader r(ctx, node, path, allowed);
  v->speed = r.number("speed", {0.0, 150.0, true, false, "m/s expected (e.g. 10 for 36 km/h)"});
  v->entry_time = r.number("entry_time", Between(0, 1e5, "s"), 0.0);
  const Range mass_range = Between(1, 2e5, "SI units expected (kg)");
  const Range stiffness_range = Between(1e2, 1e10, "SI units expected (N/m)");
  if (model == "two_axle_3d") {
    v->model = VehicleModel::kTwoAxle3d;
    v->axle_spacing = r.number("axle_spacing", Between(0.1, 50, "SI units expected (m)"));
    v->track_width = r.number("track_width", Between(0.1, 10, "SI units expected (m)"));
    v->axle_mass = r.per_item("axle_mass", 2, mass_range, "axle");
    v->unsprung_mass = r.per_item("unsprung_mass", 2, mass_range, "axle");
    for (int a = 0; a < 2; ++a)
      if (v->unsprung_mass[a] >= v->axle_mass[a])
        r.fail("unsprung_mass", "must be smaller than axle_mass of axle " + std::to_string(a + 1));
    v->tire_stiffness = r.per_item("tire_stiffness", 2, stiffness_range, "axle");
    v->suspension_stiffness = r.per_item("suspension_stiffness", 2, stiffness_range, "axle");
    v->interleaf_friction = r.number("interleaf_friction", {0.0, 1.0, false, true, ""}, 0.0);
    if (r.has("radius_of_gyration")) {
      const MapReader g = r.map("radius_of_gyration", {"pitch", "roll"});
      v->radius_of_gyration_pitch = g.optional_number("pitch", Between(1e-3, 50, "m"));
      v->radius_of_gyration_roll = g.optional_number("roll", Between(1e-3, 50, "m"));
    }
  } else if (model == "moving_force") {
    v->model = VehicleModel::kMovingForce;
    v->axle_offsets = r.list("axle_offsets", Between(0, 200, "m behind the front axle"));
    if (v->axle_offsets.front() != 0.0) r.fail("axle_offsets", "the first offset (front axle) must be 0");
    for (size_t k = 1; k < v->axle_offsets.size(); ++k)
      if (v->axle_offsets[k] < v->axle_offsets[k - 1])
        r.fail("axle_offsets", "offsets must not decrease (front axle first)");
    v->axle_load = r.per_item("axle_load", v->axle_offsets.size(),
                              Between(1e-9, 1e7, "SI units expected (N)"), "axle");
    v->track_width = r.number("track_width", Between(0, 10, "SI units expected (m)"), 0.0);
  } else {
    v->model = VehicleModel::kSprungMass;
    v->mass = r.number("mass", mass_range);
    v->stiffness = r.number("stiffness", stiffness_range);
    v->damping = r.number("damping", Between(0, 1e9, "N s/m"), 0.0);
  }
  if (bridge.type == BridgeType::kSlabOnGirder) {
    const double cy = r.number("centreline_y", Between(0, bridge.width, "on the deck: 0 <= y <= width"),
                               bridge.width / 2);
    v->centreline_y = cy;
    if (cy - v->track_width / 2 < 0 || cy + v->track_width / 2 > bridge.width)
      r.fail(r.has("centreline_y") ? "centreline_y" : "track_width",
             "wheels at y = " + FormatNumber(cy - v->track_width / 2) + " and " +
                 FormatNumber(cy + v->track_width / 2) + " are off the deck (width " +
                 FormatNumber(bridge.width) + ")");
  } else if (r.has("centreline_y")) {
    r.fail("centreline_y", "not used on a beam bridge (every wheel acts on the beam axis)");
  }
}

void ParseRoad(const MapReader& top, const std::string& config_dir, bool read_files, RoadConfig* road) {
  if (!top.has("road")) return;
  const MapReader r = top.map("road", {"approach", "roughness"});
  road->approach = r.number("approach", Between(0, 1e4, "m"), road->approach);
  if (!r.has("roughness")) return;
  const YAML::Node node = r.require("roughness");
  const MapReader probe(r.ctx(), node, "road.roughness",
                        {"model", "coefficient", "exponent", "band", "terms", "seed", "class",
                         "gd0", "file", "convention", "x", "elevation"});
  const std::string model = probe.choice("model", {"none", "psd", "iso8608", "profile", "knots"});
  std::vector<std::string> allowed = {"model"};
  // `none` tolerates the other models' keys, so `--set road.roughness.model=none`
  // switches a configured roughness off.
  if (model == "none")
    allowed = {"model", "coefficient", "exponent", "band", "terms", "seed", "class", "gd0", "file", "convention",
               "x", "elevation"};
  if (model == "psd")
    allowed.insert(allowed.end(), {"coefficient", "exponent", "band", "terms", "seed", "convention"});
  if (model == "iso8608")
    allowed.insert(allowed.end(), {"class", "gd0", "band", "terms", "seed", "convention"});
  if (model == "profile") allowed.insert(allowed.end(), {"file"});
  if (model == "knots") allowed.insert(allowed.end(), {"x", "elevation", "coefficient"});
  const MapReader q(r.ctx(), node, "road.roughness", allowed);
  RoughnessConfig& c = road->roughness;
  if (model == "none") c.model = RoughnessModel::kNone;
  if (model == "psd") {
    c.model = RoughnessModel::kPsd;
    c.coefficient = q.number("coefficient", Between(1e-12, 1e-2, "m^3/cycle, e.g. 0.64e-6"), c.coefficient);
    c.exponent = q.number("exponent", Between(0.5, 5), c.exponent);
  }
  if (model == "iso8608") {
    c.model = RoughnessModel::kIso8608;
    c.iso_class = q.choice("class", {"A", "B", "C", "D", "E", "F", "G", "H"});
    c.gd0 = q.optional_number("gd0", Between(1e-9, 1, "m^3, G_d(n0) at n0 = 0.1 cycles/m"));
  }
  if (model == "psd" || model == "iso8608") {
    if (q.has("band")) {
      const std::vector<double> band = q.list("band", Positive("cycles/m"));
      if (band.size() != 2 || band[1] <= band[0])
        q.fail("band", "expected [Omega_min, Omega_max] with Omega_min < Omega_max (cycles/m)");
      c.band = {band[0], band[1]};
    }
    c.terms = q.integer("terms", 1, 1000000, c.terms);
    c.seed = q.integer("seed", 0, 2000000000, static_cast<int>(c.seed));
    c.two_sided = q.choice("convention", {"one_sided", "two_sided"}, "one_sided") == "two_sided";
  }
  if (model == "knots") {
    c.model = RoughnessModel::kKnots;
    c.profile_x = q.list("x", Between(-1e5, 1e5, "m along the road"));
    for (size_t k = 1; k < c.profile_x.size(); ++k)
      if (c.profile_x[k] <= c.profile_x[k - 1]) q.fail("x", "knot positions must increase strictly");
    if (c.profile_x.size() < 2) q.fail("x", "at least two knots");
    c.profile_elevation = q.per_item("elevation", c.profile_x.size(), Between(-1, 1, "m, upward"), "knot");
    // The PSD the profile is a sample of (the calibration prior), kept for reference.
    c.coefficient = q.number("coefficient", Between(1e-12, 1e-2, "m^3/cycle"), c.coefficient);
  }
  if (model == "profile") {
    c.model = RoughnessModel::kProfile;
    const std::string file = q.text("file");
    std::filesystem::path p(file);
    if (p.is_relative()) p = std::filesystem::path(config_dir) / p;
    if (!read_files) q.fail("file", "reading files is disabled for this document");
    if (!std::filesystem::is_regular_file(p)) q.fail("file", "profile file '" + p.string() + "' not found");
    c.profile_file = p.string();
    const CsvTable t = ReadCsv(c.profile_file);
    const int cx = t.require_column("x"), cz = t.require_column("elevation");
    RequireIncreasing(t, cx);
    if (t.values.rows() < 2) q.fail("file", "a profile needs at least two points");
    for (Eigen::Index r = 0; r < t.values.rows(); ++r) {
      c.profile_x.push_back(t.values(r, cx));
      c.profile_elevation.push_back(t.values(r, cz));
    }
  }
}

void ParseAnalysis(const MapReader& top, AnalysisConfig* a) {
  if (!top.has("analysis")) return;
  const MapReader r = top.map("analysis", {"time_step", "newmark", "coupling", "method", "modes",
                                           "static_correction", "free_vibration"});
  a->time_step = r.number("time_step", {0.0, 1.0, true, false, "s, e.g. 0.001"}, a->time_step);
  if (r.has("newmark")) {
    const MapReader n = r.map("newmark", {"beta", "gamma"});
    a->newmark_gamma = n.number("gamma", Between(0.5, 1.0, "gamma >= 0.5 for stability"), a->newmark_gamma);
    a->newmark_beta = n.number("beta", {0.0, 0.5, true, false, "0.25 is average acceleration"}, a->newmark_beta);
  }
  if (r.has("coupling")) {
    const MapReader c = r.map("coupling", {"tolerance", "max_iterations"});
    a->coupling_tolerance = c.number("tolerance", {0.0, 1.0, true, true, ""}, a->coupling_tolerance);
    a->coupling_max_iterations = c.integer("max_iterations", 1, 100000, a->coupling_max_iterations);
  }
  a->method = r.choice("method", {"full", "modal"}, "full") == "modal" ? SolverMethod::kModal
                                                                        : SolverMethod::kFull;
  a->modes = r.integer("modes", 1, 100000, a->modes);
  if (r.has("static_correction")) {
    const YAML::Node n = r.get("static_correction");
    bool v = true;
    try {
      v = n.as<bool>();
    } catch (const YAML::Exception&) {
      r.fail("static_correction", "expected true or false");
    }
    a->static_correction = v;
  }
  a->free_vibration = r.number("free_vibration", Between(0, 1e4, "s"), a->free_vibration);
}

std::string OutputName(const MapReader& r, std::set<std::string>* seen) {
  const std::string name = r.text("name");
  if (name.empty() || name.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                             "0123456789_-.") != std::string::npos)
    r.fail("name", "output names use letters, digits, '_', '-', '.' only (got '" + name + "')");
  if (!seen->insert(name).second) r.fail("name", "output name '" + name + "' is used twice");
  return name;
}

void ParseOutputs(const MapReader& top, const BridgeConfig& bridge, OutputsConfig* o) {
  if (!top.has("outputs")) return;
  const MapReader r = top.map("outputs", {"sections", "deflections", "gauges"});
  const bool beam = bridge.type == BridgeType::kBeam;
  const Range along = Between(0, bridge.span, "on the span: 0 <= x <= span");
  auto each = [&](const std::string& key, const std::function<void(const MapReader&)>& f,
                  std::vector<std::string> allowed) {
    if (!r.has(key)) return;
    const YAML::Node list = r.get(key);
    if (!list.IsSequence()) r.fail(key, "expected a list");
    for (size_t k = 0; k < list.size(); ++k)
      f(MapReader(r.ctx(), list[k], r.path(key) + "[" + std::to_string(k) + "]", allowed));
  };
  std::set<std::string> names_s, names_d, names_g;
  each("sections", [&](const MapReader& m) {
    o->sections.push_back({OutputName(m, &names_s), m.number("x", along)});
  }, {"name", "x"});
  each("deflections", [&](const MapReader& m) {
    DeflectionOutput d{OutputName(m, &names_d), m.number("x", along), 0.0};
    if (!beam) d.y = m.number("y", Between(0, bridge.width, "on the deck: 0 <= y <= width"));
    o->deflections.push_back(d);
  }, beam ? std::vector<std::string>{"name", "x"} : std::vector<std::string>{"name", "x", "y"});
  each("gauges", [&](const MapReader& m) {
    GaugeOutput g{OutputName(m, &names_g), m.number("x", along), {}};
    if (!beam) {
      const size_t n = bridge.girders.count();
      const YAML::Node gl = m.get("girders");
      if (!gl || (gl.IsScalar() && gl.Scalar() == "all")) {
        for (size_t k = 0; k < n; ++k) g.girders.push_back(static_cast<int>(k));
      } else if (gl.IsSequence() && gl.size() > 0) {
        for (size_t k = 0; k < gl.size(); ++k)
          g.girders.push_back(
              ToInteger(m.ctx(), gl[k], m.path("girders") + "[" + std::to_string(k) + "]", 1,
                        static_cast<int>(n)) - 1);
      } else {
        m.fail("girders", "expected 'all' or a list of girder numbers (1-based)");
      }
    } else if (bridge.bottom_fibre <= 0.0) {
      m.fail("x", "a strain gauge on a beam needs bridge.bottom_fibre > 0");
    }
    o->gauges.push_back(g);
  }, beam ? std::vector<std::string>{"name", "x"} : std::vector<std::string>{"name", "x", "girders"});
}

// Sections that other commands read; here only their keys are checked.
void CheckKeysOnly(const MapReader& top) {
  if (top.has("calibration"))
    top.map("calibration", {"measured", "time_shift", "parameters", "loss", "max_iterations", "threads",
                            "discretization_check", "profile_jacobian"});
  if (top.has("identification"))
    top.map("identification", {"measured", "method", "regularization", "rate_hz", "estimate", "influence_lines", "influence_line_intervals"});
}

YAML::Node Parse(const std::string& text, const std::string& name) {
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    std::ostringstream s;
    s << name << ":" << e.mark.line + 1 << ": YAML syntax error: " << e.msg;
    throw InputError(s.str());
  }
}

}  // namespace

std::string ClosestMatch(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  int best_d = 1 << 30;
  for (const auto& c : candidates) {
    const int d = EditDistance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  const int limit = std::max(2, static_cast<int>(word.size()) / 3);
  return best_d <= limit ? best : "";
}

ConfigDocument ConfigDocumentFromString(const std::string& text, const std::string& name) {
  ConfigDocument doc;
  doc.file = name;
  doc.directory = std::filesystem::path(name).parent_path().string();
  doc.root = Parse(text, name);
  if (!doc.root.IsMap()) throw InputError(name + ": a config must be a YAML mapping (key: value)");
  return doc;
}

ConfigDocument LoadConfigDocument(const std::string& file) {
  if (std::filesystem::is_directory(file)) throw InputError(file + ": is a directory, not a config file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file + ": cannot open config file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) throw InputError(file + ": config file is empty");
  return ConfigDocumentFromString(text, file);
}

std::vector<PathSegment> ParseConfigPath(const std::string& path) {
  std::vector<PathSegment> segments;
  size_t pos = 0;
  while (pos < path.size()) {
    size_t end = path.find_first_of(".[", pos);
    PathSegment s;
    s.key = path.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
    if (s.key.empty()) throw InputError("path '" + path + "': empty key");
    pos = end;
    if (pos != std::string::npos && path[pos] == '[') {
      const size_t close = path.find(']', pos);
      if (close == std::string::npos) throw InputError("path '" + path + "': missing ']'");
      const std::string idx = path.substr(pos + 1, close - pos - 1);
      if (idx.empty() || idx.find_first_not_of("0123456789") != std::string::npos || idx.size() > 6)
        throw InputError("path '" + path + "': index must be a whole number below 1000000");
      s.index = std::stoi(idx);
      pos = close + 1;
    }
    segments.push_back(s);
    if (pos == std::string::npos || pos >= path.size()) break;
    if (path[pos] != '.') throw InputError("path '" + path + "': expected '.' after ']'");
    ++pos;
    if (pos >= path.size()) throw InputError("path '" + path + "': ends with '.'");
  }
  if (segments.empty()) throw InputError("empty path");
  return segments;
}

void ApplyOverride(ConfigDocument* doc, const std::string& assignment, const std::string& source) {
  const size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == assignment.size())
    throw InputError(source + " '" + assignment + "': expected PATH=VALUE, e.g. vehicles[0].speed=20");
  const std::string path = assignment.substr(0, eq);
  const std::string value = assignment.substr(eq + 1);
  doc->overridden[path] = source;
  std::vector<PathSegment> segments;
  try {
    segments = ParseConfigPath(path);
  } catch (const InputError& e) {
    throw InputError(source + " " + assignment + ": " + e.what());
  }
  auto missing = [&](const std::string& where) {
    return InputError(source + " " + path + ": '" + where + "' does not exist in " + doc->file);
  };
  // A value in brackets is a flow list (identification.estimate=[speed,spacing]).
  auto as_node = [&]() -> YAML::Node {
    if (value.front() != '[') return YAML::Node(value);
    try {
      return YAML::Load(value);
    } catch (const YAML::Exception&) {
      throw InputError(source + " " + path + ": '" + value + "' is not a valid list");
    }
  };
  YAML::Node node = doc->root;
  std::string walked;
  for (size_t k = 0; k < segments.size(); ++k) {
    const PathSegment& s = segments[k];
    const bool last_key = k + 1 == segments.size() && s.index < 0;
    walked = Join(walked, s.key);
    if (!node.IsMap()) throw missing(walked);
    if (!node[s.key]) {
      if (!last_key) throw missing(walked);
      node[s.key] = as_node();  // a new leaf: the parser decides whether the key is valid
      return;
    }
    YAML::Node child = node[s.key];
    if (s.index >= 0) {
      walked += "[" + std::to_string(s.index) + "]";
      if (!child.IsSequence() || s.index >= static_cast<int>(child.size())) throw missing(walked);
      child.reset(child[s.index]);  // rebind; operator= would overwrite the tree (yaml-cpp)
    }
    node.reset(child);
  }
  if (node.IsMap())
    throw InputError(source + " " + path + ": names a section, not a value; give a key inside it");
  node = as_node();  // a list set to a scalar becomes one value for all items
}

Config ParseConfig(const ConfigDocument& doc) {
  const Context ctx{&doc.file, &doc.overridden};
  const MapReader top(ctx, doc.root, "",
                      {"title", "bridge", "vehicles", "road", "analysis", "outputs", "calibration",
                       "identification"});
  Config c;
  c.source_file = doc.file;
  c.title = top.text("title", "");
  ParseBridge(top, &c.bridge);
  if (top.has("vehicles")) {
    const YAML::Node list = top.get("vehicles");
    if (!list.IsSequence() || list.size() == 0)
      top.fail("vehicles", "expected a list of vehicles (each '- model: ...')");
    for (size_t k = 0; k < list.size(); ++k) {
      VehicleConfig v;
      ParseVehicle(ctx, list[k], "vehicles[" + std::to_string(k) + "]", c.bridge, &v);
      c.vehicles.push_back(v);
    }
  }
  ParseRoad(top, doc.directory, doc.read_files, &c.road);
  ParseAnalysis(top, &c.analysis);
  ParseOutputs(top, c.bridge, &c.outputs);
  CheckKeysOnly(top);
  return c;
}

Config LoadConfig(const std::string& file, const std::vector<std::string>& overrides) {
  ConfigDocument doc = LoadConfigDocument(file);
  for (const auto& o : overrides) ApplyOverride(&doc, o);
  return ParseConfig(doc);
}

}  // namespace brvean

// ---------------------------------------------------------------------------
// The `calibration` section (calibration_config.h).
#include "brvean/road_profile.h"
#include "config/calibration_config.h"

namespace brvean {
namespace {

// The node at a path, or an undefined node.
YAML::Node NodeAt(const YAML::Node& root, const std::string& path) {
  YAML::Node cur;  // walked with const lookups only: no keys are created
  cur.reset(root);
  for (const PathSegment& s : ParseConfigPath(path)) {
    if (!cur.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    const YAML::Node child = static_cast<const YAML::Node&>(cur)[s.key];
    if (!child) return YAML::Node(YAML::NodeType::Undefined);
    YAML::Node next;
    next.reset(child);
    if (s.index >= 0) {
      if (!next.IsSequence() || s.index >= static_cast<int>(next.size())) return YAML::Node(YAML::NodeType::Undefined);
      const YAML::Node item = static_cast<const YAML::Node&>(next)[s.index];
      next.reset(item);
    }
    cur.reset(next);
  }
  return cur;
}

std::string Number17(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace

double NumericValueAt(const ConfigDocument& doc, const std::string& path) {
  YAML::Node n = NodeAt(doc.root, path);
  if (n && n.IsSequence() && n.size() > 0) {
    const YAML::Node first = static_cast<const YAML::Node&>(n)[0];
    n.reset(first);
  }
  if (!n || !n.IsScalar()) throw InputError("path '" + path + "' names no numeric value in " + doc.file);
  try {
    return n.as<double>();
  } catch (const YAML::Exception&) {
    throw InputError("path '" + path + "' names '" + n.Scalar() + "', not a number, in " + doc.file);
  }
}

MeasuredRecord ReadMeasuredRecord(const std::string& file, const std::vector<std::string>& channels,
                                  const std::string& units) {
  return MeasuredRecordFromTable(ReadCsv(file), channels, units);
}

MeasuredRecord MeasuredRecordFromTable(const CsvTable& t, const std::vector<std::string>& channels,
                                       const std::string& units) {
  const std::string& file = t.file;
  const int ct = t.require_column("time");
  RequireIncreasing(t, ct);
  MeasuredRecord r;
  r.file = file;
  r.channels = channels;
  r.lines = t.lines;
  r.time.resize(t.values.rows());
  for (Eigen::Index k = 0; k < t.values.rows(); ++k) r.time[k] = t.values(k, ct);
  const double factor = units == "microstrain" ? 1e-6 : 1.0;
  r.values.resize(t.values.rows(), static_cast<int>(channels.size()));
  for (size_t c = 0; c < channels.size(); ++c) r.values.col(c) = factor * t.values.col(t.require_column(channels[c]));
  return r;
}

// The `measured` block of calibration / identification: the record file
// (relative to the config), its units and channels (outputs of `base`), and
// optional per-channel noise; returns the record in SI.
MeasuredRecord ParseMeasured(const Context& ctx, const MapReader& meas, const ConfigDocument& doc,
                             const Config& base, std::string* units_out) {
  std::filesystem::path file(meas.text("file"));
  if (file.is_relative()) file = std::filesystem::path(doc.directory) / file;
  const std::string units = meas.choice("units", {"strain", "microstrain", "si"}, "si");
  const YAML::Node chn = meas.require("channels");
  if (!chn.IsSequence() || chn.size() == 0) meas.fail("channels", "expected a list of output names");
  // A channel is an output's name, or its response.csv column
  // (moment:<name>, deflection:<name>, strain:<name>) when a section and a
  // deflection share a name.
  std::vector<std::string> names, columns, channels;
  for (const auto& s : base.outputs.sections) names.push_back(s.name), columns.push_back("moment:" + s.name);
  for (const auto& s : base.outputs.deflections) names.push_back(s.name), columns.push_back("deflection:" + s.name);
  for (const auto& s : base.outputs.gauges) names.push_back(s.name), columns.push_back("strain:" + s.name);
  for (size_t k = 0; k < chn.size(); ++k) {
    const std::string where = meas.path("channels") + "[" + std::to_string(k) + "]";
    const std::string ch = ToString(ctx, chn[k], where);
    const long by_name = std::count(names.begin(), names.end(), ch);
    if (by_name == 0 && std::find(columns.begin(), columns.end(), ch) == columns.end()) {
      std::string what = "'" + ch + "' is not an output of this config (outputs: sections, deflections, gauges)";
      const std::string guess = ClosestMatch(ch, names);
      if (!guess.empty()) what += " (did you mean '" + guess + "'?)";
      Fail(ctx, chn[k], where, what);
    }
    if (by_name > 1) {
      std::string which;
      for (size_t n = 0; n < names.size(); ++n)
        if (names[n] == ch) which += (which.empty() ? "" : " or ") + columns[n];
      Fail(ctx, chn[k], where, "'" + ch + "' names more than one output; write " + which);
    }
    channels.push_back(ch);
  }
  if (!doc.read_files) meas.fail("file", "reading files is disabled for this document");
  if (!std::filesystem::is_regular_file(file)) meas.fail("file", "measured record '" + file.string() + "' not found");
  MeasuredRecord record = ReadMeasuredRecord(file.string(), channels, units);
  if (meas.has("noise")) {
    const double factor = units == "microstrain" ? 1e-6 : 1.0;
    for (double v : meas.per_item("noise", channels.size(), Positive("in the record's units"), "channel"))
      record.noise.push_back(v * factor);
  }
  *units_out = units;
  return record;
}

CalibrationSetup LoadCalibration(const ConfigDocument& doc) {
  const Context ctx{&doc.file, &doc.overridden};
  const MapReader top(ctx, doc.root, "", {"title", "bridge", "vehicles", "road", "analysis", "outputs",
                                          "calibration", "identification"});
  const Config base = ParseConfig(doc);
  const MapReader cal = top.map("calibration", {"measured", "time_shift", "parameters", "loss",
                                                "max_iterations", "threads", "discretization_check",
                                                "profile_jacobian"});
  CalibrationSetup setup;
  CalibrationSpec& spec = setup.spec;

  // measured
  std::string units;
  setup.record = ParseMeasured(ctx, cal.map("measured", {"file", "units", "channels", "noise"}), doc, base, &units);

  // time shift
  if (cal.has("time_shift")) {
    const MapReader ts = cal.map("time_shift", {"initial", "bounds"});
    spec.fit_time_shift = true;
    spec.time_shift_initial = ts.number("initial", Between(-1e3, 1e3, "s"), 0.0);
    const std::vector<double> b = ts.list("bounds", Between(-1e3, 1e3, "s"));
    if (b.size() != 2 || !(b[0] < b[1])) ts.fail("bounds", "expected [lower, upper] with lower < upper");
    if (spec.time_shift_initial < b[0] || spec.time_shift_initial > b[1])
      ts.fail("initial", "must lie within bounds");
    spec.time_shift_lower = b[0];
    spec.time_shift_upper = b[1];
  }

  // parameters
  const YAML::Node plist = cal.require("parameters");
  if (!plist.IsSequence()) cal.fail("parameters", "expected a list of {path, initial, bounds}");
  std::vector<std::string> paths;
  ConfigDocument work = doc;  // the document the factory edits (a roughness fit rewrites road.roughness)
  work.root.reset(YAML::Clone(doc.root));  // reset, not =: yaml-cpp's operator= would make doc.root alias (and grow with) the clone
  for (size_t k = 0; k < plist.size(); ++k) {
    const std::string where = cal.path("parameters") + "[" + std::to_string(k) + "]";
    const MapReader p(ctx, plist[k], where, {"path", "initial", "bounds", "fit", "knots"});
    std::string path = p.text("path");
    if (p.has("fit")) {
      const std::string fit = p.choice("fit", {"profile", "coefficient"});
      if (path != "road.roughness") p.fail("fit", "'fit' applies to path road.roughness only");
      if (fit == "profile") {
        // The profile along the wheel paths as cubic knots from the start of
        // the approach to where the last axle has left the span, starting flat,
        // with the roughness PSD as prior: for S = A_r Omega^-2 (one-sided) the
        // increment over a spacing d has variance 2 pi^2 A_r d, so each
        // difference of neighbouring knots is a residual (z_k+1 - z_k) / sigma.
        const int knots = p.integer("knots", 4, 2000, 60);
        const RoughnessConfig& rc = base.road.roughness;
        double a_r = 0.64e-6;  // the seed's value (ISO class B) unless the config says otherwise
        if (rc.model == RoughnessModel::kPsd || rc.model == RoughnessModel::kKnots) a_r = rc.coefficient;
        if (rc.model == RoughnessModel::kIso8608) a_r = (rc.gd0 ? *rc.gd0 : RoadProfile::Iso8608Gd0(rc.iso_class)) * 0.01;
        double max_offset = 0;
        for (const auto& v : base.vehicles)
          max_offset = std::max(max_offset, v.model == VehicleModel::kTwoAxle3d ? v.axle_spacing
                                             : v.model == VehicleModel::kMovingForce ? v.axle_offsets.back() : 0.0);
        const double x0 = -base.road.approach, x1 = base.bridge.span + max_offset + 1.0;
        const double spacing = (x1 - x0) / (knots - 1);
        YAML::Node rough;
        rough["model"] = "knots";
        rough["coefficient"] = Number17(a_r);
        for (int i = 0; i < knots; ++i) {
          rough["x"].push_back(Number17(x0 + i * spacing));
          rough["elevation"].push_back("0");
        }
        work.root["road"]["roughness"] = rough;
        // With interleaf friction the record depends on wavelengths down to
        // the roughness band's shortest (they decide when the suspension
        // slips): knots through the TRUE road reproduce the Test 3 record to
        // 9.2% RMS at 0.91 m spacing, 1.39% at 0.11 m (true road 1.29%;
        // Calibration.FrictionVehicleNeedsProfileKnotsAtADecimetre).
        bool friction = false;
        for (const auto& v : base.vehicles) friction = friction || v.interleaf_friction > 0;
        if (friction && spacing > 0.2) {
          const int needed = static_cast<int>(std::ceil((x1 - x0) / 0.1)) + 1;
          setup.warnings.push_back(p.path("knots") + ": a knot spacing of " + [&] { char b[32]; std::snprintf(b, sizeof b, "%.2f", spacing); return std::string(b); }() +
                                   " m cannot represent the short roughness wavelengths that make an "
                                   "interleaf-friction suspension slip; the fit will stall above the noise "
                                   "level (use about " + std::to_string(needed) + " knots, 0.1 m)");
        }
        const double sigma = std::sqrt(2 * M_PI * M_PI * a_r * spacing);
        const int first = static_cast<int>(spec.parameters.size());
        for (int i = 0; i < knots; ++i) {
          CalibrationParameter cp;
          cp.path = "road.roughness.elevation[" + std::to_string(i) + "]";
          cp.initial = 0.0;
          cp.lower = -0.2;
          cp.upper = 0.2;
          cp.relative_check = false;
          cp.prior_sigma = sigma;
          spec.parameters.push_back(cp);
          paths.push_back(cp.path);
          spec.priors.push_back({first + i, i == 0 ? -1 : first + i - 1, sigma});
        }
        continue;
      }
      if (base.road.roughness.model != RoughnessModel::kPsd)
        p.fail("fit", "fit: coefficient needs road.roughness.model: psd");
      path = "road.roughness.coefficient";
    }
    double current = 0;
    try {
      current = NumericValueAt(doc, path);
    } catch (const InputError&) {
      p.fail("path", "'" + path + "' names no numeric value in the config");
    }
    CalibrationParameter cp;
    cp.path = path;
    cp.initial = p.number("initial", Between(-1e300, 1e300), current);
    const std::vector<double> b = p.list("bounds", Between(-1e300, 1e300));
    if (b.size() != 2 || !(b[0] < b[1])) p.fail("bounds", "expected [lower, upper] with lower < upper");
    if (cp.initial < b[0] || cp.initial > b[1]) p.fail("initial", "must lie within bounds");
    cp.lower = b[0];
    cp.upper = b[1];
    if (std::find(paths.begin(), paths.end(), path) != paths.end()) p.fail("path", "'" + path + "' is listed twice");
    paths.push_back(path);
    spec.parameters.push_back(cp);
  }
  if (cal.has("loss")) {
    const MapReader l = cal.map("loss", {"type", "scale"});
    const std::string type = l.choice("type", {"none", "huber", "cauchy", "soft_l1"});
    spec.loss = type == "huber" ? LossType::kHuber : type == "cauchy" ? LossType::kCauchy
              : type == "soft_l1" ? LossType::kSoftL1 : LossType::kNone;
    const double factor = units == "microstrain" ? 1e-6 : 1.0;
    spec.loss_scale = l.number("scale", Positive("in the record's units"), 1.0) * factor;
    if (spec.loss != LossType::kNone && !l.has("scale")) l.fail("scale", "a robust loss needs a scale");
  }
  // A roughness profile fitted together with vehicle values: the road can
  // take up the vehicle (a rougher road on softer tires gives the same
  // forces). Measured on Ma Tau Wai Test 3 (docs/calibration.md): 60 knots,
  // no friction: tire 1.93e6 +- 0.36e6 (truth 3.25e6); 480 knots with
  // friction: tire 1.73e6 +- 0.05e6 (truth 2.6e6), unsprung mass at its bound.
  {
    bool profile = false, vehicle = false;
    for (const auto& cp : spec.parameters) {
      profile = profile || cp.path.rfind("road.roughness.elevation[", 0) == 0;
      vehicle = vehicle || cp.path.rfind("vehicles", 0) == 0;
    }
    if (profile && vehicle)
      setup.warnings.push_back(cal.path("parameters") +
                               ": a roughness profile fitted together with vehicle values: the road can take up "
                               "the vehicle's effect and the vehicle estimates (and their std devs) are not to be "
                               "trusted; fit the profile with the vehicle known, or the vehicle on a known road");
  }
  spec.max_iterations = cal.integer("max_iterations", 1, 10000, 50);
  spec.threads = cal.integer("threads", 0, 256, 0);
  spec.profile_tangent = cal.choice("profile_jacobian", {"tangent", "finite_difference"}, "tangent") == "tangent";
  if (cal.has("discretization_check")) {
    try {
      spec.discretization_check = cal.get("discretization_check").as<bool>();
    } catch (const YAML::Exception&) {
      cal.fail("discretization_check", "expected true or false");
    }
  }

  // The factory: substitute, re-validate. Values at both bounds must be valid.
  auto substituted = [work, paths](const std::vector<double>& values) {
    ConfigDocument d = work;
    d.root.reset(YAML::Clone(work.root));  // reset, not =: see above (it grew 0.5 GB per iteration)
    for (size_t j = 0; j < paths.size(); ++j)
      ApplyOverride(&d, paths[j] + "=" + Number17(values[j]), "calibration.parameters");
    return d;
  };
  setup.factory = [substituted](const std::vector<double>& values) { return ParseConfig(substituted(values)); };
  std::vector<double> lo, hi, init;
  for (const auto& p : spec.parameters) {
    lo.push_back(p.lower);
    hi.push_back(p.upper);
    init.push_back(p.initial);
  }
  try {
    setup.factory(lo);
    setup.factory(hi);
  } catch (const InputError& e) {
    throw InputError(std::string(e.what()) + " (at a calibration bound)");
  }
  const std::string config_dir = doc.directory;
  setup.emit = [substituted, config_dir](const std::vector<double>& values, const std::string& out_dir) {
    ConfigDocument d = substituted(values);
    // Relative file paths were relative to the config; make them relative to out_dir.
    auto rebase = [&](YAML::Node parent, const char* key) {
      if (!parent || !parent.IsMap() || !parent[key]) return;
      std::filesystem::path p(parent[key].as<std::string>());
      if (p.is_relative()) {
        const auto abs = std::filesystem::absolute(std::filesystem::path(config_dir) / p);
        parent[key] = std::filesystem::relative(abs, std::filesystem::absolute(out_dir)).string();
      }
    };
    if (d.root["calibration"] && d.root["calibration"]["measured"]) rebase(d.root["calibration"]["measured"], "file");
    if (d.root["identification"] && d.root["identification"]["measured"])
      rebase(d.root["identification"]["measured"], "file");
    if (d.root["road"] && d.root["road"]["roughness"]) rebase(d.root["road"]["roughness"], "file");
    YAML::Emitter e;
    e.SetDoublePrecision(17);
    e << d.root;
    return std::string("# Written by brvean calibrate: the input config with the calibrated values\n") +
           "# substituted (see calibration.yaml). Run it with: brvean simulate calibrated.yaml\n" + e.c_str() + "\n";
  };
  return setup;
}

}  // namespace brvean

namespace brvean {

IdentificationSetup LoadIdentification(const ConfigDocument& doc) {
  const std::vector<std::string> kRegularizationKeys = {"prior", "max_frequency", "order",
                                                        "weight", "scale",         "correlation_time"};
  const Context ctx{&doc.file, &doc.overridden};
  const MapReader top(ctx, doc.root, "", {"title", "bridge", "vehicles", "road", "analysis", "outputs",
                                          "calibration", "identification"});
  IdentificationSetup setup;
  setup.config = ParseConfig(doc);
  const MapReader id = top.map("identification", {"measured", "method", "regularization", "rate_hz", "estimate", "influence_lines", "influence_line_intervals"});
  std::string units;
  setup.record = ParseMeasured(ctx, id.map("measured", {"file", "units", "channels", "noise"}), doc, setup.config, &units);
  setup.method = id.choice("method", {"tikhonov", "moses"}, "tikhonov");
  if (id.has("regularization")) {
    const MapReader r = id.map("regularization", kRegularizationKeys);
    // The prior: auto (both, the larger evidence wins) unless stated, or
    // unless a key of the smooth prior (order, weight, correlation_time) is
    // given: SPEC.md's example `{order: 1, weight: gcv}` keeps its meaning.
    const bool smooth_keys = r.has("order") || r.has("weight") || r.has("correlation_time");
    const std::string prior = r.choice("prior", {"auto", "smooth", "spectral"}, smooth_keys ? "smooth" : "auto");
    setup.spec.prior = prior == "spectral" ? ForcePrior::kSpectral
                       : prior == "smooth" ? ForcePrior::kSmooth
                                           : ForcePrior::kAuto;
    if (setup.spec.prior == ForcePrior::kSpectral)
      for (const char* key : {"order", "weight", "correlation_time"})
        if (r.has(key)) r.fail(key, "applies to prior: smooth or auto (the spectral prior's line weights come from the evidence)");
    if (setup.spec.prior == ForcePrior::kSmooth && r.has("max_frequency"))
      r.fail("max_frequency", "applies to prior: spectral or auto");
    setup.spec.max_frequency = r.number("max_frequency", Positive("Hz"), 0.0);
    setup.spec.order = r.integer("order", 0, 2, 1);
    if (r.has("weight")) {
      const YAML::Node w = r.get("weight");
      if (w.IsScalar() && (w.Scalar() == "gcv" || w.Scalar() == "lcurve" || w.Scalar() == "discrepancy")) {
        setup.spec.rule = w.Scalar() == "gcv"      ? WeightRule::kGcv
                          : w.Scalar() == "lcurve" ? WeightRule::kLcurve
                                                   : WeightRule::kDiscrepancy;
        if (setup.spec.rule == WeightRule::kDiscrepancy && setup.record.noise.empty())
          r.fail("weight", "discrepancy needs the records' noise (identification.measured.noise)");
      } else {
        setup.spec.rule = WeightRule::kGiven;
        setup.spec.weight =
            r.number("weight", Positive("gcv, lcurve, discrepancy or a positive number (relative weight)"));
      }
    }
    setup.spec.scale_by_weight = r.choice("scale", {"static_weights", "none"}, "static_weights") == "static_weights";
    setup.spec.correlation_time =
        r.number("correlation_time", Between(0, 60, "s (0 = off)"), setup.spec.correlation_time);
  }
  setup.spec.rate_hz = id.number("rate_hz", Between(1, 1e5, "Hz"), 200.0);
  if (setup.spec.max_frequency >= 0.5 * setup.spec.rate_hz)
    id.map("regularization", kRegularizationKeys)
        .fail("max_frequency", "must be below the Nyquist frequency of rate_hz (" +
                                   std::to_string(0.5 * setup.spec.rate_hz) + " Hz)");
  if (id.has("estimate")) {
    const YAML::Node list = id.get("estimate");
    if (!list.IsSequence()) id.fail("estimate", "expected a list of speed, spacing, entry_time");
    for (size_t k = 0; k < list.size(); ++k) {
      const std::string where = id.path("estimate") + "[" + std::to_string(k) + "]";
      const std::string item = ToString(ctx, list[k], where);
      if (item == "speed") setup.estimate.speed = true;
      else if (item == "spacing") setup.estimate.spacing = true;
      else if (item == "entry_time") setup.estimate.entry_time = true;
      else Fail(ctx, list[k], where, "'" + item + "' is not one of speed, spacing, entry_time");
    }
    if (setup.config.vehicles.size() != 1)
      id.fail("estimate", "needs exactly one vehicle in the config (got " + std::to_string(setup.config.vehicles.size()) + ")");
    if (setup.estimate.spacing && setup.config.vehicles[0].model == VehicleModel::kSprungMass)
      id.fail("estimate", "spacing needs a vehicle with two or more axles");
  }
  if (id.has("influence_line_intervals") && !id.has("influence_lines"))
    id.fail("influence_line_intervals", "only used with influence_lines: calibrate");
  if (id.has("influence_lines")) {
    const std::string il = id.text("influence_lines");
    if (setup.method != "moses") id.fail("influence_lines", "only used by method: moses");
    if (il == "calibrate" && setup.config.vehicles.size() != 1)
      id.fail("influence_lines", "calibrate needs exactly one (known) vehicle in the config");
    setup.influence_lines = il;
    const int default_intervals = std::max(4, static_cast<int>(std::lround(setup.config.bridge.span / 2.0)));
    setup.influence_line_intervals = id.integer("influence_line_intervals", 4, 1000, default_intervals);
    if (id.has("influence_line_intervals") && il != "calibrate")
      id.fail("influence_line_intervals", "only used with influence_lines: calibrate");
    if (il != "model" && il != "calibrate") {
      std::filesystem::path file(il);
      if (file.is_relative()) file = std::filesystem::path(doc.directory) / file;
      if (!doc.read_files) id.fail("influence_lines", "reading files is disabled for this document");
      if (!std::filesystem::is_regular_file(file))
        id.fail("influence_lines", "'" + il + "' is not model, calibrate or an existing influence_lines.csv");
      const CsvTable t = ReadCsv(file.string());
      const int cx = t.require_column("x");
      RequireIncreasing(t, cx);
      const double span = setup.config.bridge.span;
      const Eigen::Index n = t.values.rows();
      if (n < 3 || std::abs(t.values(0, cx)) > 1e-6 * span || std::abs(t.values(n - 1, cx) - span) > 1e-6 * span)
        throw InputError(t.file + ": column 'x' must run from 0 to the span (" + FormatNumber(span) + " m)");
      InfluenceLineTable& table = setup.table;
      for (Eigen::Index r = 0; r < n; ++r) table.x.push_back(t.values(r, cx));
      table.values.resize(n, static_cast<int>(setup.record.channels.size()));
      for (size_t c = 0; c < setup.record.channels.size(); ++c) {
        table.channels.push_back(setup.record.channels[c]);
        table.values.col(c) = t.values.col(t.require_column(setup.record.channels[c]));
      }
    }
  }
  return setup;
}

}  // namespace brvean
