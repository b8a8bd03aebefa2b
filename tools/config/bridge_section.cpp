// The `bridge` section: beam or slab-on-girder deck, damping. See sections.h.
#include <algorithm>

#include "config/sections.h"

namespace brvean {
namespace {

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
  g->eccentricity = r.per_item("eccentricity", n, Between(-20, 20, "SI units expected (m)"), "girder");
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

// One rotational stiffness: N m/rad >= 0, or .inf (clamped).
double RotationalStiffness(const Context& ctx, const YAML::Node& node, const std::string& at) {
  if (node.IsScalar()) {
    const std::string v = node.Scalar();
    if (v == ".inf" || v == ".Inf" || v == ".INF" || v == "+.inf" || v == "inf") return INFINITY;
  }
  return ToNumber(ctx, node, at,
                  Between(0, 1e16, "SI units expected (N m/rad per support, 0 pinned, .inf clamped), e.g. 1.0e9"));
}

// bearings.rotational_stiffness: one value, one per support line, or one
// list per support line with one value per girder.
void ParseRotationalStiffness(const MapReader& m, size_t lines, BridgeConfig* b) {
  const YAML::Node list = m.get("rotational_stiffness");
  const std::string at = m.path("rotational_stiffness");
  if (!list.IsSequence()) {
    b->rotational_stiffness = {RotationalStiffness(m.ctx(), list, at)};
    return;
  }
  const bool nested = list.size() > 0 && list[0].IsSequence();
  if (list.size() != lines && (nested || list.size() != 1))
    m.fail("rotational_stiffness", "one value, one per support line (" + std::to_string(lines) +
                                       "), or on a deck one list per support line with one value per girder");
  for (size_t line = 0; line < list.size(); ++line) {
    const std::string item = at + "[" + std::to_string(line) + "]";
    if (!nested) {
      b->rotational_stiffness.push_back(RotationalStiffness(m.ctx(), list[line], item));
      continue;
    }
    if (!list[line].IsSequence()) Fail(m.ctx(), list[line], item, "expected a list of rotational stiffnesses, one per girder");
    b->rotational_stiffness_per_girder.emplace_back();
    for (size_t g = 0; g < list[line].size(); ++g)
      b->rotational_stiffness_per_girder.back().push_back(
          RotationalStiffness(m.ctx(), list[line][g], item + "[" + std::to_string(g) + "]"));
  }
}

// span: L (one span) or spans: [L1, L2, ...] with continuity; bearings.
void ParseSpans(const MapReader& r, BridgeConfig* b) {
  if (r.has("span") && r.has("spans"))
    r.fail("spans", "give span (one span) or spans (a list of span lengths), not both");
  if (!r.has("spans")) {  // span, required
    b->span = r.number("span", kSpan);
  } else {
    b->spans = r.list("spans", kSpan);
    if (b->spans.empty()) r.fail("spans", "expected at least one span length");
    b->span = 0;
    for (double l : b->spans) b->span += l;
  }
  if (r.has("overhangs")) {  // [left, right]: the structure beyond the end supports
    const std::vector<double> o = r.list("overhangs", Between(0, 1e3, "m beyond the first / last support line"));
    if (o.size() != 2) r.fail("overhangs", "expected [left, right] (m beyond the first and the last support line)");
    b->overhang_left = o[0];
    b->overhang_right = o[1];
  }
  const std::string continuity = r.choice("continuity", {"continuous", "simple"}, "continuous");
  b->continuity = continuity == "simple" ? Continuity::kSimple : Continuity::kContinuous;
  if (r.has("segments")) {
    const YAML::Node list = r.get("segments");
    if (!list.IsSequence()) r.fail("segments", "expected a list of {from, to, stiffness_factor, mass_factor}");
    const Range along = Between(-b->overhang_left, b->span + b->overhang_right,
                                "on the bridge: 0 <= x <= its length (with its overhangs)");
    for (size_t k = 0; k < list.size(); ++k) {
      const MapReader m(r.ctx(), list[k], r.path("segments") + "[" + std::to_string(k) + "]",
                        {"from", "to", "stiffness_factor", "factor", "mass_factor"});
      BridgeConfig::Segment seg;
      seg.from = m.number("from", along);
      seg.to = m.number("to", along);
      if (!(seg.to > seg.from)) m.fail("to", "must be greater than from");
      // `factor` is the stiffness factor's short name; a segment changes the
      // stiffness, the mass or both.
      if (m.has("factor") && m.has("stiffness_factor")) m.fail("factor", "give stiffness_factor or factor, not both");
      const std::string key = m.has("factor") ? "factor" : "stiffness_factor";
      if (!m.has(key) && !m.has("mass_factor"))
        m.fail("stiffness_factor", "required key is missing (a segment needs stiffness_factor or mass_factor)");
      seg.stiffness_factor = m.number(key, {0.0, 10.0, true, false, "a multiplier of EI, e.g. 0.8"}, 1.0);
      seg.mass_factor = m.number("mass_factor", {0.0, 10.0, true, false, "a multiplier of the mass, e.g. 1.1"}, 1.0);
      b->segments.push_back(seg);
    }
  }
  if (r.has("bearings")) {
    const MapReader m = r.map("bearings", {"stiffness", "rotational_stiffness"});
    const size_t lines = b->spans.empty() ? 2 : b->spans.size() + 1;
    if (m.has("rotational_stiffness")) ParseRotationalStiffness(m, lines, b);
    if (!m.has("stiffness")) {
      if (!m.has("rotational_stiffness"))
        m.fail("stiffness", "bearings need stiffness (vertical, N/m) or rotational_stiffness (N m/rad)");
      return;
    }
    const Range k = Between(1e3, 1e13, "SI units expected (N/m per bearing), e.g. 2.0e9");
    const YAML::Node list = m.get("stiffness");
    if (list.IsSequence() && list.size() > 0 && list[0].IsSequence()) {  // per support line, per girder
      if (list.size() != lines)
        m.fail("stiffness", "a list of lists needs one list per support line (" + std::to_string(lines) + ")");
      for (size_t line = 0; line < list.size(); ++line) {
        const std::string at = m.path("stiffness") + "[" + std::to_string(line) + "]";
        if (!list[line].IsSequence())
          Fail(r.ctx(), list[line], at, "expected a list of bearing stiffnesses, one per girder");
        b->bearing_stiffness_per_girder.emplace_back();
        for (size_t g = 0; g < list[line].size(); ++g)
          b->bearing_stiffness_per_girder.back().push_back(
              ToNumber(r.ctx(), list[line][g], at + "[" + std::to_string(g) + "]", k));
      }
      return;
    }
    b->bearing_stiffness = list.IsSequence() ? m.list("stiffness", k) : std::vector<double>{m.number("stiffness", k)};
    if (b->bearing_stiffness.size() != 1 && b->bearing_stiffness.size() != lines)
      m.fail("stiffness", "one value, one per support line (" + std::to_string(lines) +
                              "), or on a deck one list per support line with one value per girder");
  }
}

// diaphragms: [{x, area, inertia, inertia_lateral, eccentricity, youngs_modulus, ...}]
void ParseDiaphragms(const MapReader& r, BridgeConfig* b) {
  const YAML::Node list = r.get("diaphragms");
  if (!list.IsSequence()) r.fail("diaphragms", "expected a list of {x, area, inertia, eccentricity, youngs_modulus, density}");
  const Range m4 = Between(1e-12, 1e3, "SI units expected (m^4)");
  for (size_t k = 0; k < list.size(); ++k) {
    const MapReader m(r.ctx(), list[k], r.path("diaphragms") + "[" + std::to_string(k) + "]",
                      {"x", "area", "inertia", "inertia_lateral", "eccentricity", "torsion_ratio", "torsion_constant",
                       "youngs_modulus", "shear_modulus", "density"});
    BridgeConfig::Diaphragm d;
    d.x = m.number("x", Between(0, b->span, "on the bridge: 0 <= x <= its length (the deck's centre line)"));
    d.area = m.number("area", Between(1e-6, 100, "SI units expected (m^2)"));
    d.inertia = m.number("inertia", m4);
    // Lateral bending of a cross-beam is carried mostly by the deck's membrane;
    // without a value it is taken equal to the vertical one (an assumption).
    d.inertia_lateral = m.number("inertia_lateral", m4, d.inertia);
    d.eccentricity = m.number("eccentricity", Between(0, 20, "SI units expected (m)"));
    if (m.has("torsion_ratio") && m.has("torsion_constant"))
      m.fail("torsion_constant", "give torsion_ratio or torsion_constant, not both");
    if (m.has("torsion_constant")) d.torsion_constant = m.number("torsion_constant", m4);
    else d.torsion_ratio = m.number("torsion_ratio", Between(1e-6, 100), 0.10);  // as the girders' default
    d.youngs_modulus = m.number("youngs_modulus", kModulus);
    if (m.has("shear_modulus")) d.shear_modulus = m.number("shear_modulus", kModulus);
    d.density = m.number("density", kDensity);
    b->diaphragms.push_back(d);
  }
}

}  // namespace

void ParseBridge(const MapReader& top, BridgeConfig* b) {
  const YAML::Node node = top.require("bridge");
  // Peek at the type to know which keys are allowed.
  const MapReader probe(top.ctx(), node, "bridge",
                        {"type", "span", "spans", "continuity", "bearings", "segments", "overhangs", "width", "deck",
                         "girders", "skew", "support_twist", "diaphragms", "added_mass", "mesh", "flexural_rigidity",
                         "youngs_modulus", "inertia", "mass_per_length", "bottom_fibre", "damping"});
  const std::string type = probe.choice("type", {"slab_on_girder", "beam"});
  const bool beam = type == "beam";
  const std::vector<std::string> allowed =
      beam ? std::vector<std::string>{"type", "span", "spans", "continuity", "bearings", "segments", "overhangs",
                                      "flexural_rigidity",
                                      "youngs_modulus", "inertia", "mass_per_length", "bottom_fibre", "mesh",
                                      "damping"}
           : std::vector<std::string>{"type",  "span",     "spans",         "continuity", "bearings",
                                      "segments", "overhangs", "width",      "deck",          "girders",
                                      "skew",  "support_twist", "diaphragms", "added_mass", "mesh",
                                      "damping"};
  RefuseKeysOutside(top.ctx(), node, "bridge", allowed, "not used by bridge type " + type + " (see docs/config.md, section bridge)",
                    false);
  const MapReader r(top.ctx(), node, "bridge", allowed);
  b->type = beam ? BridgeType::kBeam : BridgeType::kSlabOnGirder;
  ParseSpans(r, b);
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
    b->skew = r.number("skew", Between(-60, 60, "degrees between the support lines and the y axis, |skew| <= 60"), 0.0);
    b->support_twist_free = r.choice("support_twist", {"held", "free"}, "held") == "free";
    if (r.has("diaphragms")) ParseDiaphragms(r, b);
    if (r.has("mesh")) {
      const MapReader m = r.map("mesh", {"longitudinal", "transverse"});
      b->mesh_longitudinal = m.integer("longitudinal", 1, 100000, 20);
      b->mesh_transverse = m.integer("transverse", 1, 100000, 8);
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


}  // namespace brvean
