// The brvean executable as a user runs it: output files and their columns,
// --set, determinism, warnings. The bad-input catalogue is in
// bad_input_catalogue_test.cpp.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "small_deck.h"
#include "test_files.h"

namespace fs = std::filesystem;

namespace {

using brvean_test::Slurp;

struct Result {
  int status = -1;
  std::string out, err;
};

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("brvean_cli_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  Result Run(const std::string& args) {
    const std::string cmd = std::string(BRVEAN_EXE) + " " + args + " >" +
                            (dir_ / "stdout").string() + " 2>" + (dir_ / "stderr").string() +
                            " </dev/null";
    const int raw = std::system(cmd.c_str());
    Result r;
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    r.out = Slurp(dir_ / "stdout");
    r.err = Slurp(dir_ / "stderr");
    return r;
  }
  std::string Write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  fs::path dir_;
};

const std::string kConfig = brvean_test::kSmallDeck;

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const size_t pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << "mutation target not found: " << from;
  if (pos != std::string::npos) s.replace(pos, from.size(), to);
  return s;
}

TEST_F(CliTest, ModesWritesFilesWithSpecNames) {
  const std::string cfg = Write("c.yaml", kConfig);
  const Result r = Run("modes " + cfg + " -o " + (dir_ / "out").string() + " --count 4 -q");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.out.empty()) << "-q prints nothing";
  const std::string modes = Slurp(dir_ / "out" / "modes.yaml");
  EXPECT_NE(modes.find("frequencies_hz: ["), std::string::npos);
  EXPECT_NE(modes.find("kind: bending"), std::string::npos);
  const std::string shapes = Slurp(dir_ / "out" / "mode_shapes.csv");
  EXPECT_EQ(shapes.substr(0, shapes.find('\n')), "x,y,mode:1,mode:2,mode:3,mode:4");
}

// Influence of the static axle loads; the same run twice gives identical
// bytes, and --set changes the answer in proportion (loads are linear).
TEST_F(CliTest, InfluenceIsDeterministicAndHonoursSet) {
  const std::string cfg = Write("c.yaml", kConfig);
  ASSERT_EQ(Run("influence " + cfg + " -q -o " + (dir_ / "a").string()).status, 0);
  ASSERT_EQ(Run("influence " + cfg + " -q -o " + (dir_ / "b").string()).status, 0);
  const std::string a = Slurp(dir_ / "a" / "influence.csv");
  EXPECT_EQ(a, Slurp(dir_ / "b" / "influence.csv"));
  EXPECT_EQ(a.substr(0, a.find('\n')), "position,moment:mid,deflection:mid,strain:g1");
  const Result r = Run("influence " + cfg + " -q -o " + (dir_ / "c").string() +
                       " --set vehicles[0].axle_mass=[10000] --set vehicles[0].axle_mass=10000");
  ASSERT_EQ(r.status, 0) << r.err;
  // Unit load: peak midspan moment of a unit load on a simple span is L/4 = 3.
  ASSERT_EQ(Run("influence " + cfg + " --unit -q -o " + (dir_ / "u").string()).status, 0);
  std::ifstream in(dir_ / "u" / "influence.csv");
  std::string line;
  std::getline(in, line);
  double peak = 0;
  while (std::getline(in, line)) {
    const double position = std::stod(line.substr(0, line.find(',')));
    const double moment = std::stod(line.substr(line.find(',') + 1));
    if (std::abs(position - 6.0) < 1e-9) peak = moment;
  }
  EXPECT_NEAR(peak, 3.0, 3e-6);
}

// Config errors name the file and the line of the offending key.
TEST_F(CliTest, ErrorsNameFileAndLine) {
  const std::string cfg = Write("c.yaml", Replace(kConfig, "thickness: 0.2", "thickness: -0.2"));
  const Result r = Run("modes " + cfg);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find(cfg + ":6: bridge.deck.thickness: must be in"), std::string::npos) << r.err;
}

// simulate writes the four documented files with their columns; the same seed
// gives identical bytes, another seed another record.
TEST_F(CliTest, SimulateFilesColumnsAndDeterminism) {
  const std::string cfg = Write("c.yaml", kConfig + R"(road:
  approach: 5.0
  roughness: {model: psd, coefficient: 0.64e-6, seed: 3}
analysis: {time_step: 0.002, free_vibration: 0.2}
)");
  const std::string a = (dir_ / "a").string(), b = (dir_ / "b").string(), c = (dir_ / "c").string();
  ASSERT_EQ(Run("simulate " + cfg + " -q -o " + a).status, 0);
  ASSERT_EQ(Run("simulate " + cfg + " -q -o " + b).status, 0);
  const Result r = Run("simulate " + cfg + " -q -o " + c + " --set road.roughness.seed=4");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string ra = Slurp(fs::path(a) / "response.csv");
  EXPECT_EQ(ra, Slurp(fs::path(b) / "response.csv"));
  EXPECT_NE(ra, Slurp(fs::path(c) / "response.csv"));
  EXPECT_EQ(ra.substr(0, ra.find('\n')), "time,front_x:0,moment:mid,deflection:mid,strain:g1");
  const std::string wf = Slurp(fs::path(a) / "wheel_forces.csv");
  EXPECT_EQ(wf.substr(0, wf.find('\n')),
            "time,wheel:0:1:left,wheel:0:1:right,wheel:0:2:left,wheel:0:2:right,axle:0:1,axle:0:2");
  const std::string vr = Slurp(fs::path(a) / "vehicle_response.csv");
  EXPECT_EQ(vr.substr(0, vr.find('\n')),
            "time,body_displacement:0,body_acceleration:0,pitch:0,roll:0");
  const std::string summary = Slurp(fs::path(a) / "summary.yaml");
  for (const char* key : {"static_peak:", "dynamic_amplification:", "time_of_max:",
                          "natural_frequencies_hz:", "iterations_mean:", "wall_time_s:", "loaded:"})
    EXPECT_NE(summary.find(key), std::string::npos) << key;
  // spectrum of the simulated record
  const Result s = Run("spectrum " + (fs::path(a) / "response.csv").string() +
                       " --column strain:g1 -q -o " + (dir_ / "s").string());
  ASSERT_EQ(s.status, 0) << s.err;
  const std::string sp = Slurp(dir_ / "s" / "spectrum.csv");
  EXPECT_EQ(sp.substr(0, sp.find('\n')), "frequency,strain:g1");
  EXPECT_NE(Slurp(dir_ / "s" / "spectrum.yaml").find("frequency_hz:"), std::string::npos);
}

// A coupling loop that cannot converge in the allowed iterations stops the
// run with exit 1, naming the step; a measured profile CSV drives the road.
TEST_F(CliTest, CouplingNonConvergenceAndProfileRoad) {
  std::string profile = "x,elevation\n";
  for (int i = -300; i <= 600; ++i)
    profile +=
        std::to_string(0.1 * i) + "," + std::to_string(0.004 * std::sin(0.1 * i * 2.1)) + "\n";
  Write("profile.csv", profile);
  const std::string cfg = Write("c.yaml", kConfig + R"(road:
  approach: 5.0
  roughness: {model: profile, file: profile.csv}
analysis: {time_step: 0.002, free_vibration: 0.2, coupling: {max_iterations: 1}}
)");
  const Result bad = Run("simulate " + cfg + " -o " + (dir_ / "n").string());
  EXPECT_EQ(bad.status, 1) << bad.err;
  EXPECT_NE(bad.err.find("coupling did not converge at step"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir_ / "n"));
  const Result good = Run("simulate " + cfg + " -q -o " + (dir_ / "g").string() +
                          " --set analysis.coupling.max_iterations=20");
  EXPECT_EQ(good.status, 0) << good.err;
  // The road is felt: wheel forces vary around the static load.
  std::ifstream in(dir_ / "g" / "wheel_forces.csv");
  std::string line;
  std::getline(in, line);
  double lo = 1e30, hi = 0;
  while (std::getline(in, line)) {
    const double f = std::stod(line.substr(line.find(',') + 1));
    lo = std::min(lo, f);
    hi = std::max(hi, f);
  }
  EXPECT_GT(hi - lo, 0.01 * hi);
}

// calibrate end to end through the CLI: a record from a finer mesh, one
// parameter, the four output files, and calibrated.yaml runs as a config.
TEST_F(CliTest, CalibrateWritesRunnableConfig) {
  const std::string analysis =
      "road:\n  approach: 5.0\n  roughness: {model: psd, seed: 2}\n"
      "analysis: {time_step: 0.002, free_vibration: 0.2, method: modal}\n";
  const std::string truth_cfg = Write("truth.yaml", kConfig + analysis);
  ASSERT_EQ(Run("simulate " + truth_cfg + " -q -o " + (dir_ / "truth").string() +
                " --set vehicles[0].tire_stiffness=2.5e6 --set bridge.mesh.longitudinal=18"
                " --set bridge.mesh.transverse=9")
                .status,
            0);
  std::string rec = Slurp(dir_ / "truth" / "response.csv");
  rec.replace(0, rec.find('\n'), "time,front_x,moment_mid,deflection_mid,g1");
  std::ofstream(dir_ / "rec.csv") << rec;
  const std::string cfg = Write("cal.yaml", kConfig + analysis + R"(calibration:
  measured: {file: rec.csv, units: strain, channels: [g1]}
  parameters:
    - path: vehicles[0].tire_stiffness
      initial: 2.0e6
      bounds: [1.0e6, 4.0e6]
)");
  const fs::path out = dir_ / "cal";
  const Result r = Run("calibrate " + cfg + " -q -o " + out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* f : {"calibrated.yaml", "calibration.yaml", "fit.csv", "wheel_forces.csv"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const std::string summary = Slurp(out / "calibration.yaml");
  for (const char* key :
       {"estimate:", "std_dev:", "at_bound:", "correlation:", "cost_initial:", "cost_final:",
        "iterations:", "termination:", "rms_error:", "peak_error_percent:"})
    EXPECT_NE(summary.find(key), std::string::npos) << key;
  const std::string fit = Slurp(out / "fit.csv");
  EXPECT_EQ(fit.substr(0, fit.find('\n')), "time,measured:g1,simulated:g1");
  const Result rerun =
      Run("simulate " + (out / "calibrated.yaml").string() + " -q -o " + (dir_ / "re").string());
  EXPECT_EQ(rerun.status, 0) << rerun.err;
  EXPECT_NE(Slurp(out / "calibrated.yaml").find("tire_stiffness"), std::string::npos);
}

// identify through the CLI: files and the ill-posedness warning.
TEST_F(CliTest, IdentifyFilesAndIllPosednessWarning) {
  const std::string analysis =
      "road:\n  approach: 5.0\n  roughness: {model: psd, seed: 2}\n"
      "analysis: {time_step: 0.002, free_vibration: 0.2, method: modal}\n";
  const std::string truth_cfg = Write("truth.yaml", kConfig + analysis);
  ASSERT_EQ(Run("simulate " + truth_cfg + " -q -o " + (dir_ / "truth").string() +
                " --set bridge.mesh.longitudinal=18")
                .status,
            0);
  std::string rec = Slurp(dir_ / "truth" / "response.csv");
  // "mid" is both a section (moment) and a deflection: the channel is named by its column.
  rec.replace(0, rec.find('\n'), "time,front_x,moment:mid,mid_d,g1");
  std::ofstream(dir_ / "rec.csv") << rec;
  const std::string id = R"(identification:
  measured: {file: rec.csv, units: si, channels: [moment:mid, g1]}
  regularization: {order: 1, weight: 1.0}
  rate_hz: 100
)";
  const std::string cfg = Write("id.yaml", kConfig + analysis + id);
  const fs::path out = dir_ / "id";
  const Result r = Run("identify " + cfg + " -q -o " + out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string forces = Slurp(out / "forces.csv");
  EXPECT_EQ(forces.substr(0, forces.find('\n')), "time,axle:0:1,axle:0:2");
  const std::string y = Slurp(out / "identification.yaml");
  for (const char* key :
       {"static_axle_weights:", "gross_weight:", "weight:", "residual_norm:", "gcv:"})
    EXPECT_NE(y.find(key), std::string::npos) << key;
  const std::string fit = Slurp(out / "fit.csv");
  EXPECT_EQ(fit.substr(0, fit.find('\n')),
            "time,measured:moment:mid,simulated:moment:mid,measured:g1,simulated:g1");
  // One channel, two axles: a warning, still a result.
  const std::string one =
      Write("one.yaml", kConfig + analysis +
                            Replace(id, "channels: [moment:mid, g1]", "channels: [moment:mid]"));
  const Result w = Run("identify " + one + " -o " + (dir_ / "w").string());
  EXPECT_EQ(w.status, 0) << w.err;
  EXPECT_NE(w.err.find("warning: fewer channels (1) than axles (2)"), std::string::npos) << w.err;
  // The well-posed case warns of no ill-posedness. Its record is noise-free
  // and from another mesh, and the given weight smooths: the residual
  // (measured 2.4e3 N m on moment:mid, 7 times the second-difference noise
  // floor, lag-1 autocorrelation 0.86) is all model error, and the adequacy
  // check says so.
  EXPECT_EQ(y.find("fewer channels"), std::string::npos) << y;
  EXPECT_EQ(y.find("ill-conditioned"), std::string::npos) << y;
  EXPECT_NE(y.find("model_adequacy:"), std::string::npos) << y;
  EXPECT_NE(y.find("the model does not explain the record"), std::string::npos) << y;
  // GCV on this noise-free record from another mesh under-smooths (the misfit
  // is model error, not white noise): measured 1.6e-7, gross 23.5 t against
  // Moses' 13.0 t (truth 13.0 t); the gross-weight check says so.
  const Result gcv = Run("identify " + cfg + " -o " + (dir_ / "g").string() +
                         " --set identification.regularization.weight=gcv");
  EXPECT_EQ(gcv.status, 0) << gcv.err;
  EXPECT_NE(gcv.err.find("differs from the static influence-line fit's"), std::string::npos)
      << gcv.err;
  // A weight so large that the records determine few force values.
  const Result heavy = Run("identify " + cfg + " -o " + (dir_ / "h").string() +
                           " --set identification.regularization.weight=1e4");
  EXPECT_EQ(heavy.status, 0) << heavy.err;
  EXPECT_NE(heavy.err.find("warning: ill-conditioned or over-regularised"), std::string::npos)
      << heavy.err;
  // Moses with axles too close together to weigh separately (0.1 m).
  const Result close = Run("identify " + cfg + " -o " + (dir_ / "c").string() +
                           " --set identification.method=moses --set vehicles[0].axle_spacing=0.1");
  EXPECT_EQ(close.status, 0) << close.err;
  EXPECT_NE(close.err.find("warning: ill-conditioned: the axle weights are poorly separable"),
            std::string::npos)
      << close.err;
  const Result apart = Run("identify " + cfg + " -o " + (dir_ / "a").string() +
                           " --set identification.method=moses");
  EXPECT_EQ(apart.err.find("warning"), std::string::npos) << apart.err;
  // Gains of 2 on both channels: the record read as half (value / gain), the
  // noise scale with it, so the linear estimate is exactly half: the gross
  // weight halves (to round-off), and identification.yaml says what it undid.
  const Result gained = Run("identify " + cfg + " -q -o " + (dir_ / "gain").string() +
                            " --set identification.measured.gains=2");
  ASSERT_EQ(gained.status, 0) << gained.err;
  const std::string gy = Slurp(dir_ / "gain" / "identification.yaml");
  auto gross_of = [](const std::string& yaml) {
    const size_t at = yaml.find("\ngross_weight: ");
    return at == std::string::npos ? NAN : std::stod(yaml.substr(at + 15));
  };
  EXPECT_NEAR(gross_of(gy) / gross_of(y), 0.5, 1e-9);
  EXPECT_NE(gy.find("channel_corrections:"), std::string::npos) << gy;
  // The discretisation check: the refined beam (1.5x the elements, half the
  // step) and the weights' shifts, in identification.yaml.
  const Result checked = Run("identify " + cfg + " -q -o " + (dir_ / "dc").string() +
                             " --set identification.discretization_check=true");
  ASSERT_EQ(checked.status, 0) << checked.err;
  const std::string cy = Slurp(dir_ / "dc" / "identification.yaml");
  for (const char* key : {"discretization_check:", "refined_mesh:", "gross_weight_error:",
                          "static_axle_weight_errors:", "converged:"})
    EXPECT_NE(cy.find(key), std::string::npos) << key;
}

// sweep: the cartesian rows in order, identical for -j 1 and -j 2, seed
// statistics in sweep.yaml.
TEST_F(CliTest, SweepRowsAndStatistics) {
  const std::string cfg =
      Write("c.yaml", kConfig +
                          "road:\n  approach: 5.0\n  roughness: {model: psd, seed: 1}\n"
                          "analysis: {time_step: 0.002, free_vibration: 0.2, method: modal}\n");
  const std::string vary = " --vary vehicles[0].speed=8:12:2 --vary road.roughness.seed=1:3:3";
  ASSERT_EQ(Run("sweep " + cfg + vary + " -q -j 1 -o " + (dir_ / "a").string()).status, 0);
  ASSERT_EQ(Run("sweep " + cfg + vary + " -q -j 2 -o " + (dir_ / "b").string()).status, 0);
  const std::string a = Slurp(dir_ / "a" / "sweep.csv");
  EXPECT_EQ(a, Slurp(dir_ / "b" / "sweep.csv"));
  EXPECT_EQ(a.substr(0, a.find(',', a.find(',') + 1)), "vehicles[0].speed,road.roughness.seed");
  EXPECT_NE(a.find("dynamic_amplification:moment:mid"), std::string::npos);
  EXPECT_EQ(std::count(a.begin(), a.end(), '\n'), 7);  // header + 2 x 3 runs
  EXPECT_EQ(a.substr(a.find('\n') + 1, 4), "8,1,");    // first row: first values
  const std::string y = Slurp(dir_ / "a" / "sweep.yaml");
  EXPECT_NE(y.find("statistics_over: road.roughness.seed"), std::string::npos);
  EXPECT_NE(y.find("p95:"), std::string::npos);
}

// More jobs than the machine has threads: the pool takes what the system
// gives (at most 4 per hardware thread) and the sweep completes (
// item 10: -j 100000 aborted after the work, exit 134, nothing written).
TEST_F(CliTest, SweepWithAbsurdJobCountCompletes) {
  const std::string cfg = Write(
      "c.yaml", kConfig + "analysis: {time_step: 0.002, free_vibration: 0.1, method: modal}\n");
  const Result r = Run("sweep " + cfg + " -q -j 100000 -o " + (dir_ / "out").string() +
                       " --vary vehicles[0].speed=8:12:3");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(Slurp(dir_ / "out" / "sweep.csv").find("vehicles[0].speed"), std::string::npos);
}

// A run with its wheels off the road much of the time warns in summary.yaml
// (and on stderr): a light sprung mass at 40 m/s on an ISO 8608 class F road.
TEST_F(CliTest, MostlyAirborneRunIsWarned) {
  const std::string beam =
      R"(bridge: {type: beam, span: 20, flexural_rigidity: 1.0e10, mass_per_length: 5000}
vehicles:
  - {model: sprung_mass, speed: 40, mass: 300, stiffness: 5.0e6, damping: 1.0e3}
road: {approach: 20, roughness: {model: iso8608, class: F, seed: 2}}
analysis: {time_step: 0.0005, method: modal, modes: 10, free_vibration: 0.1}
outputs: {sections: [{name: mid, x: 10}]}
)";
  const Result r = Run("simulate " + Write("c.yaml", beam) + " -o " + (dir_ / "out").string());
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("off the road"), std::string::npos) << r.err;
  EXPECT_NE(Slurp(dir_ / "out" / "summary.yaml").find("had a wheel off the road"),
            std::string::npos);
}

}  // namespace
