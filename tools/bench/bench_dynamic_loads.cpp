// Benchmark (prints numbers; not a pass/fail test): how well
// `identify` recovers the dynamic part of real axle loads. Per case: a
// library vehicle with hysteretic leaf-spring suspensions (the seed's control
// truck, the three-axle rigid truck) crosses a bridge on an ISO 8608 road; the
// record comes from a *different* discretisation (full FE on a mesh 4x finer,
// dt 0.5 ms) than the one identifying (the config's mesh, impulse responses
// of its modes), sampled at 1 kHz with Gaussian noise of a fraction of each
// channel's mean |response| (synthetic_record.h); identify with the default
// spec (prior auto, 200 Hz). Scores per axle (identification_score.h):
// static weight error, RPE, error and correlation of the dynamic part, and
// the Bayesian Cramer-Rao bound of the dynamic part's error for the case's
// sensors and noise (DynamicLoadBound: the expected error of the best
// estimator for loads with the truth's own autocovariance, Gaussian and
// stationary - an assumption; model error not included); `joint` the same
// with the axles' joint auto- and cross-covariances known (BoundPrior::
// kJointAxles: the second-order statistics of a known vehicle).
// --stated-class K: the identification's config states road class K;
// --road-classes A,B,C,D: the known-vehicle prior's candidate classes (a
// line per case with the class chosen and each one's log evidence).
// --vehicle-statistics K adds a line per case: the same estimator with the
// joint statistics of the vehicle on K other roads of the class (seeds
// 101 ..; statistics_estimate, its error on the record) and the expected
// error of that estimator when the record's road is one more of the class
// (statistics_bound: the posterior variance under the ensemble's
// covariances, Gaussian - an assumption): the bound of the known vehicle on
// an unknown road, where `joint` assumes the record's own road known; the
// same two for the whole force (statistics_rpe%, statistics_estimate_rpe%).
// Usage: bench_dynamic_loads [--quick] [--deck] [--same-mesh] [--gauges] [--known]
// [--known-iterations N] [--seeds N] [--noise F] [--prior P] [--case V/R/S] [--vehicle-statistics
// K] [--stated-class K] [--road-classes A,B,..]
//   --same-mesh: the record from the identification's own mesh (full FE,
//   0.5 ms): no discretisation error, the method and time step still other.
//   --gauges: the deck's 7 strain gauges only (default: its 9 outputs).
//   --known: the vehicle is known and the road is not: calibrate the road
//   profile (knots every 0.25 m, vehicle held) and score the calibrated
//   model's axle forces instead of identify's.
//   default: beam 20 m, 3 moment channels; 2 vehicles x ISO A, B, C x 10, 15,
//   20, 25 m/s; --deck adds the Ma Tau Wai deck with its 7 gauges (slow:
//   ~10 s a case); --quick one case per vehicle (class B, 15 m/s).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "brvean/calibration.h"
#include "brvean/force_identification.h"
#include "brvean/identification_score.h"
#include "brvean/interaction_solver.h"
#include "brvean/synthetic_record.h"
#include "config/calibration_config.h"
#include "config/config_loader.h"

using namespace brvean;

namespace {

const std::string kSource = BRVEAN_SOURCE_DIR;
// --same-mesh: the truth on the identification's own mesh (still full FE at
// 0.5 ms against modal at 1 ms): the identification without the finer
// mesh's discretisation error.
bool g_same_mesh = false;
// --gauges: on the deck only its 7 strain gauges (not the midspan moment
// and deflection), the sensor layout.
bool g_gauges_only = false;
// --stated-class K: the identification's config states road class K (the
// record's road keeps the case's): what a known-vehicle prior simulates.
std::string g_stated_class;

// The 20 m beam of the seed's Table 1 (configs/table1_20m_beam.yaml: EI,
// mass), 2% damping; moments at the quarter points and midspan.
std::string Beam(int elements) {
  return "bridge: {type: beam, span: 20.0, flexural_rigidity: 14.45e9, mass_per_length: 8613.5, "
         "mesh: "
         "{longitudinal: " +
         std::to_string(elements) +
         "}, damping: {ratio: 0.02, modes: [1, 2]}}\n"
         "outputs: {sections: [{name: q1, x: 5.0}, {name: mid, x: 10.0}, {name: q3, x: 15.0}]}\n";
}

struct Case {
  std::string bridge, vehicle, road;
  double speed;
};

ConfigDocument MakeDocument(const Case& c, bool truth, double dt, const std::string& extra = "",
                            int road_seed = 7) {
  std::string text;
  std::vector<std::string> set;
  if (c.bridge == "beam") {
    text = Beam(truth && !g_same_mesh ? 80 : 20);
  } else {
    const ConfigDocument mtw = LoadConfigDocument(kSource + "/configs/ma_tau_wai.yaml");
    YAML::Emitter e;
    e << YAML::BeginMap << YAML::Key << "bridge" << YAML::Value << mtw.root["bridge"] << YAML::Key
      << "outputs" << YAML::Value << mtw.root["outputs"] << YAML::EndMap;
    text = std::string(e.c_str()) + "\n";
    if (truth && !g_same_mesh) {
      const int nx = mtw.root["bridge"]["mesh"]["longitudinal"].as<int>();
      const int ny = mtw.root["bridge"]["mesh"]["transverse"].as<int>();
      set = {"bridge.mesh.longitudinal=" + std::to_string(2 * nx),
             "bridge.mesh.transverse=" + std::to_string(2 * ny)};
    }
  }
  const std::string lane = c.bridge == "beam" ? "" : ", centreline_y: 2.648";
  text += "vehicles: [{include: vehicles/" + c.vehicle +
          ".yaml, speed: " + std::to_string(c.speed) + lane + "}]\n";
  const std::string road_class = !truth && !g_stated_class.empty() ? g_stated_class : c.road;
  text += "road: {approach: 20.0, roughness: {model: iso8608, class: " + road_class +
          ", seed: " + std::to_string(road_seed) + ", tyre_patch: 0.24}}\n";
  text += "analysis: {time_step: " + std::to_string(dt) +
          ", method: " + (truth ? "full" : "modal") + ", modes: 30, free_vibration: 0.3}\n";
  ConfigDocument doc =
      ConfigDocumentFromString(text + extra, kSource + "/configs/bench_dynamic_loads.yaml");
  ExpandVehicleIncludes(&doc);
  for (const auto& s : set) ApplyOverride(&doc, s);
  return doc;
}

Config Make(const Case& c, bool truth, double dt) {
  return ParseConfig(MakeDocument(c, truth, dt));
}

// The known vehicle ("known vehicle, unknown road"): the road
// profile calibrated from the record with the vehicle held (knots every
// `spacing` m, the PSD prior, at most `iterations` Levenberg-Marquardt
// steps), then the calibrated model's axle forces
// scored like an identification's (block means at `rate` while each axle is
// on the span).
IdentificationResult KnownVehicle(const Case& c, const MeasuredRecord& rec,
                                  const std::vector<std::string>& channels, double spacing,
                                  int iterations, double* seconds) {
  namespace fs = std::filesystem;
  const fs::path file = fs::temp_directory_path() / "bench_dynamic_loads_record.csv";
  {
    std::ofstream csv(file);
    csv << "time";
    for (const auto& ch : channels) csv << "," << ch;
    csv << "\n";
    csv.precision(17);
    for (size_t k = 0; k < rec.time.size(); ++k) {
      csv << rec.time[k];
      for (size_t j = 0; j < channels.size(); ++j)
        csv << "," << rec.values(static_cast<Eigen::Index>(k), j);
      csv << "\n";
    }
  }
  const Config base = Make(c, false, 0.001);
  double length = 0;
  for (const auto& a : AxleLayoutOf(base.vehicles[0], base.bridge).axles)
    length = std::max(length, a.offset);
  const int knots =
      static_cast<int>((base.road.approach + base.bridge.extent().length() + length + 1) /
                       spacing) +
      1;
  std::string list;
  for (const auto& ch : channels) list += (list.empty() ? "" : ", ") + ch;
  const std::string cal =
      "calibration:\n  measured: {file: " + file.string() + ", units: si, channels: [" + list +
      "]}\n  parameters:\n    - {path: road.roughness, fit: profile, knots: " +
      std::to_string(knots) + "}\n  max_iterations: " + std::to_string(iterations) + "\n";
  const CalibrationSetup setup = LoadCalibration(MakeDocument(c, false, 0.001, cal));
  const auto t0 = std::chrono::steady_clock::now();
  const CalibrationResult r = Calibrate(setup.factory, setup.record, setup.spec);
  const SimulationResult sim = Simulate(setup.factory(r.estimate));
  *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  fs::remove(file);
  // The fitted model's forces on a 200 Hz grid while each axle is on the span.
  IdentificationResult id;
  id.axle_columns = sim.axle_columns;
  const std::vector<AxleLine> axles = AxleLayoutOf(base.vehicles[0], base.bridge).axles;
  const double dt = 0.005, span = base.bridge.extent().length();
  for (double t = dt / 2; t < sim.time.back() - dt; t += dt) id.time.push_back(t);
  id.forces = Matrix::Constant(static_cast<Eigen::Index>(id.time.size()),
                               static_cast<Eigen::Index>(axles.size()), NAN);
  std::vector<double> sum(axles.size(), 0.0);
  std::vector<int> count(axles.size(), 0);
  size_t i = 0;
  for (size_t k = 0; k < id.time.size(); ++k) {
    double total = 0;
    int n = 0;
    std::vector<double> block(axles.size(), 0.0);
    double x_front = 0;
    while (i < sim.time.size() && sim.time[i] < id.time[k] - dt / 2) ++i;
    for (size_t j = i; j < sim.time.size() && sim.time[j] < id.time[k] + dt / 2; ++j, ++n) {
      for (size_t a = 0; a < axles.size(); ++a)
        block[a] += sim.axle_forces(static_cast<Eigen::Index>(j), a);
      x_front += sim.front_x(static_cast<Eigen::Index>(j), 0);
      total += 1;
    }
    if (n == 0) continue;
    x_front /= total;
    for (size_t a = 0; a < axles.size(); ++a) {
      const double x = x_front - axles[a].offset;
      if (x < 0 || x > span) continue;
      id.forces(static_cast<Eigen::Index>(k), a) = block[a] / n;
      sum[a] += block[a] / n;
      ++count[a];
    }
  }
  for (size_t a = 0; a < axles.size(); ++a)
    id.static_weights.push_back(count[a] ? sum[a] / count[a] : 0.0);
  return id;
}

std::vector<std::string> Channels(const Config& c) {
  std::vector<std::string> ch;
  const bool all = !g_gauges_only || c.outputs.gauges.empty();
  if (all)
    for (const auto& s : c.outputs.sections) ch.push_back("moment:" + s.name);
  for (const auto& g : c.outputs.gauges) ch.push_back("strain:" + g.name);
  if (all)
    for (const auto& d : c.outputs.deflections) ch.push_back("deflection:" + d.name);
  return ch;
}

// The command line's settings.
struct BenchOptions {
  bool quick = false, deck = false, known = false;
  std::string only;  // --case VEHICLE/ROAD/SPEED: that case alone
  int statistics =
      0;  // --vehicle-statistics K: the known vehicle's force statistics from K other roads
  // The road calibration's steps with --known: 10 stopped it short (2-axle
  // dynamic error 0.331, 3-axle 0.646); 40 and 100 give the same 0.244 /
  // 0.336 (class B, 15 m/s): converged.
  int known_iterations = 40;
  int seeds = 1;
  double noise = 0.02;
  IdentificationSpec spec;
};

// Parses the command line into `o`; false (after a message) on bad usage.
bool ParseArgs(int argc, char** argv, BenchOptions* opts) {
  BenchOptions& o = *opts;
  bool& quick = o.quick;
  bool& deck = o.deck;
  bool& known = o.known;
  std::string& only = o.only;
  int& statistics = o.statistics;
  int& known_iterations = o.known_iterations;
  int& seeds = o.seeds;
  double& noise = o.noise;
  IdentificationSpec& spec = o.spec;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--quick"))
      quick = true;
    else if (!std::strcmp(argv[i], "--deck"))
      deck = true;
    else if (!std::strcmp(argv[i], "--known"))
      known = true;
    else if (!std::strcmp(argv[i], "--same-mesh"))
      g_same_mesh = true;
    else if (!std::strcmp(argv[i], "--gauges"))
      g_gauges_only = true;
    else if (!std::strcmp(argv[i], "--vehicle-statistics") && i + 1 < argc)
      statistics = std::atoi(argv[++i]);
    else if ((!std::strcmp(argv[i], "--known-iterations") || !std::strcmp(argv[i], "--seeds")) &&
             i + 1 < argc) {
      const char* flag = argv[i];
      int* value = !std::strcmp(flag, "--seeds") ? &seeds : &known_iterations;
      char* end = nullptr;
      const long v = std::strtol(argv[++i], &end, 10);
      if (*argv[i] == '\0' || *end != '\0' || v < 1 || v > 100000) {
        std::fprintf(stderr, "bench_dynamic_loads: %s: a whole number from 1 to 100000\n", flag);
        return false;
      }
      *value = static_cast<int>(v);
    } else if (!std::strcmp(argv[i], "--stated-class") && i + 1 < argc)
      g_stated_class = argv[++i];
    else if (!std::strcmp(argv[i], "--road-classes") && i + 1 < argc) {
      // A, B, C, D: the known-vehicle prior's candidates
      // (IdentificationSpec::known_vehicle_classes).
      std::string list = argv[++i];
      for (size_t from = 0; from <= list.size();) {
        const size_t comma = std::min(list.find(',', from), list.size());
        spec.known_vehicle_classes.push_back(list.substr(from, comma - from));
        from = comma + 1;
      }
    } else if (!std::strcmp(argv[i], "--noise") && i + 1 < argc)
      noise = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--case") && i + 1 < argc)
      only = argv[++i];
    else if (!std::strcmp(argv[i], "--prior") && i + 1 < argc) {
      if (!ParseForcePrior(argv[++i], &spec.prior)) {
        std::fprintf(
            stderr,
            "bench_dynamic_loads: --prior: auto, smooth, spectral, vehicle or known_vehicle\n");
        return false;
      }
    } else {
      std::fprintf(stderr,
                   "usage: bench_dynamic_loads [--quick] [--deck] [--same-mesh] [--gauges] "
                   "[--known] [--known-iterations N] [--seeds N] [--noise F] "
                   "[--prior auto|smooth|spectral|vehicle|known_vehicle] [--case "
                   "VEHICLE/ROAD/SPEED, e.g. rigid_3axle/C/10] "
                   "[--vehicle-statistics K] [--stated-class K] [--road-classes A,B,C,D]\n");
      return false;
    }
  }
  return true;
}

// One case: the record of the finer model, its identification over the
// seeds, a row of means.
void RunCase(const Case& c, const BenchOptions& o) {
  const bool known = o.known;
  const int statistics = o.statistics, known_iterations = o.known_iterations, seeds = o.seeds;
  const double noise = o.noise;
  const IdentificationSpec& spec = o.spec;
  const Config truth = Make(c, true, 0.0005), model = Make(c, false, 0.001);
  const SimulationResult run = Simulate(truth);
  // --vehicle-statistics: the known vehicle on K other roads of the class
  // (seeds 101 ..), on the identification's model.
  std::vector<SimulationResult> others;
  for (int k = 0; k < statistics; ++k)
    others.push_back(Simulate(ParseConfig(MakeDocument(c, false, 0.001, "", 101 + k))));
  double statistics_estimate = 0, statistics_bound = 0, statistics_rpe = 0,
         statistics_estimate_rpe = 0;
  std::vector<double> loads;
  for (const auto& a : AxleLayoutOf(model.vehicles[0], model.bridge).axles) loads.push_back(a.load);
  double st = 0, rpe = 0, de = 0, corr = 0, rms = 0, secs = 0, bound = 0, joint_bound = 0,
         joint_estimate = 0;
  int n = 0, nb = 0, chosen[3] = {0, 0, 0};
  for (int seed = 1; seed <= seeds; ++seed) {
    const MeasuredRecord rec = MakeSyntheticRecord(run, Channels(model), 1000, noise, seed);
    {
      MeasuredRecord stated = rec;  // the noise level the record was made with, stated
      const MeasuredRecord clean = MakeSyntheticRecord(run, Channels(model), 1000, 0.0, seed);
      stated.noise = RecordNoiseLevels(clean, noise);
      for (const DynamicBound& b : DynamicLoadBound(model, stated, spec, run))
        bound += b.relative_error, ++nb;
      for (const DynamicBound& b :
           DynamicLoadBound(model, stated, spec, run, BoundPrior::kJointAxles))
        joint_bound += b.relative_error, joint_estimate += b.estimate_error;
      if (statistics > 0)
        for (const DynamicBound& b :
             DynamicLoadBound(model, stated, spec, run, BoundPrior::kJointAxles, &others)) {
          statistics_estimate += b.estimate_error, statistics_bound += b.relative_error;
          statistics_rpe += b.relative_rpe, statistics_estimate_rpe += b.estimate_rpe;
        }
    }
    const auto t0 = std::chrono::steady_clock::now();
    double known_s = 0;
    const IdentificationResult id =
        known ? KnownVehicle(c, rec, Channels(model), 0.25, known_iterations, &known_s)
              : IdentifyForces(model, rec, spec);
    ++chosen[id.prior == ForcePrior::kSpectral ? 1 : id.prior == ForcePrior::kVehicle ? 2 : 0];
    if (!id.dynamic_error_expected.empty()) {
      double expected = 0;
      for (double v : id.dynamic_error_expected) expected += v / id.dynamic_error_expected.size();
      std::printf(
          "  known-vehicle prior: expected dynamic error %.3f (the posterior's, mean over axles)\n",
          expected);
    }
    if (id.known_vehicle_class_evidence.size() > 1) {
      std::string list;
      for (const auto& [k, e] : id.known_vehicle_class_evidence)
        list += " " + k + " " + std::to_string(e);
      std::printf("  road class chosen %s; log evidence%s\n", id.known_vehicle_class.c_str(),
                  list.c_str());
    }
    if (id.prior == ForcePrior::kVehicle) {
      std::string scales;
      for (double s : id.vehicle_axle_scales)
        scales += (scales.empty() ? "" : " ") + std::to_string(s).substr(0, 5);
      std::printf(
          "  vehicle prior: body %.2f Hz, hop %.2f Hz, damping %.3f, mass ratio %.3f, coherence "
          "%.2f, pitch x%.2f, "
          "axle scales %s, DLC %.4f, noise x%.3f, %d evaluations, log evidence %.2f\n",
          id.vehicle_spectrum.body_hz, id.vehicle_spectrum.hop_hz, id.vehicle_spectrum.damping,
          id.vehicle_spectrum.mass_ratio, id.road_coherence, id.vehicle_pitch_ratio, scales.c_str(),
          id.dynamic_load_coefficient, id.noise_scale, id.evidence_evaluations,
          id.evidence_vehicle);
    }
    secs += (known ? known_s
                   : std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()) /
            seeds;
    for (const AxleScore& s : ScoreIdentification(run, id, loads)) {
      st += std::abs(s.static_error);
      rpe += s.rpe;
      de += s.dynamic_error;
      corr += s.dynamic_correlation;
      rms += s.dynamic_rms;
      ++n;
    }
  }
  std::printf(
      "%-11s %-14s %-4s %-6.0f %-9zu %-8.2f %-8.2f %-8.3f %-7.3f %-7.3f %-7.3f %-10.2f %-6.2f %d "
      "%d %d %.3f\n",
      c.bridge.c_str(), c.vehicle.c_str(), c.road.c_str(), c.speed, Channels(model).size(),
      100 * st / n, 100 * rpe / n, de / n, bound / nb, joint_bound / nb, corr / n, rms / n / 1e3,
      secs, chosen[0], chosen[1], chosen[2], joint_estimate / nb);
  if (statistics > 0)
    std::printf(
        "  statistics_estimate %.3f statistics_bound %.3f statistics_rpe%% %.2f "
        "statistics_estimate_rpe%% %.2f\n",
        statistics_estimate / nb, statistics_bound / nb, 100 * statistics_rpe / nb,
        100 * statistics_estimate_rpe / nb);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  BenchOptions o;
  if (!ParseArgs(argc, argv, &o)) return 2;
  const bool quick = o.quick, deck = o.deck;
  const std::string& only = o.only;
  const int seeds = o.seeds;
  const double noise = o.noise;
  std::vector<Case> cases;
  std::vector<std::string> bridges = {"beam"};
  if (deck) bridges.push_back("ma_tau_wai");
  for (const auto& b : bridges)
    for (const char* v : {"control_truck", "rigid_3axle"})
      for (const char* road : {"A", "B", "C"})
        for (double speed : {10.0, 15.0, 20.0, 25.0})
          if (only.empty() ? !quick || (std::string(road) == "B" && speed == 15.0)
                           : only == std::string(v) + "/" + road + "/" +
                                         std::to_string(static_cast<int>(speed)))
            cases.push_back({b, v, road, speed});
  if (cases.empty()) {
    std::fprintf(stderr,
                 "bench_dynamic_loads: --case %s: no such case (VEHICLE/ROAD/SPEED: control_truck "
                 "or rigid_3axle, "
                 "A, B or C, 10, 15, 20 or 25)\n",
                 only.c_str());
    return 2;
  }
  std::printf(
      "bench_dynamic_loads: noise %.3g, %d seed(s); per case the means over axles and seeds\n",
      noise, seeds);
  std::printf("%-11s %-14s %-4s %-6s %-9s %-8s %-8s %-8s %-7s %-7s %-7s %-10s %-6s %s %s\n",
              "bridge", "vehicle", "road", "speed", "channels", "static%", "RPE%", "dyn_err",
              "bound", "joint", "corr", "dyn_rms_kN", "id_s",
              "priors chosen (smooth spectral vehicle)", "joint_estimate");
  for (const Case& c : cases) RunCase(c, o);
  return 0;
}
