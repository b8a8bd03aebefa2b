// The `calibration` section: the measured record, the time shift, the
// parameters (config paths, or the roughness profile / coefficient), the
// loss and the solver settings; a factory that substitutes parameter values
// into the YAML tree and re-validates it, and the writer of calibrated.yaml.
// See calibration_config.h.
#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "brvean/errors.h"
#include "brvean/profile_fit.h"
#include "config/calibration_config.h"
#include "config/sections.h"

namespace brvean {

namespace {

void ParseTimeShift(const MapReader& cal, CalibrationSpec* out) {
  CalibrationSpec& spec = *out;
  if (cal.has("time_shift")) {
    const MapReader ts = cal.map("time_shift", {"initial", "bounds"});
    spec.fit_time_shift = true;
    spec.time_shift_initial = ts.number("initial", Between(-1e3, 1e3, "s"), 0.0);
    const std::vector<double> b = ts.list("bounds", Between(-1e3, 1e3, "s"));
    if (b.size() != 2 || !(b[0] < b[1]))
      ts.fail("bounds", "expected [lower, upper] with lower < upper");
    if (spec.time_shift_initial < b[0] || spec.time_shift_initial > b[1])
      ts.fail("initial", "must lie within bounds");
    spec.time_shift_lower = b[0];
    spec.time_shift_upper = b[1];
  }
}

// The parameters: config paths, or the roughness (its profile's knots, which
// rewrite road.roughness in `work`, or its coefficient).
void ParseParameters(const Context& ctx, const MapReader& cal, const ConfigDocument& doc,
                     const Config& base, ConfigDocument* work_doc,
                     std::vector<std::string>* paths_out, CalibrationSetup* setup_out) {
  CalibrationSetup& setup = *setup_out;
  CalibrationSpec& spec = setup.spec;
  ConfigDocument& work = *work_doc;
  std::vector<std::string>& paths = *paths_out;
  const YAML::Node plist = cal.require("parameters");
  if (!plist.IsSequence()) cal.fail("parameters", "expected a list of {path, initial, bounds}");
  for (size_t k = 0; k < plist.size(); ++k) {
    const std::string where = cal.path("parameters") + "[" + std::to_string(k) + "]";
    const MapReader p(ctx, plist[k], where, {"path", "initial", "bounds", "fit", "knots"});
    std::string path = p.text("path");
    if (p.has("fit")) {
      const std::string fit = p.choice("fit", {"profile", "coefficient"});
      if (path != "road.roughness") p.fail("fit", "'fit' applies to path road.roughness only");
      if (fit == "profile") {
        const int knots = p.integer("knots", 4, 2000, 60);
        const ProfileFit profile =
            MakeProfileFit(base, knots, static_cast<int>(spec.parameters.size()));
        YAML::Node rough;
        rough["model"] = "knots";
        rough["coefficient"] = Number17(profile.road.coefficient);
        for (int i = 0; i < knots; ++i) {
          rough["x"].push_back(Number17(profile.road.profile_x[i]));
          rough["elevation"].push_back("0");
        }
        work.root["road"]["roughness"] = rough;
        if (profile.coarse_for_friction) {
          char spacing[32];
          std::snprintf(spacing, sizeof spacing, "%.2f", profile.spacing);
          setup.warnings.push_back(
              p.path("knots") + ": a knot spacing of " + spacing +
              " m cannot represent the short roughness wavelengths that make an "
              "interleaf-friction suspension slip; the fit will stall above the noise "
              "level (use about " +
              std::to_string(profile.knots_for_friction) + " knots, 0.1 m)");
        }
        for (const CalibrationParameter& cp : profile.parameters) {
          spec.parameters.push_back(cp);
          paths.push_back(cp.path);
        }
        spec.priors.insert(spec.priors.end(), profile.priors.begin(), profile.priors.end());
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
    if (b.size() != 2 || !(b[0] < b[1]))
      p.fail("bounds", "expected [lower, upper] with lower < upper");
    if (cp.initial < b[0] || cp.initial > b[1]) p.fail("initial", "must lie within bounds");
    cp.lower = b[0];
    cp.upper = b[1];
    if (std::find(paths.begin(), paths.end(), path) != paths.end())
      p.fail("path", "'" + path + "' is listed twice");
    paths.push_back(path);
    spec.parameters.push_back(cp);
  }
}

// Gains and offsets, the loss, the solver's settings.
void ParseSolver(const MapReader& cal, const std::string& units, CalibrationSetup* setup_out) {
  CalibrationSetup& setup = *setup_out;
  CalibrationSpec& spec = setup.spec;
  spec.channel_gains = cal.boolean("channel_gains", false);
  spec.channel_offsets = cal.boolean("channel_offsets", false);
  if (cal.has("channel_gain_std") && !spec.channel_gains)
    cal.fail("channel_gain_std", "applies with channel_gains: true");
  spec.channel_gain_std = cal.number(
      "channel_gain_std",
      {0.0, 0.5, true, false, "the gains' std dev about 1, e.g. 0.05 (gauge factor +-5%)"}, 0.05);
  if (spec.parameters.empty() && !spec.fit_time_shift && !spec.channel_gains &&
      !spec.channel_offsets)
    cal.fail("parameters",
             "nothing to fit (no parameters, no time_shift, no channel gains or offsets)");
  if (cal.has("loss")) {
    const MapReader l = cal.map("loss", {"type", "scale"});
    const std::string type = l.choice("type", {"none", "huber", "cauchy", "soft_l1"});
    spec.loss = type == "huber"     ? LossType::kHuber
                : type == "cauchy"  ? LossType::kCauchy
                : type == "soft_l1" ? LossType::kSoftL1
                                    : LossType::kNone;
    const double factor = units == "microstrain" ? 1e-6 : 1.0;
    spec.loss_scale = l.number("scale", Positive("in the record's units"), 1.0) * factor;
    if (spec.loss != LossType::kNone && !l.has("scale"))
      l.fail("scale", "a robust loss needs a scale");
  }
  // A roughness profile fitted together with vehicle values: the road can
  // take up the vehicle (a rougher road on softer tires gives the same
  // forces). Measured on Ma Tau Wai Test 3 (docs/calibration.md): 60 knots,
  // no friction: tire 1.93e6 +- 0.36e6 (truth 3.25e6); 480 knots with
  // friction: tire 1.73e6 +- 0.05e6 (truth 2.6e6), unsprung mass at its bound.
  {
    bool profile = false, vehicle = false;
    for (const auto& cp : spec.parameters) {
      profile = profile || cp.road_knot >= 0;
      vehicle = vehicle || cp.path.rfind("vehicles", 0) == 0;
    }
    if (profile && vehicle)
      setup.warnings.push_back(
          cal.path("parameters") +
          ": a roughness profile fitted together with vehicle values: the road can take up "
          "the vehicle's effect and the vehicle estimates (and their std devs) are not to be "
          "trusted; fit the profile with the vehicle known, or the vehicle on a known road");
  }
  spec.max_iterations = cal.integer("max_iterations", 1, 10000, 50);
  spec.threads = cal.integer("threads", 0, 256, 0);
  spec.profile_tangent =
      cal.choice("profile_jacobian", {"tangent", "finite_difference"}, "tangent") == "tangent";
  spec.bridge_perturbation = cal.choice("bridge_jacobian", {"perturbation", "preparation"},
                                        "perturbation") == "perturbation";
  spec.discretization_check = cal.boolean("discretization_check", spec.discretization_check);
}

// The factory (substitute, re-validate; values at both bounds must be valid)
// and the writer of calibrated.yaml.
void MakeFactory(const ConfigDocument& work, const std::vector<std::string>& paths,
                 const std::string& config_dir, CalibrationSetup* setup_out) {
  CalibrationSetup& setup = *setup_out;
  const CalibrationSpec& spec = setup.spec;
  auto substituted = [work, paths](const std::vector<double>& values) {
    ConfigDocument d = work;
    d.root.reset(YAML::Clone(work.root));  // reset, not =: see above (it grew 0.5 GB per iteration)
    for (size_t j = 0; j < paths.size(); ++j)
      ApplyOverride(&d, paths[j] + "=" + Number17(values[j]), "calibration.parameters");
    return d;
  };
  setup.factory = [substituted](const std::vector<double>& values) {
    return ParseConfig(substituted(values));
  };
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
  setup.emit = [substituted, config_dir](const std::vector<double>& values,
                                         const std::string& out_dir) {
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
    if (d.root["calibration"] && d.root["calibration"]["measured"])
      rebase(d.root["calibration"]["measured"], "file");
    if (d.root["identification"] && d.root["identification"]["measured"])
      rebase(d.root["identification"]["measured"], "file");
    if (d.root["road"] && d.root["road"]["roughness"]) rebase(d.root["road"]["roughness"], "file");
    YAML::Emitter e;
    e.SetDoublePrecision(17);
    e << d.root;
    return std::string(
               "# Written by brvean calibrate: the input config with the calibrated values\n") +
           "# substituted (see calibration.yaml). Run it with: brvean simulate calibrated.yaml\n" +
           e.c_str() + "\n";
  };
}

}  // namespace

CalibrationSetup LoadCalibration(const ConfigDocument& doc, bool without_record) {
  const Context ctx{&doc.file, &doc.overridden, &doc.origins};
  const MapReader top(ctx, doc.root, "", TopLevelKeys());
  const Config base = ParseConfig(doc);
  const MapReader cal = top.map("calibration", CalibrationKeys());
  CalibrationSetup setup;
  std::string units;
  if (!without_record)
    setup.record = ParseMeasured(ctx, cal.map("measured", {"file", "units", "channels", "noise"}),
                                 doc, base, &units);
  ParseTimeShift(cal, &setup.spec);
  std::vector<std::string> paths;
  ConfigDocument work =
      doc;  // the document the factory edits (a roughness fit rewrites road.roughness)
  work.root.reset(YAML::Clone(doc.root));  // reset, not =: yaml-cpp's operator= would make doc.root
                                           // alias (and grow with) the clone
  ParseParameters(ctx, cal, doc, base, &work, &paths, &setup);
  ParseSolver(cal, units, &setup);
  MakeFactory(work, paths, doc.directory, &setup);
  return setup;
}

}  // namespace brvean
