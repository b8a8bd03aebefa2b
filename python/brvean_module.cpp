// The Python module: brvean's library behind the CLI's names. Configs come
// from a YAML file or a Python dict of the same structure (converted to the
// YAML tree the config layer reads, so the validation and its one-line
// messages are the CLI's); results are dicts of numpy arrays named as the
// CLI's CSV columns. Every run releases the GIL.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <yaml-cpp/yaml.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "brvean/errors.h"
#include "brvean/influence.h"
#include "brvean/interrupt.h"
#include "brvean/interaction_solver.h"
#include "brvean/natural_modes.h"
#include "brvean/calibration.h"
#include "config/calibration_config.h"
#include "config/config_loader.h"
#include "cli/identify_run.h"
#include "cli/commands.h"
#include "io/csv_table.h"
#include "io/output_set.h"
#include "cli/spectrum_table.h"

namespace py = pybind11;

namespace brvean {
namespace {

// A loaded, validated config (and the document it came from).
struct ConfigHandle {
  Config config;
  ConfigDocument doc;
};

// Ctrl-C during a run: the library polls this hook at its time steps with
// the GIL released. On the interpreter's main thread, at most every 0.2 s,
// it takes the GIL and runs Python's pending signal handlers; when one
// raises (KeyboardInterrupt), the run stops (Interrupted) and the handler's
// exception stays set for the translator below to hand to the caller. Other
// threads (identification's parallel candidates) only read the decision.
std::atomic<bool> g_stop{false};
unsigned long g_main_thread = 0;  // the interpreter's main thread (signals run there only)

bool PythonWantsStop() {
  if (g_stop.load(std::memory_order_relaxed)) return true;
  if (PyThread_get_thread_ident() != g_main_thread) return false;
  using Clock = std::chrono::steady_clock;
  static Clock::time_point last{};  // main thread only
  const Clock::time_point now = Clock::now();
  if (now - last < std::chrono::milliseconds(200)) return false;
  last = now;
  py::gil_scoped_acquire gil;
  if (PyErr_CheckSignals() == 0) return false;
  g_stop.store(true);
  return true;
}

std::string TypeName(py::handle o) { return py::str(py::type::handle_of(o).attr("__name__")); }

// Python value -> YAML node; InputError naming the path for what YAML has no
// place for.
// Deeper than any config (a vehicle's tractor's axle list is 4): a list or
// dict that contains itself would otherwise recurse until the stack ends.
constexpr int kMaxDepth = 64;

YAML::Node ToYaml(py::handle o, const std::string& path, int depth = 0) {
  if (depth > kMaxDepth)
    throw InputError((path.empty() ? std::string("config") : path) + ": nested more than " +
                     std::to_string(kMaxDepth) + " deep (a list or dict that contains itself?)");
  if (o.is_none()) return YAML::Node(YAML::NodeType::Null);
  if (py::isinstance<py::bool_>(o)) return YAML::Node(o.cast<bool>() ? "true" : "false");
  if (py::isinstance<py::int_>(o)) return YAML::Node(std::string(py::str(o)));
  if (py::isinstance<py::float_>(o)) {
    const double v = o.cast<double>();
    if (std::isnan(v)) return YAML::Node(".nan");
    if (std::isinf(v)) return YAML::Node(v > 0 ? ".inf" : "-.inf");
    return YAML::Node(FormatDouble(v));
  }
  if (py::isinstance<py::str>(o)) return YAML::Node(o.cast<std::string>());
  if (py::isinstance<py::dict>(o)) {
    YAML::Node map(YAML::NodeType::Map);
    for (auto item : o.cast<py::dict>()) {
      if (!py::isinstance<py::str>(item.first))
        throw InputError(path + ": keys must be strings (got " + TypeName(item.first) + ")");
      const std::string key = item.first.cast<std::string>();
      map[key] = ToYaml(item.second, path.empty() ? key : path + "." + key, depth + 1);
    }
    return map;
  }
  // A 0-d numpy array (numpy.float64(3.0) * numpy.array(1.0)) is one value.
  if (py::isinstance<py::array>(o) && o.cast<py::array>().ndim() == 0) return ToYaml(o.attr("item")(), path, depth + 1);
  if (py::isinstance<py::list>(o) || py::isinstance<py::tuple>(o) || py::isinstance<py::array>(o)) {
    YAML::Node seq(YAML::NodeType::Sequence);
    size_t k = 0;
    for (auto item : o) seq.push_back(ToYaml(item, path + "[" + std::to_string(k++) + "]", depth + 1));
    return seq;
  }
  // numpy scalars and other numbers
  if (py::hasattr(o, "__float__") && !py::isinstance<py::str>(o)) return ToYaml(py::float_(py::reinterpret_borrow<py::object>(o)), path, depth);
  throw InputError((path.empty() ? std::string("config") : path) + ": a " + TypeName(o) +
                   " is not a config value (numbers, strings, lists, dicts)");
}

std::string OverrideText(py::handle value) {
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  YAML::Emitter e;
  e << YAML::Flow << ToYaml(value, "overrides");
  return e.c_str();
}

ConfigHandle LoadConfigPy(py::object source, py::object overrides) {
  ConfigHandle c;
  if (py::isinstance<ConfigHandle>(source)) {
    c.doc = source.cast<const ConfigHandle&>().doc;  // a loaded config (e.g. a calibrated one), re-derived
  } else if (py::isinstance<py::dict>(source)) {
    c.doc.file = "<dict>";
    c.doc.directory = std::filesystem::current_path().string();
    c.doc.root = ToYaml(source, "");
    ExpandVehicleIncludes(&c.doc);
  } else if (py::isinstance<py::str>(source) || py::hasattr(source, "__fspath__")) {
    c.doc = LoadConfigDocument(py::module_::import("os").attr("fspath")(source).cast<std::string>());
  } else {
    throw InputError("load_config: expected a file path, a dict or a Config (got " + TypeName(source) + ")");
  }
  if (!overrides.is_none()) {
    if (py::isinstance<py::dict>(overrides)) {
      for (auto item : overrides.cast<py::dict>())
        ApplyOverride(&c.doc, py::str(item.first).cast<std::string>() + "=" + OverrideText(item.second),
                      "overrides");
    } else {
      for (auto item : overrides) ApplyOverride(&c.doc, py::str(item).cast<std::string>(), "overrides");
    }
  }
  ExpandVehicleIncludes(&c.doc);  // vehicles given (or replaced) by the overrides
  c.config = ParseConfig(c.doc);
  return c;
}

py::array_t<double> Column(const Matrix& m, Eigen::Index c) {
  py::array_t<double> a(m.rows());
  auto v = a.mutable_unchecked<1>();
  for (Eigen::Index r = 0; r < m.rows(); ++r) v(r) = m(r, c);
  return a;
}

py::array_t<double> Array(const std::vector<double>& x) { return py::array_t<double>(x.size(), x.data()); }

// name -> column, "time" first (as the CSV files).
py::dict Table(const std::vector<double>& time, const std::vector<std::string>& names, const Matrix& m) {
  py::dict d;
  d["time"] = Array(time);
  for (size_t c = 0; c < names.size(); ++c) {
    // A name twice would drop a column from the dict: refused, not lost.
    if (d.contains(py::str(names[c]))) throw InternalError("the column name '" + names[c] + "' appears twice");
    d[py::str(names[c])] = Column(m, static_cast<Eigen::Index>(c));
  }
  return d;
}

py::dict SimulatePy(const ConfigHandle& c) {
  SimulationResult r;
  {
    py::gil_scoped_release release;
    r = Simulate(c.config);
  }
  py::dict response;
  response["time"] = Array(r.time);
  for (size_t v = 0; v < c.config.vehicles.size(); ++v)
    response[py::str("front_x:" + std::to_string(v))] = Column(r.front_x, static_cast<Eigen::Index>(v));
  for (size_t o = 0; o < r.output_columns.size(); ++o)
    response[py::str(r.output_columns[o])] = Column(r.outputs, static_cast<Eigen::Index>(o));
  py::dict forces = Table(r.time, r.wheel_columns, r.wheel_forces);
  for (size_t a = 0; a < r.axle_columns.size(); ++a)
    forces[py::str(r.axle_columns[a])] = Column(r.axle_forces, static_cast<Eigen::Index>(a));
  py::dict summary;
  summary["dofs"] = r.dofs;
  summary["steps"] = static_cast<int>(r.time.size()) - 1;
  std::vector<double> f(r.natural_frequencies_hz.data(), r.natural_frequencies_hz.data() + r.natural_frequencies_hz.size());
  summary["natural_frequencies_hz"] = Array(f);
  summary["warnings"] = r.warnings;
  summary["duration"] = r.time.empty() ? 0.0 : r.time.back();
  py::dict outputs;  // summary.yaml's outputs: extremes, their times, static peak, amplification
  for (size_t o = 0; o < r.output_columns.size(); ++o) {
    const auto col = r.outputs.col(static_cast<int>(o));
    Eigen::Index imax = 0, imin = 0;
    py::dict e;
    e["max"] = col.maxCoeff(&imax);
    e["min"] = col.minCoeff(&imin);
    e["time_of_max"] = r.time[imax];
    e["time_of_min"] = r.time[imin];
    const OutputPeaks peaks = PeaksOf(r, static_cast<int>(o));
    e["static_peak"] = peaks.static_peak;
    // An acceleration has no static part, and no amplification (as summary.yaml).
    if (peaks.static_peak != 0 || r.output_columns[o].rfind("acceleration:", 0) != 0)
      e["dynamic_amplification"] = peaks.amplification();
    outputs[py::str(r.output_columns[o])] = e;
  }
  summary["outputs"] = outputs;
  py::dict statics;
  for (size_t o = 0; o < r.output_columns.size(); ++o)
    statics[py::str(r.output_columns[o])] = Column(r.static_outputs, static_cast<Eigen::Index>(o));
  py::dict out;
  out["response"] = response;
  out["static_response"] = statics;
  out["wheel_forces"] = forces;
  out["vehicle_response"] = Table(r.time, r.vehicle_columns, r.vehicle_response);
  out["warnings"] = r.warnings;  // every result's warnings, a list (the package issues them too)
  if (!r.envelopes.empty()) {  // outputs.envelopes: envelopes.csv's columns
    const Envelopes& e = r.envelopes;
    py::dict env;
    env["x"] = Array(e.x);
    env["moment_max"] = Array(e.moment_max);
    env["moment_min"] = Array(e.moment_min);
    env["shear_max"] = Array(e.shear_max);
    env["shear_min"] = Array(e.shear_min);
    env["deflection_max"] = Array(e.deflection_max);
    env["deflection_min"] = Array(e.deflection_min);
    out["envelopes"] = env;
  }
  out["summary"] = summary;
  return out;
}

py::dict ModesPy(const ConfigHandle& c, int count) {
  if (count < 1) throw InputError("count: must be at least 1");
  NaturalModes modes;
  {
    py::gil_scoped_release release;
    const auto model = BuildBridgeModel(c.config.bridge, RequiredMeshLinesX(c.config.outputs));
    modes = SolveNaturalModes(*model, count);
  }
  const Vector f = modes.frequencies_hz();
  std::vector<double> freq(f.data(), f.data() + f.size());
  std::vector<std::string> kinds;
  std::vector<int> half_waves;
  for (size_t k = 0; k < freq.size(); ++k) {
    kinds.push_back(modes.labels[k].kind);
    half_waves.push_back(modes.labels[k].half_waves);
  }
  py::dict d;
  d["frequencies_hz"] = Array(freq);
  d["kinds"] = kinds;
  d["half_waves"] = half_waves;
  return d;
}

py::dict InfluencePy(const ConfigHandle& c, bool unit, double step) {
  InfluenceTable t;
  std::vector<std::string> columns;
  {
    py::gil_scoped_release release;
    t = ConfigInfluence(c.config, unit, step, &columns);
  }
  py::dict d;
  d["position"] = Array(t.position);
  for (size_t o = 0; o < columns.size(); ++o) d[py::str(columns[o])] = Column(t.values, static_cast<Eigen::Index>(o));
  return d;
}

py::dict Weights(const std::vector<GroupWeight>& groups) {
  py::dict d;
  for (const GroupWeight& g : groups) d[py::str(g.name)] = g.weight;
  return d;
}

// model_adequacy of identification.yaml / calibration.yaml as a dict.
py::dict AdequacyDict(const ModelAdequacy& a) {
  py::dict d, channels;
  d["ratio"] = a.ratio;
  d["threshold"] = a.threshold;
  d["adequate"] = a.adequate;
  for (const ChannelAdequacy& c : a.channels) {
    py::dict ch;
    ch["ratio"] = c.ratio;
    ch["residual_rms"] = c.residual_rms;
    ch["noise_estimate"] = c.noise_estimate;
    ch["lag1_autocorrelation"] = c.lag1_autocorrelation;
    channels[py::str(c.name)] = ch;
  }
  d["channels"] = channels;
  return d;
}

// `identify` of a config with an `identification` section: forces.csv as a
// dict, the static weights, groups and vehicles of identification.yaml.
py::dict IdentifyPy(const ConfigHandle& c) {
  IdentificationSetup setup = LoadIdentification(c.doc);
  IdentifyRun run;
  {
    py::gil_scoped_release release;
    run = RunIdentification(&setup);
  }
  const IdentificationResult& r = run.result;
  py::dict out;
  out["method"] = setup.method;
  out["forces"] = Table(r.time, r.axle_columns, r.forces);
  py::dict weights;
  for (size_t a = 0; a < r.axle_columns.size(); ++a) weights[py::str(r.axle_columns[a])] = r.static_weights[a];
  out["static_axle_weights"] = weights;
  out["gross_weight"] = r.gross_weight;
  out["axle_group_weights"] = Weights(AxleGroupWeights(setup.config, r.static_weights));
  if (setup.config.vehicles.size() > 1) out["vehicle_gross_weights"] = Weights(VehicleWeights(setup.config, r.static_weights));
  py::dict fit;
  fit["time"] = Array(r.time);
  for (size_t ch = 0; ch < r.channels.size(); ++ch) {
    fit[py::str("measured:" + r.channels[ch])] = Column(r.measured, static_cast<Eigen::Index>(ch));
    fit[py::str("simulated:" + r.channels[ch])] = Column(r.fit, static_cast<Eigen::Index>(ch));
  }
  out["fit"] = fit;
  out["regularization_weight"] = r.lambda;
  if (setup.method != "moses") {
    out["prior"] = ForcePriorName(r.prior);
    out["noise_scale"] = r.noise_scale;
    out["model_adequacy"] = AdequacyDict(r.adequacy);
  }
  if (setup.method != "moses" && r.prior == ForcePrior::kVehicle) {
    py::dict q;  // each axle's quarter car of the vehicle the evidence chose (regularization.prior: vehicle)
    q["body_hz"] = r.vehicle_spectrum.body_hz;
    q["hop_hz"] = r.vehicle_spectrum.hop_hz;
    q["damping"] = r.vehicle_spectrum.damping;
    q["mass_ratio"] = r.vehicle_spectrum.mass_ratio;
    out["quarter_car"] = q;
    out["road_coherence"] = r.road_coherence;
    out["pitch_ratio"] = r.vehicle_pitch_ratio;
    out["axle_dynamic_scale"] = r.vehicle_axle_scales;
    out["dynamic_load_coefficient"] = r.dynamic_load_coefficient;
  }
  if (setup.method != "moses" && r.prior == ForcePrior::kKnownVehicle) {
    out["roads"] = r.known_vehicle_roads;  // regularization.prior: known_vehicle
    out["dynamic_scale"] = r.known_vehicle_scale;
    out["road_class"] = r.known_vehicle_class;  // "" for a PSD road or a given G_d(n0)
    py::dict classes;  // with road_classes of two or more, as identification.yaml's
    if (r.known_vehicle_class_evidence.size() > 1)
      for (const auto& [c, e] : r.known_vehicle_class_evidence) classes[py::str(c)] = e;
    out["road_class_evidence"] = classes;
    py::dict std_dev, dynamic;  // identification.yaml's regularization.expected_errors
    for (size_t a = 0; a < r.axle_columns.size() && a < r.static_weight_std.size(); ++a) {
      std_dev[py::str(r.axle_columns[a])] = r.static_weight_std[a];
      dynamic[py::str(r.axle_columns[a])] = r.dynamic_error_expected[a];
    }
    out["static_weight_std"] = std_dev;
    out["expected_errors_valid"] = r.expected_errors_valid;
    out["dynamic_error_expected"] = dynamic;
  }
  out["warning"] = r.warning;  // kept: the result's own warning as one string ("" for none)
  std::vector<std::string> warnings;  // every result's warnings, a list (the package issues them too)
  if (run.estimated && !run.kinematics.warning.empty())
    warnings.push_back("identification.estimate: " + run.kinematics.warning);
  if (!r.warning.empty()) warnings.push_back(r.warning);
  out["warnings"] = warnings;
  if (setup.spec.baseline != Baseline::kNone) {  // identification.yaml's baseline
    py::dict b;
    b["removed"] = r.baseline.method;
    b["unloaded_samples"] = r.baseline.unloaded_samples;
    b["offset"] = r.baseline.offset;
    b["slope"] = r.baseline.slope;
    out["baseline"] = b;
  }
  if (run.checked) {  // identification.yaml's discretization_check
    const DiscretizationCheck& c = run.discretization;
    py::dict d;
    std::vector<int> mesh = {c.mesh_longitudinal};
    if (c.mesh_transverse > 0) mesh.push_back(c.mesh_transverse);
    d["refined_mesh"] = mesh;
    d["refined_time_step"] = c.time_step;
    d["gross_weight_error"] = c.gross_weight_error;
    py::dict axles;
    for (size_t a = 0; a < c.static_weight_error.size() && a < r.axle_columns.size(); ++a)
      axles[py::str(r.axle_columns[a])] = c.static_weight_error[a];
    d["static_axle_weight_errors"] = axles;
    d["converged"] = c.warning.empty();
    out["discretization_check"] = d;
  }
  if (run.estimated) {
    py::dict k;
    k["speed"] = run.kinematics.speed;
    k["entry_time"] = run.kinematics.entry_time;
    k["axle_offsets"] = run.kinematics.axle_offsets;
    if (setup.estimate.lateral) {
      k["centreline_y"] = run.kinematics.centreline_y;
      k["centreline_y_std"] = run.kinematics.centreline_y_std;
      k["warning"] = run.kinematics.warning;
    }
    out["estimated"] = k;
  }
  return out;
}

// A Python progress callback given to a run: called from the library's
// threads (which hold no GIL) under the GIL. An exception it raises is kept
// and stops the run as Ctrl-C does (the next poll sees g_stop); run() then
// raises it to the caller as itself, and clears the stop so that it does
// not reach the next call.
class ProgressCallback {
 public:
  ProgressCallback(py::object fn, const char* takes) : fn_(std::move(fn)) {
    if (!fn_.is_none() && !PyCallable_Check(fn_.ptr()))
      throw InputError(std::string("progress: expected a callable taking ") + takes + ", got " + TypeName(fn_));
  }
  bool given() const { return !fn_.is_none(); }
  // invoke(fn) under the GIL, unless an earlier call raised.
  template <class Invoke>
  void call(Invoke invoke) {
    py::gil_scoped_acquire gil;
    if (raised_) return;
    try {
      invoke(fn_);
    } catch (py::error_already_set& e) {
      raised_ = std::make_unique<py::error_already_set>(std::move(e));
      g_stop.store(true);
    }
  }
  // work() without the GIL; the callback's exception, if it raised one,
  // instead of the stop it caused (or of the result, when it raised after
  // the run's last poll).
  template <class Work>
  auto run(Work work) -> decltype(work()) {
    std::optional<decltype(work())> out;
    try {
      py::gil_scoped_release release;
      out = work();
    } catch (const Interrupted&) {
      if (!raised_) throw;
    }
    if (raised_) {
      g_stop.store(false);
      raised_->restore();
      throw py::error_already_set();
    }
    return std::move(*out);
  }

 private:
  py::object fn_;
  std::unique_ptr<py::error_already_set> raised_;
};

// `calibrate` of a config with a `calibration` section: per parameter its
// initial value, estimate, std dev and bounds; costs, iterations; the
// calibrated config (load_config's input for predictions).
py::dict CalibratePy(const ConfigHandle& c, py::object progress) {
  CalibrationSetup setup = LoadCalibrationForRun(c.doc);
  // progress(dict) after each Gauss-Newton iteration.
  ProgressCallback callback(progress, "one dict");
  if (callback.given())
    setup.spec.progress = [&callback](const CalibrationIteration& it) {
      callback.call([&](const py::object& f) {
        py::dict d;
        d["iteration"] = it.iteration;
        d["cost"] = it.cost;
        d["cost_change"] = it.cost_change;
        d["step_norm"] = it.step_norm;
        d["successful"] = it.successful;
        f(d);
      });
    };
  const CalibrationResult r = callback.run([&] { return Calibrate(setup.factory, setup.record, setup.spec); });
  py::dict parameters;
  for (size_t j = 0; j < setup.spec.parameters.size(); ++j) {
    py::dict p;
    p["initial"] = r.initial[j];
    p["estimate"] = r.estimate[j];
    p["std_dev"] = r.std_dev[j];
    p["bounds"] = std::vector<double>{setup.spec.parameters[j].lower, setup.spec.parameters[j].upper};
    parameters[py::str(setup.spec.parameters[j].path)] = p;
  }
  py::dict out;
  out["parameters"] = parameters;
  out["cost_initial"] = r.cost_initial;
  out["cost_final"] = r.cost_final;
  out["iterations"] = r.iterations;
  out["time_shift"] = r.time_shift;
  std::vector<std::string> warnings = setup.warnings;
  warnings.insert(warnings.end(), r.warnings.begin(), r.warnings.end());
  out["warnings"] = warnings;
  out["model_adequacy"] = AdequacyDict(r.adequacy);
  for (const bool gains : {true, false}) {  // calibration.yaml's channel_gains / channel_offsets
    const std::vector<double>& v = gains ? r.channel_gain : r.channel_offset;
    const std::vector<double>& sd = gains ? r.channel_gain_std_dev : r.channel_offset_std_dev;
    if (v.empty()) continue;
    py::dict d;
    for (size_t k = 0; k < v.size(); ++k) {
      py::dict e;
      e["estimate"] = v[k];
      e["std_dev"] = sd[k];
      d[py::str(setup.record.channels[k])] = e;
    }
    out[gains ? "channel_gains" : "channel_offsets"] = d;
  }
  ConfigHandle calibrated;
  calibrated.config = setup.factory(r.estimate);
  // The document with the estimates substituted (calibrated.yaml's text,
  // file paths still relative to the input's directory), so that yaml() and
  // load_config(calibrated, overrides) see the calibrated values.
  calibrated.doc = ConfigDocumentFromString(setup.emit(r.estimate, c.doc.directory), c.doc.file);
  calibrated.doc.directory = c.doc.directory;
  out["calibrated"] = calibrated;
  return out;
}

// spectrum: the CLI's spectrum command on a table given as a dict of
// equal-length 1-d arrays with "time" (simulate's "response", say) or as a
// CSV file's path.
py::dict SpectrumPy(py::object table, py::object columns, const std::string& window, const std::string& detrend,
                    int pad, int peaks, double fmin, double fmax) {
  SpectrumCommandOptions o;
  if (!columns.is_none()) {
    if (py::isinstance<py::str>(columns)) throw InputError("columns: expected a list of column names, not one string");
    for (py::handle c : columns) o.columns.push_back(py::str(c));
  }
  o.window = window;
  o.detrend = detrend;
  o.pad = pad;
  o.peaks = peaks;
  o.f_min = fmin;
  o.f_max = fmax;
  SpectraTable s;
  if (py::isinstance<py::str>(table) || py::hasattr(table, "__fspath__")) {
    const std::string file = py::str(py::module_::import("os").attr("fspath")(table));
    py::gil_scoped_release release;
    s = SpectraOfCsv(file, o);
  } else if (py::isinstance<py::dict>(table)) {
    std::vector<double> time;
    std::vector<std::string> names;
    Matrix values;
    const py::dict d = table.cast<py::dict>();
    if (!d.contains("time")) throw InputError("<dict>: no 'time' entry (the samples' times, s)");
    std::vector<std::vector<double>> cols;
    for (auto item : d) {
      const std::string name = py::str(item.first);
      py::array_t<double, py::array::c_style | py::array::forcecast> a;
      try {
        a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(item.second);
      } catch (const py::error_already_set&) {
      }
      if (!a || a.ndim() != 1) throw InputError("<dict>: '" + name + "' is not a 1-d array of numbers");
      cols.emplace_back(a.data(), a.data() + a.size());
      names.push_back(name);
      if (cols.back().size() != cols.front().size())
        throw InputError("<dict>: '" + name + "' has " + std::to_string(cols.back().size()) + " samples, '" +
                         names.front() + "' " + std::to_string(cols.front().size()));
    }
    values.resize(static_cast<Eigen::Index>(cols.front().size()), static_cast<Eigen::Index>(cols.size()));
    for (size_t c = 0; c < cols.size(); ++c) {
      values.col(static_cast<Eigen::Index>(c)) = Eigen::Map<const Vector>(cols[c].data(), values.rows());
      if (names[c] == "time") time = cols[c];
    }
    py::gil_scoped_release release;
    s = ComputeSpectra(time, names, values, o, "<dict>");
  } else {
    throw InputError("spectrum: expected a dict of arrays with 'time' or a CSV file's path, got " + TypeName(table));
  }
  py::dict spectrum;  // spectrum.csv
  spectrum["frequency"] = Column(s.frequency, 0);
  for (size_t c = 0; c < s.columns.size(); ++c)
    spectrum[py::str(s.columns[c])] = Column(s.density, static_cast<Eigen::Index>(c));
  py::dict peak_lists;  // spectrum.yaml's peaks
  for (size_t c = 0; c < s.columns.size(); ++c) {
    py::list l;
    for (const SpectralPeak& p : s.peaks[c]) {
      py::dict e;
      e["frequency_hz"] = p.frequency;
      e["density"] = p.density;
      l.append(e);
    }
    peak_lists[py::str(s.columns[c])] = l;
  }
  py::dict out;
  out["spectrum"] = spectrum;
  out["peaks"] = peak_lists;
  out["sampling_hz"] = 1.0 / s.dt;
  out["resolution_hz"] = s.resolution;
  return out;
}

// A YAML file's content as Python values (maps -> dict, sequences -> list,
// scalars -> int, float, bool, None or str), for the commands' summaries.
py::object FromYaml(const YAML::Node& n) {
  if (n.IsMap()) {
    py::dict d;
    for (const auto& kv : n) d[py::str(kv.first.Scalar())] = FromYaml(kv.second);
    return std::move(d);
  }
  if (n.IsSequence()) {
    py::list l;
    for (const auto& v : n) l.append(FromYaml(v));
    return std::move(l);
  }
  if (!n.IsScalar() || n.Scalar() == "~" || n.Scalar() == "null") return py::none();
  const std::string& t = n.Scalar();
  if (n.Tag() == "!") return py::str(t);  // quoted: a string whatever it reads like
  if (t == "true") return py::bool_(true);
  if (t == "false") return py::bool_(false);
  char* end = nullptr;
  const long long i = std::strtoll(t.c_str(), &end, 10);
  if (!t.empty() && *end == '\0') return py::int_(i);
  const double x = std::strtod(t.c_str(), &end);
  if (!t.empty() && *end == '\0') return py::float_(x);
  if (t == ".nan" || t == "nan") return py::float_(NAN);
  if (t == ".inf" || t == "inf") return py::float_(INFINITY);
  if (t == "-.inf" || t == "-inf") return py::float_(-INFINITY);
  return py::str(t);
}

py::object ReadYamlPy(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw InputError(path + ": " + e.what());
  }
  return FromYaml(root);
}

// One of the CLI's file-writing commands, in-process: `config` a YAML file's
// path (the commands read their config, manifest and records as files),
// `overrides` its --set strings, the files in `output`, nothing printed.
// `progress(done, total)` (sweep, batch) runs under the GIL from the worker
// threads; an exception it raises stops the command (the Ctrl-C path) and
// reaches the caller as itself. Returns the command's exit status.
template <class Run>
int RunCommandPy(const std::string& config, const std::string& output, const std::vector<std::string>& overrides,
                 py::object progress, Run run) {
  CommonOptions common;
  common.config = config;
  common.output_dir = output;
  common.overrides = overrides;
  common.quiet = true;
  ProgressCallback callback(progress, "(done, total)");
  if (callback.given())
    common.progress = [&callback](size_t done, size_t total) {
      callback.call([&](const py::object& f) { f(done, total); });
    };
  const int status = callback.run([&] { return run(common); });
  return status;
}

int SweepPy(const std::string& config, const std::vector<std::string>& vary, const std::string& output, int jobs,
            const std::vector<std::string>& overrides, py::object progress) {
  if (jobs < 0) throw InputError("jobs: must be >= 0 (0: every core)");
  return RunCommandPy(config, output, overrides, progress,
                      [&](const CommonOptions& c) { return RunSweep(c, vary, jobs); });
}

int BatchPy(const std::string& config, const std::string& manifest, const std::string& output,
            const std::string& command, int jobs, const std::vector<std::string>& overrides, py::object progress) {
  if (jobs < 0) throw InputError("jobs: must be >= 0 (0: every core)");
  if (command != "identify" && command != "calibrate")
    throw InputError("command: '" + command + "' is not one of identify, calibrate");
  BatchOptions o;
  o.manifest = manifest;
  o.command = command;
  o.jobs = jobs;
  return RunCommandPy(config, output, overrides, progress, [&](const CommonOptions& c) { return RunBatch(c, o); });
}

int WimPy(const std::string& config, const std::string& output, const std::vector<std::string>& overrides,
          py::object progress) {
  return RunCommandPy(config, output, overrides, progress, [&](const CommonOptions& c) { return RunWim(c); });
}

int PlanPy(const std::string& config, const std::string& output, const std::vector<std::string>& overrides) {
  return RunCommandPy(config, output, overrides, py::none(), [&](const CommonOptions& c) { return RunPlan(c); });
}

}  // namespace
}  // namespace brvean

PYBIND11_MODULE(_brvean, m) {
  using namespace brvean;
  m.doc() = "brvean: bridge-vehicle interaction (the compiled part; see the package's docstring)";
  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<RunError> run_error(m, "RunError", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      input_error(e.what());
    } catch (const RunError& e) {
      run_error(e.what());
    } catch (const Interrupted&) {
      g_stop.store(false);
      // The signal handler's exception (KeyboardInterrupt) is still set.
      if (!PyErr_Occurred()) PyErr_SetNone(PyExc_KeyboardInterrupt);
    }
  });
  g_main_thread = py::module_::import("threading").attr("main_thread")().attr("ident").cast<unsigned long>();
  SetInterruptHook(&PythonWantsStop);
  py::class_<ConfigHandle>(m, "Config", "A loaded, validated config (load_config)")
      .def_property_readonly("source", [](const ConfigHandle& c) { return c.doc.file; })
      .def_property_readonly("title", [](const ConfigHandle& c) { return c.config.title; })
      .def("yaml", [](const ConfigHandle& c) {
        YAML::Emitter e;
        e << c.doc.root;
        return std::string(e.c_str());
      }, "The config as YAML (with overrides and included vehicles)");
  m.def("load_config", &LoadConfigPy, py::arg("source"), py::arg("overrides") = py::none(),
        "Loads a config: a YAML file's path, a dict of the same structure or a Config (e.g. a calibrated one); `overrides` a dict "
        "{path: value} or a list of 'path=value' (the CLI's --set). Raises InputError.");
  m.def("simulate", &SimulatePy, py::arg("config"),
        "The coupled crossing: dict of 'response', 'static_response', 'wheel_forces', "
        "'vehicle_response' (column name -> numpy array, as the CLI's CSV files), 'envelopes' (with "
        "outputs.envelopes: true) and 'summary'.");
  m.def("modes", &ModesPy, py::arg("config"), py::arg("count") = 10,
        "Natural frequencies (Hz), kinds and half-wave counts of the bridge's first `count` modes.");
  m.def("influence", &InfluencePy, py::arg("config"), py::arg("unit") = false, py::arg("step") = 0.05,
        "Static influence lines: 'position' and one array per output (as influence.csv).");
  m.def("identify", &IdentifyPy, py::arg("config"),
        "Axle forces from the config's identification record: 'forces' (as forces.csv), "
        "'static_axle_weights', 'gross_weight', 'axle_group_weights', 'fit', ...");
  m.def("calibrate", &CalibratePy, py::arg("config"), py::arg("progress") = py::none(),
        "Fits the config's calibration parameters to its record: 'parameters' (initial, estimate, std_dev, "
        "bounds per path), costs, iterations and 'calibrated' (a Config for predictions). `progress`: a callable "
        "given {iteration, cost, cost_change, step_norm, successful} after each iteration; an exception it "
        "raises stops the fit and reaches the caller.");
  m.def("spectrum", &SpectrumPy, py::arg("table"), py::arg("columns") = py::none(), py::arg("window") = "hann",
        py::arg("detrend") = "linear", py::arg("pad") = 4, py::arg("peaks") = 5, py::arg("fmin") = 0.0,
        py::arg("fmax") = 0.0,
        "Auto-spectra (the CLI's spectrum): `table` a dict of 1-d arrays with 'time' (e.g. simulate(...)['response']) "
        "or a CSV file's path; `columns` (default all but time and front_x:*), `window` hann | none, `detrend` "
        "linear | mean | none, `pad` 1-64, `peaks` 1-100, `fmin` / `fmax` (Hz, 0: defaults). Returns 'spectrum' "
        "(spectrum.csv: 'frequency' and one density per column, units^2/Hz one-sided), 'peaks' (per column a list of "
        "{frequency_hz, density}), 'sampling_hz', 'resolution_hz'.");
  m.def("_sweep", &SweepPy, py::arg("config"), py::arg("vary"), py::arg("output"), py::arg("jobs"),
        py::arg("overrides"), py::arg("progress"));
  m.def("_batch", &BatchPy, py::arg("config"), py::arg("manifest"), py::arg("output"), py::arg("command"),
        py::arg("jobs"), py::arg("overrides"), py::arg("progress"));
  m.def("_wim", &WimPy, py::arg("config"), py::arg("output"), py::arg("overrides"), py::arg("progress"));
  m.def("_plan", &PlanPy, py::arg("config"), py::arg("output"), py::arg("overrides"));
  m.def("_read_yaml", &ReadYamlPy, py::arg("path"));
  m.def("version", [] { return std::string(BRVEAN_VERSION); }, "The project version (the CLI's brvean --version).");
}
