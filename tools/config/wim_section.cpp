// The `wim` section: see wim_config.h.
#include <algorithm>
#include <cmath>
#include <filesystem>

#include "brvean/errors.h"
#include "brvean/influence.h"
#include "brvean/natural_modes.h"
#include "brvean/outputs.h"
#include "brvean/record.h"
#include "config/sections.h"
#include "config/wim_config.h"
#include "io/csv_table.h"

namespace brvean {
namespace {

std::string Resolve(const ConfigDocument& doc, const std::string& file) {
  std::filesystem::path p(file);
  if (p.is_relative()) p = std::filesystem::path(doc.directory) / p;
  return p.string();
}

// The x of the output named `name` (sections, deflections, gauges; a
// reaction's support line), or NaN.
double OutputX(const Config& c, const std::string& name) {
  const OutputsConfig& o = c.outputs;
  for (const auto& r : o.reactions)
    if (r.name == name) return c.bridge.extent().supports()[static_cast<size_t>(r.support)];
  for (const auto& s : o.sections)
    if (s.name == name) return s.x;
  for (const auto& s : o.deflections)
    if (s.name == name) return s.x;
  for (const auto& s : o.gauges)
    if (s.name == name) return s.x;
  for (const auto& s : o.shears)
    if (s.name == name) return s.x;
  for (const auto& s : o.rotations)
    if (s.name == name) return s.x;
  return NAN;
}

// The influence lines per N of the config's bridge under a unit load on the
// lane y = lane_y (decks; NaN: the deck's centre), one column per channel.
InfluenceLineTable ModelLines(const Config& config, const std::vector<std::string>& channels, double lane_y) {
  Config lane = config;
  lane.vehicles.clear();
  if (!std::isnan(lane_y)) {
    VehicleConfig v;
    v.model = "moving_force";
    v.centreline_y = lane_y;
    lane.vehicles.push_back(v);
  }
  std::vector<std::string> columns;
  const double span = config.bridge.extent().length();
  const InfluenceTable it = ConfigInfluence(lane, true, std::min(0.05, span / 400), &columns);
  // The weighing takes lines from the first support line to the last (its
  // detectors sit at their ends): a skewed deck's rows beyond them go.
  const BridgeExtent extent = config.bridge.extent();
  std::vector<Eigen::Index> rows;
  for (size_t k = 0; k < it.position.size(); ++k)
    if (it.position[k] >= extent.start() - 1e-12 && it.position[k] <= extent.end() + 1e-12)
      rows.push_back(static_cast<Eigen::Index>(k));
  InfluenceLineTable t;
  for (Eigen::Index k : rows) t.x.push_back(it.position[k]);
  t.values.resize(static_cast<Eigen::Index>(t.x.size()), static_cast<int>(channels.size()));
  for (size_t c = 0; c < channels.size(); ++c) {
    int found = -1;
    for (size_t k = 0; k < columns.size(); ++k)
      if (columns[k].compare(columns[k].find(':') + 1, std::string::npos, channels[c]) == 0) found = static_cast<int>(k);
    for (size_t r = 0; r < rows.size(); ++r) t.values(static_cast<Eigen::Index>(r), static_cast<int>(c)) = it.values(rows[r], found);
    t.channels.push_back(channels[c]);
  }
  return t;
}

// Calibrated influence lines from an influence_lines.csv (x from 0 to the
// span, a column per channel), or `brvean influence`'s influence.csv as it
// is written: its `position` column for x, a channel found as `KIND:NAME`
// (moment:mid) when no column is named NAME alone, and rows beyond the
// span's ends (a skewed deck's lane runs past its support lines) dropped.
InfluenceLineTable FileLines(const std::string& file, const std::vector<std::string>& channels, double span) {
  const CsvTable f = ReadCsv(file);
  const int cx = f.column("x") >= 0 ? f.column("x") : f.column("position");
  if (cx < 0) throw InputError(f.file + ": no column 'x' (or 'position', as brvean influence writes)");
  RequireIncreasing(f, cx);
  const double tol = 1e-6 * span;
  std::vector<Eigen::Index> rows;
  for (Eigen::Index r = 0; r < f.values.rows(); ++r)
    if (f.values(r, cx) >= -tol && f.values(r, cx) <= span + tol) rows.push_back(r);
  const Eigen::Index n = static_cast<Eigen::Index>(rows.size());
  if (n < 3 || std::abs(f.values(rows.front(), cx)) > tol || std::abs(f.values(rows.back(), cx) - span) > tol)
    throw InputError(f.file + ": column '" + f.header[static_cast<size_t>(cx)] + "' must run from 0 to the span (" +
                     FormatNumber(span) + " m)");
  InfluenceLineTable t;
  for (Eigen::Index r : rows) t.x.push_back(f.values(r, cx));
  t.values.resize(n, static_cast<int>(channels.size()));
  for (size_t c = 0; c < channels.size(); ++c) {
    int col = f.column(channels[c]);
    for (size_t k = 0; col < 0 && k < f.header.size(); ++k) {
      const std::string& h = f.header[k];
      const size_t colon = h.find(':');
      if (colon != std::string::npos && h.compare(colon + 1, std::string::npos, channels[c]) == 0)
        col = static_cast<int>(k);
    }
    if (col < 0) col = f.require_column(channels[c]);  // its message
    t.channels.push_back(channels[c]);
    for (Eigen::Index r = 0; r < n; ++r) t.values(r, static_cast<int>(c)) = f.values(rows[static_cast<size_t>(r)], col);
  }
  return t;
}

// `detector_notch: auto`: of the model bridge's modes between 10 Hz and
// 2 / (2 pi smoothing), the one that rings most in the detectors. Each
// mode's response to a unit load crossing the lane at the speed range's
// middle is integrated as its own oscillator (mass-normalised: q'' + 2 zeta
// w q' + w^2 q = phi_m(x(t)), zeta the bridge's damping ratio), its
// quasi-static part phi_m / w^2 taken out: the ringing r_m. The detector
// reads it through c_m (its functional on phi_m: the stiffness part minus
// w^2 the inertia part for a reaction) and differentiates it: the score is
// the RMS of c_m r_m' over the crossing and 0.5 s after, each detector's
// scores normalised by its largest, summed over the two. On the 20 m beam
// that is the second mode (20.35 Hz, the lowest in the band); on a deck it
// passes over transverse modes whose total reaction is nearly nil. The
// lane's centre line stands for its wheel lines (an ASSUMPTION of the
// ranking, not of the notch).
std::vector<double> ModelNotch(const Config& config, const WimSettings& s, double lane_y) {
  const auto model = BuildBridgeModel(config.bridge, RequiredMeshLinesX(config.outputs));
  const NaturalModes modes = SolveNaturalModes(*model, 12, false);
  const Vector f = modes.frequencies_hz();
  const double top = 2.0 / (2 * M_PI * s.smoothing);
  const std::vector<CompiledOutput> outputs = CompileOutputs(*model, config.outputs);
  auto functional = [&](const std::string& name) -> const ResponseFunctional* {
    for (const CompiledOutput& o : outputs)
      if (OutputColumnMatches(o.column, name)) return &o.functional;
    return nullptr;
  };
  const ResponseFunctional* detectors[2] = {functional(s.channels[s.entry_channel]),
                                            functional(s.channels[s.exit_channel])};
  const BridgeExtent extent = config.bridge.extent();
  const double v = 0.5 * (s.min_speed + s.max_speed), zeta = config.bridge.damping.ratio;
  std::vector<Eigen::Index> band;
  std::vector<double> ringing;  // RMS of r_m' per unit c_m
  for (Eigen::Index m = 0; m < f.size(); ++m) {
    if (f(m) < 10.0 || f(m) > top) continue;
    band.push_back(m);
    const double w = 2 * M_PI * f(m), dt = 1.0 / (40 * f(m));
    const int steps = static_cast<int>((extent.length() / v + 0.5) / dt);
    auto load = [&](double t) {
      const double x = extent.start() + v * t;
      if (x > extent.end()) return 0.0;
      const LoadSite site = model->vertical_load(x, lane_y);
      return site.on_bridge ? site.load.dot(modes.shapes.col(m)) : 0.0;
    };
    // Semi-implicit (symplectic) Euler at 40 steps a period: stable, and
    // enough to rank the modes.
    double q = 0, qd = 0, sum = 0;
    for (int k = 0; k < steps; ++k) {
      const double t = k * dt, p = load(t);
      qd += dt * (p - 2 * zeta * w * qd - w * w * q);
      q += dt * qd;
      const double ring_rate = qd - (load(t + dt) - p) / dt / (w * w);
      sum += ring_rate * ring_rate / steps;
    }
    ringing.push_back(std::sqrt(sum));
  }
  if (band.empty()) return {};
  std::vector<double> score(band.size(), 0.0);
  for (const ResponseFunctional* d : detectors) {
    if (!d) continue;
    std::vector<double> own(band.size());
    for (size_t i = 0; i < band.size(); ++i) {
      const Eigen::Index m = band[i];
      const double w = 2 * M_PI * f(m);
      const double c = d->row.dot(modes.shapes.col(m)) - w * w * d->row_acceleration.dot(modes.shapes.col(m));
      own[i] = std::abs(c) * ringing[i];
    }
    const double largest = *std::max_element(own.begin(), own.end());
    for (size_t i = 0; i < band.size(); ++i) score[i] += largest > 0 ? own[i] / largest : 0.0;
  }
  const size_t best = static_cast<size_t>(std::max_element(score.begin(), score.end()) - score.begin());
  return {f(band[best])};
}

// wim.measured: the record file, its units and channels (outputs of the config).
void ReadMeasured(const ConfigDocument& doc, const Context& ctx, const MapReader& wim, WimSetup* out) {
  WimSetup& setup = *out;
  WimSettings& s = setup.settings;
  const MapReader meas = wim.map("measured", {"file", "units", "channels"});
  setup.units = meas.choice("units", {"strain", "microstrain", "si"}, "si");
  const YAML::Node chn = meas.require("channels");
  if (!chn.IsSequence() || chn.size() < 3) meas.fail("channels", "expected a list of at least 3 output names (two near the supports)");
  for (size_t k = 0; k < chn.size(); ++k) {
    const std::string where = meas.path("channels") + "[" + std::to_string(k) + "]";
    const std::string name = ToString(ctx, chn[k], where);
    if (std::isnan(OutputX(setup.config, name)))
      Fail(ctx, chn[k], where, "'" + name + "' is not an output of this config (sections, deflections, gauges, reactions, shears, rotations)");
    if (std::find(s.channels.begin(), s.channels.end(), name) != s.channels.end())
      Fail(ctx, chn[k], where, "'" + name + "' is listed twice");
    // Strain units scale strain gauges only: a moment or a reaction in
    // microstrain would be weighed x 1e-6.
    const auto& gauges = setup.config.outputs.gauges;
    if (setup.units != "si" && std::none_of(gauges.begin(), gauges.end(), [&](const GaugeOutput& g) { return g.name == name; }))
      Fail(ctx, chn[k], where, "'" + name + "' is not a strain gauge: units " + setup.units +
                                   " fit gauges only (give the record in SI, units: si)");
    s.channels.push_back(name);
  }
  setup.columns = s.channels;
  if (!doc.read_files) meas.fail("file", "reading files is disabled for this document");
  // "-": standard input (brvean wim --follow).
  setup.record = meas.text("file") == "-" ? "-" : Resolve(doc, meas.text("file"));
  const std::string problem = setup.record == "-" ? "" : InputFileProblem(setup.record);
  if (!problem.empty()) meas.fail("file", "record '" + setup.record + "': " + problem);
}

// wim.detectors: the entry and exit channels near the two supports. Returns
// how far from its support a detector may be.
double ReadDetectors(const MapReader& wim, WimSetup* out) {
  WimSetup& setup = *out;
  WimSettings& s = setup.settings;
  const MapReader det = wim.map("detectors", {"entry", "exit"});
  auto channel = [&](const char* key) {
    const std::string name = det.text(key);
    const auto it = std::find(s.channels.begin(), s.channels.end(), name);
    if (it == s.channels.end()) det.fail(key, "'" + name + "' is not one of wim.measured.channels");
    return static_cast<int>(it - s.channels.begin());
  };
  s.entry_channel = channel("entry");
  s.exit_channel = channel("exit");
  if (s.entry_channel == s.exit_channel) det.fail("exit", "must be another channel than entry");
  s.span = setup.config.bridge.extent().length();
  const double reach = std::min(2.0, 0.25 * s.span);
  const double entry_at = OutputX(setup.config, s.channels[s.entry_channel]);
  const double exit_at = OutputX(setup.config, s.channels[s.exit_channel]);
  if (!(entry_at >= 0 && entry_at <= reach))
    det.fail("entry", "the entry detector must be the first support's reaction or an output within " +
                          FormatNumber(reach) + " m of it, got x = " + FormatNumber(entry_at) +
                          " m (its influence line must rise steeply: one event per axle)");
  if (!(exit_at <= s.span && exit_at >= s.span - reach))
    det.fail("exit", "the exit detector must be the far support's reaction or an output within " + FormatNumber(reach) +
                         " m of it, got x = " + FormatNumber(exit_at) + " m");
  return reach;
}

// The detection's tuning: smoothing, threshold, speeds, spacing, notches,
// the block length, the reference list and the accuracy's confidence.
void ReadTuning(const ConfigDocument& doc, const MapReader& wim, WimSetup* out) {
  WimSetup& setup = *out;
  WimSettings& s = setup.settings;
  s.smoothing = wim.number("smoothing", Between(1e-4, 0.1, "s"), s.smoothing);
  s.threshold = wim.number("threshold", Between(2, 1000, "robust standard deviations"), s.threshold);
  if (wim.has("speed_range")) {
    const std::vector<double> r = wim.list("speed_range", Between(0.5, 150, "m/s"));
    if (r.size() != 2 || !(r[0] < r[1])) wim.fail("speed_range", "expected [min, max] with min < max (m/s)");
    s.min_speed = r[0];
    s.max_speed = r[1];
  }
  s.max_axle_spacing = wim.number("max_axle_spacing", Between(1, 50, "m"), s.max_axle_spacing);
  // The detectors' notches: `auto` (default) of the model bridge's natural
  // frequencies between 10 Hz and 2 / (2 pi smoothing) (80 Hz at 4 ms, the
  // band where the smoothed derivative passes them), the one that rings
  // most in the detectors (ModelNotch, chosen in LoadWim); `none`; or
  // a list in Hz (from the measured record's spectrum: a real bridge's
  // frequencies differ from its model's). ASSUMPTION: the 10 Hz floor (the
  // first bending mode's ringing is slow, its derivative small beside an
  // axle's step), one notch and Q = 20 (a 5% band: a notch rings for ~Q / pi
  // periods after each step with ~1/Q of it, so a wide notch makes false
  // events of its own; a model 2% off still works), chosen on the synthetic
  // hour (docs/wim.md).
  s.notch_q = wim.number("detector_notch_q", Between(0.5, 100), s.notch_q);
  const YAML::Node notch = wim.has("detector_notch") ? doc.root["wim"]["detector_notch"] : YAML::Node();
  if (notch && notch.IsSequence()) {
    s.notch_hz = wim.list("detector_notch", Between(0.1, 1e5, "Hz"));
  } else if (wim.choice("detector_notch", {"auto", "none"}, "auto") == "auto") {
    s.notch_from_model = true;  // chosen in LoadWim once the lane is known (ModelNotch)
  }
  s.block = wim.number("block", Between(1, 3600, "s"), s.block);
  if (wim.has("reference")) {
    setup.reference = Resolve(doc, wim.text("reference"));
    const std::string p = InputFileProblem(setup.reference);
    if (!p.empty()) wim.fail("reference", "'" + setup.reference + "': " + p);
  }
  if (wim.has("accuracy"))
    setup.confidence = wim.map("accuracy", {"confidence"}).number("confidence", Between(0.5, 0.999), 0.95);

}

// The lanes: the direction(s), the influence lines of the lane and of the
// opposite lane, and the detectors' geometry on them.
void ReadLanes(const ConfigDocument& doc, const MapReader& wim, double reach, WimSetup* out) {
  WimSetup& setup = *out;
  WimSettings& s = setup.settings;
  s.both_directions = wim.choice("directions", {"forward", "both"}, "forward") == "both";
  const bool deck = setup.config.bridge.type != BridgeType::kBeam;
  if (!s.both_directions)
    for (const char* key : {"opposite_lane_y", "opposite_influence_lines"})
      if (wim.has(key)) wim.fail(key, "only with directions: both");
  if (!deck && wim.has("opposite_lane_y")) wim.fail("opposite_lane_y", "only for decks (a beam has one lane)");

  // Influence lines per N along a lane: the model's (a unit load on the
  // lane `lane_key`'s centre line, decks), or a calibrated file's.
  auto lines_of = [&](const char* lane_key, const char* file_key, const std::string& file_value) {
    double lane_y = NAN;
    if (wim.has(lane_key)) {
      if (!deck) wim.fail(lane_key, "only for decks (a beam has one lane)");
      lane_y = wim.number(lane_key, Between(0, setup.config.bridge.width, "m"));
    }
    if (file_value == "model") return ModelLines(setup.config, s.channels, lane_y);
    const std::string file = Resolve(doc, file_value);
    if (!InputFileProblem(file).empty())
      wim.fail(file_key, "'" + file_value + "' is not model or an existing influence_lines.csv");
    return FileLines(file, s.channels, s.span);
  };
  setup.influence_lines = wim.text("influence_lines", "model");
  setup.lines = lines_of("lane_y", "influence_lines", setup.influence_lines);
  InfluenceLineTable& t = setup.lines;
  if (s.both_directions) {
    // The opposite lane: a beam's lines are the lane's; a deck's are the
    // model's on opposite_lane_y (required), or a calibrated file (required
    // with calibrated lines: the lane's file does not hold them).
    if (wim.has("opposite_influence_lines")) {
      setup.opposite_lines =
          lines_of("opposite_lane_y", "opposite_influence_lines", wim.text("opposite_influence_lines"));
    } else if (deck && setup.influence_lines != "model") {
      wim.fail("influence_lines", "with directions: both on a deck, give opposite_influence_lines too (the "
                                  "opposite lane's calibrated lines)");
    } else if (deck) {
      if (!wim.has("opposite_lane_y"))
        wim.fail("directions", "on a deck, give opposite_lane_y: the opposite lane's centre line (m)");
      setup.opposite_lines = lines_of("opposite_lane_y", "opposite_influence_lines", "model");
    }
  }
  DetectorGeometry(t, reach, &s);
  if (!setup.opposite_lines.x.empty()) {
    // The opposite lane's events on the same detectors (its own lines).
    WimSettings o = s;
    DetectorGeometry(setup.opposite_lines, reach, &o);
    s.opposite_entry_x = o.entry_x, s.opposite_exit_x = o.exit_x;
    s.opposite_entry_gain = o.entry_gain, s.opposite_exit_gain = o.exit_gain;
  }
}

}  // namespace

WimSetup LoadWim(const ConfigDocument& doc) {
  const Context ctx{&doc.file, &doc.overridden, &doc.origins};
  const MapReader top(ctx, doc.root, "", TopLevelKeys());
  WimSetup setup;
  setup.config = ParseConfig(doc);
  if (setup.config.bridge.extent().has_overhangs())
    top.fail("bridge", "wim is not available yet on a bridge with overhangs (its vehicles are found between the supports)");
  const MapReader wim = top.map("wim", {"measured", "detectors", "lane_y", "influence_lines", "smoothing", "threshold",
                                        "speed_range", "max_axle_spacing", "block", "reference", "accuracy",
                                        "directions", "opposite_lane_y", "opposite_influence_lines",
                                        "detector_notch", "detector_notch_q"});
  ReadMeasured(doc, ctx, wim, &setup);
  const double reach = ReadDetectors(wim, &setup);
  ReadTuning(doc, wim, &setup);
  ReadLanes(doc, wim, reach, &setup);
  if (setup.settings.notch_from_model) {
    const bool deck = setup.config.bridge.type != BridgeType::kBeam;
    const double lane_y = wim.has("lane_y") ? doc.root["wim"]["lane_y"].as<double>()
                                            : deck ? 0.5 * setup.config.bridge.width : 0.0;
    setup.settings.notch_hz = ModelNotch(setup.config, setup.settings, lane_y);
  }
  ValidateWimSettings(setup.settings);
  return setup;
}

}  // namespace brvean
