// The `road` section: approach and roughness (none, PSD, ISO 8608, a measured
// profile file, calibration knots). See sections.h.
#include <filesystem>

#include "config/sections.h"
#include "io/csv_table.h"

namespace brvean {

namespace {

// road.features: [{type: step | ramp | bump | sine, x, ...}], each type's keys.
void ParseFeatures(const MapReader& r, std::vector<RoadFeature>* out) {
  const YAML::Node list = r.get("features");
  if (!list.IsSequence()) r.fail("features", "expected a list of {type: step | ramp | bump | sine, x, ...}");
  const Range metres = Between(1e-3, 1e4, "m");
  const Range height = Between(-0.5, 0.5, "m, upward (a few mm for a joint, cm for a bump)");
  for (size_t k = 0; k < list.size(); ++k) {
    const std::string at = r.path("features") + "[" + std::to_string(k) + "]";
    const MapReader probe(r.ctx(), list[k], at, {"type", "x", "length", "height", "wavelength", "amplitude"});
    const std::string type = probe.choice("type", {"step", "ramp", "bump", "sine"});
    const std::vector<std::string> keys =
        type == "step"   ? std::vector<std::string>{"type", "x", "height"}
        : type == "sine" ? std::vector<std::string>{"type", "x", "length", "wavelength", "amplitude"}
                         : std::vector<std::string>{"type", "x", "length", "height"};
    const MapReader m(r.ctx(), list[k], at, keys);
    RoadFeature f;
    f.type = type == "step" ? RoadFeature::Type::kStep
             : type == "ramp" ? RoadFeature::Type::kRamp
             : type == "bump" ? RoadFeature::Type::kBump
                              : RoadFeature::Type::kSine;
    f.x = m.number("x", Between(-1e4, 1e4, "m along the road (the bridge from 0)"));
    if (type != "step") f.length = m.number("length", metres);
    if (type == "sine") {
      f.wavelength = m.number("wavelength", metres);
      f.height = m.number("amplitude", height);
    } else {
      f.height = m.number("height", height);
    }
    out->push_back(f);
  }
}

}  // namespace

void ParseRoad(const MapReader& top, const std::string& config_dir, bool read_files, RoadConfig* road) {
  if (!top.has("road")) return;
  const MapReader r = top.map("road", {"approach", "roughness", "features"});
  road->approach = r.number("approach", Between(0, 1e4, "m"), road->approach);
  if (r.has("features")) ParseFeatures(r, &road->roughness.features);
  if (!r.has("roughness")) return;
  const YAML::Node node = r.require("roughness");
  const MapReader probe(r.ctx(), node, "road.roughness",
                        {"model", "coefficient", "exponent", "band", "terms", "seed", "class",
                         "gd0", "file", "convention", "x", "elevation", "random_level", "tyre_patch"});
  const std::string model = probe.choice("model", {"none", "psd", "iso8608", "profile", "knots"});
  std::vector<std::string> allowed = {"model"};
  // `none` tolerates the other models' keys, so `--set road.roughness.model=none`
  // switches a configured roughness off.
  if (model == "none")
    allowed = {"model", "coefficient", "exponent", "band",       "terms",     "seed",       "class",
               "gd0",   "file",        "convention", "x", "elevation", "random_level", "tyre_patch"};
  if (model == "psd")
    allowed.insert(allowed.end(), {"coefficient", "exponent", "band", "terms", "seed", "convention", "tyre_patch"});
  if (model == "iso8608")
    allowed.insert(allowed.end(),
                   {"class", "gd0", "band", "terms", "seed", "convention", "random_level", "tyre_patch"});
  if (model == "profile") allowed.insert(allowed.end(), {"file", "tyre_patch"});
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
    c.random_level = q.boolean("random_level", false);
    if (c.random_level && c.gd0) q.fail("random_level", "draws G_d(n0) within the class; not with gd0 given");
  }
  if (model != "none" && model != "knots")
    c.tyre_patch = q.number("tyre_patch", Between(0, 2, "m, the tyre's contact length (e.g. 0.24)"), 0.0);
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
    const std::string problem = InputFileProblem(p.string());
    if (!problem.empty()) q.fail("file", "profile file '" + p.string() + "': " + problem);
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

}  // namespace brvean
