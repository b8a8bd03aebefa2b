// The `identification` section: the measured record, the method (the
// time-domain forces or Moses' static weights), the prior and its
// regularisation, the rate, kinematics to estimate, influence lines. See
// calibration_config.h.
#include <algorithm>
#include <cmath>
#include <filesystem>

#include "brvean/errors.h"
#include "brvean/trajectory.h"
#include "config/calibration_config.h"
#include "config/sections.h"
#include "io/csv_table.h"

namespace brvean {

namespace {

const std::vector<std::string> kRegularizationKeys = {"prior",  "max_frequency", "order",
                                                      "weight", "scale",         "correlation_time",
                                                      "roads",  "road_classes"};

// identification.regularization: the prior and its settings.
void ParseRegularization(const MapReader& r, IdentificationSetup* out) {
  IdentificationSetup& setup = *out;
  // The prior: auto (both, the larger evidence wins) unless stated, or
  // unless a key of the smooth prior (order, weight, correlation_time) is
  // given: the documented shorthand `{order: 1, weight: gcv}` keeps its meaning.
  const bool smooth_keys = r.has("order") || r.has("weight") || r.has("correlation_time");
  const std::string prior =
      r.choice("prior", {"auto", "smooth", "spectral", "vehicle", "known_vehicle"},
               smooth_keys ? "smooth" : "auto");
  ParseForcePrior(prior, &setup.spec.prior);  // one of the choices
  const bool evidence_only = setup.spec.prior == ForcePrior::kSpectral ||
                             setup.spec.prior == ForcePrior::kVehicle ||
                             setup.spec.prior == ForcePrior::kKnownVehicle;
  if (evidence_only)
    for (const char* key : {"order", "weight", "correlation_time"})
      if (r.has(key))
        r.fail(key, "applies to prior: smooth or auto (the " + prior +
                        " prior's hyperparameters come from the evidence)");
  if (setup.spec.prior != ForcePrior::kSpectral && setup.spec.prior != ForcePrior::kAuto &&
      r.has("max_frequency"))
    r.fail("max_frequency", "applies to prior: spectral or auto");
  if (setup.spec.prior != ForcePrior::kKnownVehicle && r.has("roads"))
    r.fail("roads", "applies to prior: known_vehicle (the roads its vehicle is simulated on)");
  setup.spec.known_vehicle_roads = r.integer("roads", 1, 64, setup.spec.known_vehicle_roads);
  if (r.has("road_classes")) {
    if (setup.spec.prior != ForcePrior::kKnownVehicle)
      r.fail("road_classes",
             "applies to prior: known_vehicle (the ISO 8608 classes its vehicle is simulated on)");
    if (setup.config.road.roughness.model != RoughnessModel::kIso8608)
      r.fail("road_classes", "needs road.roughness.model: iso8608 (the classes are ISO 8608's)");
    const YAML::Node list = r.get("road_classes");
    if (!list.IsSequence() || list.size() == 0 || list.size() > 8)
      r.fail("road_classes", "expected a list of 1 - 8 ISO 8608 classes, e.g. [A, B, C, D]");
    for (const YAML::Node& c : list) {
      const std::string k = c.IsScalar() ? c.Scalar() : "";
      if (k.size() != 1 || k[0] < 'A' || k[0] > 'H')
        r.fail("road_classes", "'" + k + "' is not an ISO 8608 class (A - H)");
      for (const std::string& seen : setup.spec.known_vehicle_classes)
        if (seen == k) r.fail("road_classes", "class " + k + " is given twice");
      setup.spec.known_vehicle_classes.push_back(k);
    }
  }
  setup.spec.max_frequency = r.number("max_frequency", Positive("Hz"), 0.0);
  setup.spec.order = r.integer("order", 0, 2, 1);
  if (r.has("weight")) {
    const YAML::Node w = r.get("weight");
    if (w.IsScalar() &&
        (w.Scalar() == "gcv" || w.Scalar() == "lcurve" || w.Scalar() == "discrepancy")) {
      setup.spec.rule = w.Scalar() == "gcv"      ? WeightRule::kGcv
                        : w.Scalar() == "lcurve" ? WeightRule::kLcurve
                                                 : WeightRule::kDiscrepancy;
      if (setup.spec.rule == WeightRule::kDiscrepancy && setup.record.noise.empty())
        r.fail("weight", "discrepancy needs the records' noise (identification.measured.noise)");
    } else {
      setup.spec.rule = WeightRule::kGiven;
      setup.spec.weight = r.number(
          "weight", Positive("gcv, lcurve, discrepancy or a positive number (relative weight)"));
    }
  }
  setup.spec.scale_by_weight =
      r.choice("scale", {"static_weights", "none"}, "static_weights") == "static_weights";
  setup.spec.correlation_time =
      r.number("correlation_time", Between(0, 60, "s (0 = off)"), setup.spec.correlation_time);
}

// The rate the record is resampled to (block means of whole samples) can
// be below rate_hz: the spectral prior's highest line (given, or the
// default min(40 Hz, rate_hz / 4)) must stay below its Nyquist frequency.
void CheckSpectralNyquist(const MapReader& id, const IdentificationSetup& setup) {
  const auto& time = setup.record.time;
  if ((setup.spec.prior == ForcePrior::kAuto || setup.spec.prior == ForcePrior::kSpectral) &&
      time.size() >= 4 && time.back() > time.front()) {
    const double dt_rec = (time.back() - time.front()) / (time.size() - 1);
    const int block =
        std::max(1, static_cast<int>(std::lround(1.0 / (setup.spec.rate_hz * dt_rec))));
    const double nyquist = 0.5 / (block * dt_rec);
    const double fmax = setup.spec.max_frequency > 0 ? setup.spec.max_frequency
                                                     : std::min(40.0, setup.spec.rate_hz / 4);
    if (fmax >= nyquist) {
      const std::string what =
          "the spectral prior's highest line (" + FormatNumber(fmax) +
          " Hz) is not below the Nyquist frequency of the identification rate (" +
          FormatNumber(nyquist) + " Hz, from the record's step and rate_hz)";
      if (setup.spec.max_frequency > 0)
        id.map("regularization", kRegularizationKeys).fail("max_frequency", what);
      id.fail("rate_hz", what + "; give regularization.max_frequency or a record sampled faster");
    }
  }
}

// identification.estimate: the kinematics to estimate from the record.
void ParseEstimate(const Context& ctx, const MapReader& id, IdentificationSetup* out) {
  IdentificationSetup& setup = *out;
  const YAML::Node list = id.get("estimate");
  if (!list.IsSequence())
    id.fail("estimate", "expected a list of speed, spacing, entry_time, lateral");
  for (size_t k = 0; k < list.size(); ++k) {
    const std::string where = id.path("estimate") + "[" + std::to_string(k) + "]";
    const std::string item = ToString(ctx, list[k], where);
    if (item == "speed")
      setup.estimate.speed = true;
    else if (item == "spacing")
      setup.estimate.spacing = true;
    else if (item == "entry_time")
      setup.estimate.entry_time = true;
    else if (item == "lateral")
      setup.estimate.lateral = true;
    else
      Fail(ctx, list[k], where, "'" + item + "' is not one of speed, spacing, entry_time, lateral");
    if (item == "lateral" && setup.config.bridge.type != BridgeType::kSlabOnGirder)
      Fail(ctx, list[k], where,
           "lateral needs a slab_on_girder deck (a beam has no transverse position)");
  }
  if (setup.config.vehicles.size() != 1)
    id.fail("estimate", "needs exactly one vehicle in the config (got " +
                            std::to_string(setup.config.vehicles.size()) + ")");
  if (setup.estimate.spacing &&
      AxleLayoutOf(setup.config.vehicles[0], setup.config.bridge).axles.size() < 2)
    id.fail("estimate", "spacing needs a vehicle with two or more axles");
}

// identification.influence_lines (Moses): model, calibrate, or a file.
void ParseInfluenceLines(const ConfigDocument& doc, const MapReader& id, IdentificationSetup* out) {
  IdentificationSetup& setup = *out;
  if (id.has("influence_line_intervals") && !id.has("influence_lines"))
    id.fail("influence_line_intervals", "only used with influence_lines: calibrate");
  if (id.has("influence_lines")) {
    const std::string il = id.text("influence_lines");
    if (setup.method != "moses") id.fail("influence_lines", "only used by method: moses");
    if (il == "calibrate" && setup.config.vehicles.size() != 1)
      id.fail("influence_lines", "calibrate needs exactly one (known) vehicle in the config");
    setup.influence_lines = il;
    const int default_intervals =
        std::max(4, static_cast<int>(std::lround(setup.config.bridge.extent().length() / 2.0)));
    setup.influence_line_intervals =
        id.integer("influence_line_intervals", 4, 1000, default_intervals);
    if (id.has("influence_line_intervals") && il != "calibrate")
      id.fail("influence_line_intervals", "only used with influence_lines: calibrate");
    if (il != "model" && il != "calibrate") {
      std::filesystem::path file(il);
      if (file.is_relative()) file = std::filesystem::path(doc.directory) / file;
      if (!doc.read_files)
        id.fail("influence_lines", "reading files is disabled for this document");
      if (!InputFileProblem(file.string()).empty())
        id.fail("influence_lines",
                "'" + il + "' is not model, calibrate or an existing influence_lines.csv");
      const CsvTable t = ReadCsv(file.string());
      const int cx = t.require_column("x");
      RequireIncreasing(t, cx);
      const double span = setup.config.bridge.extent().length();
      const Eigen::Index n = t.values.rows();
      if (n < 3 || std::abs(t.values(0, cx)) > 1e-6 * span ||
          std::abs(t.values(n - 1, cx) - span) > 1e-6 * span)
        throw InputError(t.file + ": column 'x' must run from 0 to the span (" +
                         FormatNumber(span) + " m)");
      InfluenceLineTable& table = setup.table;
      for (Eigen::Index r = 0; r < n; ++r) table.x.push_back(t.values(r, cx));
      table.values.resize(n, static_cast<int>(setup.record.channels.size()));
      for (size_t c = 0; c < setup.record.channels.size(); ++c) {
        table.channels.push_back(setup.record.channels[c]);
        table.values.col(c) = t.values.col(t.require_column(setup.record.channels[c]));
      }
    }
  }
}

}  // namespace

IdentificationSetup LoadIdentification(const ConfigDocument& doc) {
  const Context ctx{&doc.file, &doc.overridden, &doc.origins};
  const MapReader top(ctx, doc.root, "", TopLevelKeys());
  IdentificationSetup setup;
  setup.config = ParseConfig(doc);
  const MapReader id = top.map("identification", IdentificationKeys());
  std::string units;
  const MapReader measured =
      id.map("measured", {"file", "units", "channels", "noise", "baseline", "gains", "offsets"});
  setup.record = ParseMeasured(ctx, measured, doc, setup.config, &units);
  // Gains and offsets a calibration found (calibration.yaml's channel_gains
  // and channel_offsets, offsets in SI as written there), undone before
  // anything else sees the record.
  const size_t channels = setup.record.channels.size();
  const std::vector<double> gains =
      measured.has("gains")
          ? measured.per_item("gains", channels, Between(0.1, 10, "a gain near 1"), "channel")
          : std::vector<double>{};
  const std::vector<double> offsets =
      measured.has("offsets")
          ? measured.per_item("offsets", channels, Between(-1e12, 1e12, "SI"), "channel")
          : std::vector<double>{};
  CorrectChannels(&setup.record, gains, offsets);
  setup.channel_gains = gains;
  setup.channel_offsets = offsets;
  const std::string baseline = measured.choice("baseline", {"none", "linear", "auto"}, "none");
  setup.spec.baseline = baseline == "linear" ? Baseline::kLinear
                        : baseline == "auto" ? Baseline::kAuto
                                             : Baseline::kNone;
  setup.method = id.choice("method", {"tikhonov", "moses"}, "tikhonov");
  setup.discretization_check = id.boolean("discretization_check", false);
  if (setup.discretization_check && setup.method != "tikhonov")
    id.fail("discretization_check", "applies to method: tikhonov (the time-domain forces)");
  if (id.has("regularization"))
    ParseRegularization(id.map("regularization", kRegularizationKeys), &setup);
  setup.spec.rate_hz = id.number("rate_hz", Between(1, 1e5, "Hz"), 200.0);
  if (setup.spec.max_frequency >= 0.5 * setup.spec.rate_hz)
    id.map("regularization", kRegularizationKeys)
        .fail("max_frequency", "must be below the Nyquist frequency of rate_hz (" +
                                   std::to_string(0.5 * setup.spec.rate_hz) + " Hz)");
  CheckSpectralNyquist(id, setup);
  if (id.has("estimate")) ParseEstimate(ctx, id, &setup);
  ParseInfluenceLines(doc, id, &setup);
  return setup;
}

}  // namespace brvean
