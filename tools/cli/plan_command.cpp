// brvean plan: the expected accuracy of a sensor layout, and the search for
// the best one (docs/plan.md).
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include "brvean/errors.h"
#include "brvean/instrumentation_plan.h"
#include "cli/commands.h"
#include "config/plan_config.h"
#include "io/output_set.h"

namespace brvean {
namespace {

void WriteAxles(const std::vector<PlanAxle>& axles, YAML::Emitter& y) {
  y << YAML::Key << "axles" << YAML::Value << YAML::BeginSeq;
  for (const PlanAxle& a : axles) {
    y << YAML::Flow << YAML::BeginMap << YAML::Key << "axle" << YAML::Value << a.axle;
    y << YAML::Key << "static_load" << YAML::Value << a.static_load;
    y << YAML::Key << "static_error" << YAML::Value << a.static_error;
    y << YAML::Key << "dynamic_rms" << YAML::Value << a.dynamic_rms;
    y << YAML::Key << "dynamic_error_known_vehicle" << YAML::Value << a.dynamic_known_vehicle;
    if (std::isfinite(a.dynamic_default_prior))
      y << YAML::Key << "dynamic_error_default_prior" << YAML::Value << a.dynamic_default_prior;
    y << YAML::EndMap;
  }
  y << YAML::EndSeq;
}

// A layout: its channels and the means over the scenarios, then each
// scenario's own numbers.
void WriteLayout(const PlanLayout& l, YAML::Emitter& y) {
  y << YAML::BeginMap;
  y << YAML::Key << "channels" << YAML::Value << YAML::Flow << l.channels;
  y << YAML::Key << "noise" << YAML::Value << YAML::Flow << l.noise;
  y << YAML::Key << "noise_factor" << YAML::Value << l.noise_factor;
  y << YAML::Key << "gross_weight_error" << YAML::Value << l.gross_error;
  y << YAML::Key << "gross_weight_class" << YAML::Value << l.gross_class;
  y << YAML::Key << "static_error_mean" << YAML::Value << l.static_mean;
  y << YAML::Key << "dynamic_error_mean" << YAML::Value << l.dynamic_mean;
  y << YAML::Key << "scenarios" << YAML::Value << YAML::BeginSeq;
  for (const PlanScenario& sc : l.scenarios) {
    y << YAML::BeginMap << YAML::Key << "vehicle" << YAML::Value << sc.vehicle;
    y << YAML::Key << "speed" << YAML::Value << sc.speed;
    y << YAML::Key << "gross_weight_error" << YAML::Value << sc.gross_error;
    y << YAML::Key << "gross_weight_class" << YAML::Value << sc.gross_class;
    y << YAML::Key << "static_error_mean" << YAML::Value << sc.static_mean;
    y << YAML::Key << "dynamic_error_mean" << YAML::Value << sc.dynamic_mean;
    WriteAxles(sc.axles, y);
    y << YAML::EndMap;
  }
  y << YAML::EndSeq << YAML::EndMap;
}

// One row per layout: its size, noise factor and errors (means over axles).
Matrix CurveRows(const std::vector<PlanLayout>& layouts) {
  Matrix m(static_cast<Eigen::Index>(layouts.size()), 5);
  for (size_t k = 0; k < layouts.size(); ++k) {
    const PlanLayout& l = layouts[k];
    m.row(static_cast<Eigen::Index>(k)) << static_cast<double>(l.channels.size()), l.noise_factor,
        l.static_mean, l.gross_error, l.dynamic_mean;
  }
  return m;
}

void WriteDetectors(const PlanSpec& s, const std::vector<PlanDetector>& detectors,
                    YAML::Emitter& y) {
  y << YAML::Key << "wim" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "smoothing" << YAML::Value << s.wim_smoothing << YAML::Key << "threshold"
    << YAML::Value << s.wim_threshold;
  y << YAML::Key << "smallest_axle_note" << YAML::Value
    << "N: the lightest axle whose detector signal (the channel's smoothed derivative) reaches "
       "`threshold` robust std devs of the detector's noise, at the vehicle's speed (wim pairs an "
       "axle's entry and exit events: the larger of the two detectors' limits holds)";
  y << YAML::Key << "detectors" << YAML::Value << YAML::BeginSeq;
  for (const PlanDetector& d : detectors) {
    y << YAML::Flow << YAML::BeginMap << YAML::Key << "channel" << YAML::Value << d.channel
      << YAML::Key << "vehicle" << YAML::Value << d.vehicle << YAML::Key << "speed" << YAML::Value
      << d.speed << YAML::Key << "noise" << YAML::Value << d.noise << YAML::Key << "smallest_axle"
      << YAML::Value << d.smallest_axle << YAML::EndMap;
  }
  y << YAML::EndSeq << YAML::EndMap;
}

void WriteCalibration(const PlanCalibration& c, YAML::Emitter& y) {
  y << YAML::Key << "calibration" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "note" << YAML::Value
    << "calibrate on one simulated crossing of the layout (the model at the parameters' initial "
       "values, the "
       "layout's noise drawn): std_dev_noise from the Fisher information at the optimum, std_dev "
       "with the "
       "discretisation error";
  y << YAML::Key << "converged" << YAML::Value << c.converged;
  y << YAML::Key << "parameters" << YAML::Value << YAML::BeginSeq;
  for (const PlanCalibrationParameter& p : c.parameters)
    y << YAML::Flow << YAML::BeginMap << YAML::Key << "path" << YAML::Value << p.path << YAML::Key
      << "value" << YAML::Value << p.value << YAML::Key << "std_dev_noise" << YAML::Value
      << p.std_dev_noise << YAML::Key << "std_dev" << YAML::Value << p.std_dev << YAML::Key
      << "relative" << YAML::Value << (p.value != 0 ? p.std_dev / std::abs(p.value) : NAN)
      << YAML::Key << "poorly_determined" << YAML::Value << p.poorly_determined << YAML::EndMap;
  y << YAML::EndSeq << YAML::Key << "seconds" << YAML::Value << c.seconds << YAML::EndMap;
}

void PrintLayout(const char* label, const PlanLayout& l) {
  std::printf("%s: %zu channels, gross %.2f%% (%s), static %.2f%%, dynamic %.3f known vehicle\n",
              label, l.channels.size(), 100 * l.gross_error, l.gross_class.c_str(),
              100 * l.static_mean, l.dynamic_mean);
  for (const PlanScenario& sc : l.scenarios) {
    if (l.scenarios.size() > 1)
      std::printf(" %s at %.4g m/s: gross %.2f%% (%s)\n", sc.vehicle.c_str(), sc.speed,
                  100 * sc.gross_error, sc.gross_class.c_str());
    for (const PlanAxle& a : sc.axles)
      std::printf(
          "  %-10s static %6.2f%%  dynamic %.3f known vehicle, %.3f default prior "
          "(simulated); dynamic RMS %.3g kN\n",
          a.axle.c_str(), 100 * a.static_error, a.dynamic_known_vehicle, a.dynamic_default_prior,
          a.dynamic_rms / 1e3);
  }
}

}  // namespace

int RunPlan(const CommonOptions& common) {
  ConfigDocument doc = LoadConfigDocument(common.config);
  for (const auto& o : common.overrides) ApplyOverride(&doc, o);
  const PlanSetup setup = LoadPlan(doc);
  OutputSet files(common.output_dir);
  const PlanResult r = PlanInstrumentation(setup.config, setup.spec);
  const PlanSpec& s = setup.spec;
  std::optional<PlanCalibration> calibration;
  if (setup.calibration)
    calibration =
        PlanCalibrationCrossing(setup.calibration->factory, setup.calibration->spec,
                                s.channels.empty() ? r.chosen : r.proposed, s.record_rate_hz);
  YAML::Emitter y;
  y.SetDoublePrecision(6);
  y << YAML::BeginMap;
  y << YAML::Key << "assumptions" << YAML::Value
    << "the model is the bridge (no model error: calibrate it first); white Gaussian noise per "
       "sample at "
       "record_rate; axle positions and speed known; the dynamic axle loads Gaussian with the "
       "covariances of the "
       "vehicle on `roads` simulated roads of the config's roughness; static errors with exact "
       "influence lines";
  y << YAML::Key << "record_rate" << YAML::Value << s.record_rate_hz << YAML::Key << "rate"
    << YAML::Value << s.rate_hz;
  y << YAML::Key << "roads" << YAML::Value << s.roads << YAML::Key << "confidence" << YAML::Value
    << s.confidence;
  y << YAML::Key << "errors_note" << YAML::Value
    << "static_error, gross_weight_error: expected RMS error of Moses' fit, fraction of the load; "
       "dynamic_error_known_vehicle: expected RMS error of the best estimator of the dynamic part "
       "(force minus its "
       "mean while on the span) when the vehicle is known and the road is not, fraction of "
       "dynamic_rms; "
       "dynamic_error_default_prior: identify's default prior (vehicle and road unknown), realised "
       "on "
       "simulated_tests crossings of the model (a small sample)";
  y << YAML::Key << "simulated_tests" << YAML::Value << s.simulated_tests;
  if (!s.channels.empty()) y << YAML::Key << "proposed" << YAML::Value, WriteLayout(r.proposed, y);
  if (!s.candidates.empty()) {
    y << YAML::Key << "search" << YAML::Value << YAML::BeginMap;
    y << YAML::Key << "criterion" << YAML::Value
      << (s.criterion == PlanCriterion::kStatic ? "static" : "dynamic");
    y << YAML::Key << "budget" << YAML::Value << s.budget;
    y << YAML::Key << "candidates" << YAML::Value << s.candidates.size();
    y << YAML::Key << "exchanges" << YAML::Value << r.exchanges;
    y << YAML::Key << "evaluations" << YAML::Value << r.evaluations;
    y << YAML::Key << "chosen" << YAML::Value;
    WriteLayout(r.chosen, y);
    y << YAML::Key << "greedy" << YAML::Value << YAML::BeginSeq;
    for (const PlanLayout& l : r.greedy) WriteLayout(l, y);
    y << YAML::EndSeq << YAML::EndMap;
  }
  if (!r.detectors.empty()) WriteDetectors(s, r.detectors, y);
  if (calibration) WriteCalibration(*calibration, y);
  y << YAML::Key << "noise_curve" << YAML::Value << YAML::BeginSeq;
  for (const PlanLayout& l : r.noise_curve) WriteLayout(l, y);
  y << YAML::EndSeq;
  y << YAML::Key << "warnings" << YAML::Value << YAML::Flow << r.warnings;
  y << YAML::Key << "wall_time_s" << YAML::Value << r.seconds;
  y << YAML::EndMap;
  files.write_text("plan.yaml", std::string(y.c_str()) + "\n");
  const std::vector<std::string> header = {"channels", "noise_factor", "static_error_mean",
                                           "gross_weight_error", "dynamic_error_known_vehicle"};
  files.write_csv("plan_noise.csv", header, CurveRows(r.noise_curve));
  if (!r.greedy.empty()) files.write_csv("plan_gauges.csv", header, CurveRows(r.greedy));
  files.commit();
  for (const std::string& w : r.warnings)
    if (!common.quiet) std::fprintf(stderr, "brvean: warning: plan: %s\n", w.c_str());
  if (!common.quiet) {
    if (!s.channels.empty()) PrintLayout("proposed", r.proposed);
    if (!s.candidates.empty()) {
      std::string list;
      for (const std::string& c : r.chosen.channels) list += " " + c;
      std::printf("search: %d of %zu candidates, %d exchanges, %d evaluations; chosen%s\n",
                  s.budget, s.candidates.size(), r.exchanges, r.evaluations, list.c_str());
      PrintLayout("chosen", r.chosen);
    }
    for (const PlanDetector& d : r.detectors)
      std::printf("wim detector %s (%s, %.4g m/s): smallest axle %.3g kN\n", d.channel.c_str(),
                  d.vehicle.c_str(), d.speed, d.smallest_axle / 1e3);
    if (calibration)
      for (const PlanCalibrationParameter& p : calibration->parameters)
        std::printf("calibration %s: %.6g +- %.3g (%.2f%%)%s\n", p.path.c_str(), p.value, p.std_dev,
                    100 * p.std_dev / std::abs(p.value),
                    p.poorly_determined ? " poorly determined" : "");
    std::printf("plan: %.2f s; wrote %s/plan.yaml, plan_noise.csv%s\n", r.seconds,
                common.output_dir.c_str(), r.greedy.empty() ? "" : ", plan_gauges.csv");
  }
  return 0;
}

}  // namespace brvean
