// The `analysis` and `outputs` sections. See sections.h.
#include <functional>
#include <set>

#include "config/sections.h"

namespace brvean {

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
  a->static_correction = r.boolean("static_correction", a->static_correction);
  a->free_vibration = r.number("free_vibration", Between(0, 1e4, "s"), a->free_vibration);
}

namespace {

std::string OutputName(const MapReader& r, std::set<std::string>* seen) {
  const std::string name = r.text("name");
  if (name.empty() || name.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                             "0123456789_-.") != std::string::npos)
    r.fail("name", "output names use letters, digits, '_', '-', '.' only (got '" + name + "')");
  if (!seen->insert(name).second) r.fail("name", "output name '" + name + "' is used twice");
  return name;
}

}  // namespace

void ParseOutputs(const MapReader& top, const BridgeConfig& bridge, OutputsConfig* o) {
  if (!top.has("outputs")) return;
  const MapReader r = top.map("outputs", {"sections", "deflections", "gauges", "accelerations", "reactions", "shears",
                                            "rotations", "envelopes"});
  const bool beam = bridge.type == BridgeType::kBeam;
  const BridgeExtent extent = bridge.extent();
  const Range along = extent.has_overhangs()
                          ? Between(extent.start(), extent.end(), "on the bridge, its overhangs included")
                          : Between(0, extent.length(), "on the span: 0 <= x <= span");
  auto each = [&](const std::string& key, const std::function<void(const MapReader&)>& f,
                  std::vector<std::string> allowed) {
    if (!r.has(key)) return;
    const YAML::Node list = r.get(key);
    if (!list.IsSequence()) r.fail(key, "expected a list");
    for (size_t k = 0; k < list.size(); ++k)
      f(MapReader(r.ctx(), list[k], r.path(key) + "[" + std::to_string(k) + "]", allowed));
  };
  std::set<std::string> names_s, names_d, names_g, names_a, names_r, names_v, names_t;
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
  each("accelerations", [&](const MapReader& m) {
    AccelerationOutput a{OutputName(m, &names_a), m.number("x", along), 0.0};
    if (!beam) a.y = m.number("y", Between(0, bridge.width, "on the deck: 0 <= y <= width"));
    o->accelerations.push_back(a);
  }, beam ? std::vector<std::string>{"name", "x"} : std::vector<std::string>{"name", "x", "y"});
  each("shears", [&](const MapReader& m) {
    o->shears.push_back({OutputName(m, &names_v), m.number("x", along)});
  }, {"name", "x"});
  each("rotations", [&](const MapReader& m) {
    RotationOutput t{OutputName(m, &names_t), m.number("x", along), 0.0};
    if (!beam) t.y = m.number("y", Between(0, bridge.width, "on the deck: 0 <= y <= width"), bridge.width / 2);
    o->rotations.push_back(t);
  }, beam ? std::vector<std::string>{"name", "x"} : std::vector<std::string>{"name", "x", "y"});
  o->envelopes = r.boolean("envelopes", false);
  const int lines = static_cast<int>(bridge.extent().supports().size());
  each("reactions", [&](const MapReader& m) {
    const std::string name = OutputName(m, &names_r);
    o->reactions.push_back({name, m.integer("support", 0, lines - 1, -1)});
    if (o->reactions.back().support < 0) m.fail("support", "required key is missing (0 = the support line at x = 0)");
  }, {"name", "support"});
}

}  // namespace brvean
