// The `plan` section: see plan_config.h.
#include <filesystem>

#include "brvean/errors.h"
#include "config/plan_config.h"
#include "config/sections.h"
#include "config/yaml_reader.h"

namespace brvean {
namespace {

std::vector<std::string> Names(const MapReader& m, const std::string& key) {
  std::vector<std::string> out;
  const YAML::Node list = m.get(key);
  if (!list) return out;
  if (!list.IsSequence() || list.size() == 0) m.fail(key, "expected a list of output names");
  for (size_t k = 0; k < list.size(); ++k)
    out.push_back(ToString(m.ctx(), list[k], m.path(key) + "[" + std::to_string(k) + "]"));
  return out;
}

// noise: a fraction of each channel's mean |response|, or per kind in SI
// (strain, moment, ...) with `fraction` for the kinds not named.
void ReadNoise(const MapReader& plan, PlanSpec* spec) {
  const YAML::Node n = plan.get("noise");
  if (!n) return;
  if (n.IsScalar()) {
    spec->noise_fraction =
        plan.number("noise", Range{0, 10, true, true, "a fraction of the response, e.g. 0.02"});
    return;
  }
  const std::vector<std::string> kinds = {"fraction", "strain", "moment",  "deflection",
                                          "reaction", "shear",  "rotation"};
  const MapReader m = plan.map("noise", kinds);
  spec->noise_fraction =
      m.number("fraction", Range{0, 10, true, true, "a fraction of the response, e.g. 0.02"},
               spec->noise_fraction);
  for (size_t k = 1; k < kinds.size(); ++k)
    if (m.has(kinds[k]))
      spec->noise_si[kinds[k]] =
          m.number(kinds[k], Positive("SI std dev per sample: strain e.g. 2e-6, moment N m"));
}

// plan.vehicles: entries as in the config's vehicles list (an include of the
// vehicle library, a model with its keys), read by the vehicles' own reader
// on a copy of the document whose vehicles they are; each labelled by its
// include file's stem, else its model.
void ReadVehicles(const ConfigDocument& doc, const MapReader& plan, PlanSpec* spec) {
  const YAML::Node list = plan.get("vehicles");
  if (!list) return;
  if (!list.IsSequence() || list.size() == 0)
    plan.fail(
        "vehicles",
        "expected a list of vehicles (as the config's vehicles: {include: vehicles/x.yaml, ...})");
  ConfigDocument copy = doc;
  copy.root = YAML::Clone(doc.root);
  YAML::Node vehicles = YAML::Clone(list);
  // Each entry without a speed drives at the config's first vehicle's
  // (plan.speeds, if given, replaces it anyway).
  const YAML::Node own = doc.root["vehicles"];
  for (size_t k = 0; k < vehicles.size(); ++k)
    if (vehicles[k].IsMap() && !vehicles[k]["speed"] && own && own.IsSequence() && own.size() > 0 &&
        own[0]["speed"])
      vehicles[k]["speed"] = own[0]["speed"];
  copy.root["vehicles"] = vehicles;
  copy.root.remove("plan");
  Config c;
  try {
    ExpandVehicleIncludes(&copy);
    c = ParseConfig(copy);
  } catch (const InputError& e) {
    // The vehicles' own reader names them vehicles[i]: they are plan.vehicles[i].
    std::string m = e.what();
    const size_t at = m.find(": vehicles[");
    if (at != std::string::npos) m.replace(at, 11, ": plan.vehicles[");
    throw InputError(m);
  }
  spec->vehicles = c.vehicles;
  for (size_t k = 0; k < list.size(); ++k) {
    std::string label = c.vehicles[k].model;
    if (list[k].IsMap() && list[k]["include"] && list[k]["include"].IsScalar())
      label = std::filesystem::path(list[k]["include"].as<std::string>()).stem().string();
    spec->vehicle_names.push_back(label);
  }
}

}  // namespace

PlanSetup LoadPlan(const ConfigDocument& doc) {
  const Context ctx{&doc.file, &doc.overridden, &doc.origins};
  const MapReader top(ctx, doc.root, "", TopLevelKeys());
  PlanSetup setup;
  setup.config = ParseConfig(doc);
  if (!top.has("plan"))
    top.fail("plan", "brvean plan needs a plan section (channels, noise, ...; docs/plan.md)");
  const MapReader plan =
      top.map("plan", {"channels", "noise", "record_rate", "rate", "roads", "noise_factors",
                       "confidence", "search", "threads", "simulated_tests", "wim", "calibration",
                       "speeds", "vehicles"});
  PlanSpec& s = setup.spec;
  s.channels = Names(plan, "channels");
  ReadNoise(plan, &s);
  s.record_rate_hz =
      plan.number("record_rate", Between(1, 1e6, "Hz, the logger's rate"), s.record_rate_hz);
  s.rate_hz = plan.number("rate", Between(1, 1e5, "Hz, the identification's rate"), s.rate_hz);
  if (s.rate_hz > s.record_rate_hz)
    plan.fail("rate", "must not exceed record_rate (the record is averaged to it)");
  s.roads = plan.integer("roads", 2, 64, s.roads);
  if (plan.has("noise_factors"))
    s.noise_factors =
        plan.list("noise_factors", Range{0, 1e6, true, true, "multiples of the noise"});
  s.confidence = plan.number("confidence", Range{0.5, 1, true, true, "e.g. 0.95"}, s.confidence);
  s.threads = plan.integer("threads", 0, 4096, 0);
  if (plan.has("speeds")) {
    s.speeds = plan.list("speeds", Range{0, 150, true, false, "m/s"});
    if (s.speeds.empty() || s.speeds.size() > 16)
      plan.fail("speeds", "expected 1 to 16 speeds (m/s)");
  }
  ReadVehicles(doc, plan, &s);
  if (s.vehicles.size() > 16) plan.fail("vehicles", "at most 16 vehicles");
  s.simulated_tests = plan.integer("simulated_tests", 0, 64, s.simulated_tests);
  if (plan.has("wim")) {
    const MapReader wim = plan.map("wim", {"detectors", "smoothing", "threshold"});
    s.wim_detectors = Names(wim, "detectors");
    if (s.wim_detectors.empty())
      wim.fail("detectors", "expected the axle detectors' output names (near the supports)");
    s.wim_smoothing =
        wim.number("smoothing", Range{0, 1, true, false, "s, e.g. 0.004"}, s.wim_smoothing);
    s.wim_threshold = wim.number(
        "threshold", Range{0, 1000, true, false, "robust std devs, e.g. 8"}, s.wim_threshold);
  }
  if (plan.boolean("calibration", false)) {
    if (!top.has("calibration"))
      plan.fail("calibration",
                "needs the config's calibration section (its parameters; no measured record)");
    setup.calibration = LoadCalibration(doc, true);
  }
  if (plan.has("search")) {
    const MapReader search = plan.map("search", {"candidates", "budget", "criterion"});
    s.candidates = Names(search, "candidates");
    if (s.candidates.empty())
      search.fail("candidates", "expected a list of output names to choose from");
    s.budget = search.integer("budget", 1, static_cast<int>(s.candidates.size()), 0);
    if (!search.has("budget")) search.fail("budget", "how many of the candidates to choose");
    s.criterion = search.choice("criterion", {"dynamic", "static"}, "dynamic") == "static"
                      ? PlanCriterion::kStatic
                      : PlanCriterion::kDynamic;
  }
  if (s.channels.empty() && s.candidates.empty())
    plan.fail("channels",
              "give the proposed layout (channels) or a search (search.candidates, search.budget)");
  ValidatePlanSpec(setup.config, s);
  return setup;
}

}  // namespace brvean
