// Coupled time integration against closed forms and the seed paper.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <thread>
#include <chrono>

#include <Eigen/SparseCholesky>

#include "brvean/interaction_solver.h"
#include "brvean/road_profile.h"
#include "brvean/spectrum.h"
#include "config/config_loader.h"
#include "small_deck.h"

namespace brvean {
namespace {

Config ShippedConfig(const std::string& name, const std::vector<std::string>& set = {}) {
  return LoadConfig(std::string(BRVEAN_SOURCE_DIR) + "/configs/" + name, set);
}

int Column(const SimulationResult& r, const std::string& name) {
  for (size_t c = 0; c < r.output_columns.size(); ++c)
    if (r.output_columns[c] == name) return static_cast<int>(c);
  ADD_FAILURE() << "no column " << name;
  return 0;
}

// Moving constant force P at speed c over a simply supported undamped beam,
// 0 <= t <= L/c (Fryba 1972), summed mode by mode:
// q_j'' + w_j^2 q_j = (2P / mu L) sin(j w t), w = pi c / L, w_j = j^2 (pi/L)^2 sqrt(EI/mu):
// q_j = (2P/mu L) [sin(j w t) - (j w / w_j) sin(w_j t)] / (w_j^2 - j^2 w^2), and at
// resonance (w_j = j w) q_j = (2P/mu L) [sin(w_j t) - w_j t cos(w_j t)] / (2 w_j^2).
// w(x,t) = sum q_j sin(j pi x/L), M(x,t) = EI sum (j pi/L)^2 q_j sin(j pi x/L).
struct FrybaBeam {
  double length = 20, ei = 1.297e9, mu = 5000, p = 1.0e5;  // f1 = 2.0 Hz
  double omega_j(int j) const { return std::pow(j * M_PI / length, 2) * std::sqrt(ei / mu); }
  void at(double c, double t, double x, double* w, double* m) const {
    const double omega = M_PI * c / length;
    *w = *m = 0;
    for (int j = 1; j <= 2000; ++j) {
      const double wj = omega_j(j), f = j * omega, a = 2 * p / (mu * length);
      const double q = std::abs(wj - f) < 1e-9 * wj
                           ? a * (std::sin(wj * t) - wj * t * std::cos(wj * t)) / (2 * wj * wj)
                           : a * (std::sin(f * t) - f / wj * std::sin(wj * t)) / (wj * wj - f * f);
      const double s = std::sin(j * M_PI * x / length);
      *w += q * s;
      *m += ei * std::pow(j * M_PI / length, 2) * q * s;
    }
  }
};

Config FrybaConfig(const FrybaBeam& b, double speed, SolverMethod method) {
  Config c;
  c.bridge.type = BridgeType::kBeam;
  c.bridge.span = b.length;
  c.bridge.flexural_rigidity = b.ei;
  c.bridge.mass_per_length = b.mu;
  c.bridge.mesh_longitudinal = 40;
  c.bridge.damping.ratio = 0.0;
  VehicleConfig v;
  v.model = "moving_force";
  v.speed = speed;
  v.parameters = MovingForceParameters{{0.0}, {b.p}};
  c.vehicles = {v};
  c.road.approach = 0.0;
  c.analysis.time_step = 0.0005;
  c.analysis.method = method;
  c.analysis.modes = 30;
  c.analysis.free_vibration = 0.0;
  c.outputs.sections = {{"mid", b.length / 2}};
  c.outputs.deflections = {{"mid", b.length / 2, 0.0}};
  return c;
}

// Speed parameters alpha = c / (2 f1 L) = 0.1, 0.5, 1.0; full and modal;
// histories within 1% of their peak while the force is on the span.
TEST(Dynamics, MovingForceOnBeamMatchesFryba) {
  const FrybaBeam b;
  const double f1 = b.omega_j(1) / (2 * M_PI);
  for (const double alpha : {0.1, 0.5, 1.0}) {
    const double speed = alpha * 2 * f1 * b.length;
    for (const SolverMethod method : {SolverMethod::kFull, SolverMethod::kModal}) {
      const SimulationResult r = Simulate(FrybaConfig(b, speed, method));
      const int cm = Column(r, "moment:mid"), cw = Column(r, "deflection:mid");
      double peak_w = 0, peak_m = 0, err_w = 0, err_m = 0;
      for (size_t k = 0; k < r.time.size(); ++k) {
        const double t = r.time[k];
        if (t > b.length / speed) break;
        double w, m;
        b.at(speed, t, b.length / 2, &w, &m);
        peak_w = std::max(peak_w, std::abs(w));
        peak_m = std::max(peak_m, std::abs(m));
        err_w = std::max(err_w, std::abs(r.outputs(k, cw) - w));
        err_m = std::max(err_m, std::abs(r.outputs(k, cm) - m));
      }
      const char* name = method == SolverMethod::kFull ? "full" : "modal";
      std::printf("Fryba alpha %.1f %-5s: deflection error %.3f%%, moment error %.3f%% of peak\n",
                  alpha, name, 100 * err_w / peak_w, 100 * err_m / peak_m);
      EXPECT_LT(err_w, 0.01 * peak_w) << "alpha " << alpha << " " << name;
      EXPECT_LT(err_m, 0.01 * peak_m) << "alpha " << alpha << " " << name;
    }
  }
}

// Round-off of the full-FE step over 10^5 steps: the run against
// the same Newmark written here in long double (Eigen's LDL^T, total form
// K_eff d_new = F + M (a0 d + a2 v + a) + C (2/dt d + v), C = alpha M +
// beta K with beta != 0), a moving force on the Fryba beam and 50 s of
// lightly damped (0.1%) free vibration. The reference's rounding is 2^-11 of
// the run's, so the difference is the run's own error. The step solves for
// the increment (bridge_dynamics.cpp): measured 1.2e-12 of the peak
// deflection, 2.1e-12 moment, 8.8e-11 acceleration. Tried and measured here:
// the total form in double (the previous step) 1.05e-9 / 1.4e-9 / 1.1e-9,
// growing with the step count (its r ~ a0 M d, 10^4 x the wheel forces,
// rounds into a force error every step); r carried from step to step with
// K applied once (M d from K_eff d = r + F, M v by the velocity update)
// 1.9e-12 deflection but 1.3e-3 acceleration (the carried M v alternates in
// sign, which the acceleration update, root -1, accumulates). Bounds 1e-10
// (deflection, moment) and 1e-9 (acceleration) fail on either.
TEST(Dynamics, FullStepWithoutDrift) {
  const FrybaBeam b;
  Config c = FrybaConfig(b, 40.0, SolverMethod::kFull);
  c.bridge.mesh_longitudinal = 20;
  c.bridge.damping.ratio = 0.001;
  c.analysis.time_step = 0.0005;
  c.analysis.free_vibration = 49.5;  // 0.5 s on the span + 49.5 s: 10^5 steps
  c.outputs.accelerations = {{"mid", b.length / 2, 0.0}};
  const SimulationResult r = Simulate(c);
  const int steps = static_cast<int>(r.time.size()) - 1;
  ASSERT_GE(steps, 100000);
  const auto prepared = PrepareBridge(c);
  const BridgeModel& model = *prepared->model;
  const double alpha = prepared->damping.alpha, beta = prepared->damping.beta;
  ASSERT_GT(beta, 0.0);
  const SparseMatrix& m = model.mass();
  const SparseMatrix& k = model.stiffness();
  const double dt = c.analysis.time_step;
  // Average acceleration: a_{n+1} = 4/dt^2 (d_{n+1} - d_n) - 4/dt v_n - a_n,
  // v_{n+1} = v_n + dt/2 (a_n + a_{n+1}).
  using Real = long double;  // the reference's rounding 2^11 times finer than the run's
  using SpX = Eigen::SparseMatrix<Real>;
  using VecX = Eigen::Matrix<Real, Eigen::Dynamic, 1>;
  const Real a0 = 4 / (Real(dt) * dt), a2 = 4 / Real(dt);
  const SpX mx = m.cast<Real>(), kx = k.cast<Real>();
  const SpX c_mat = Real(alpha) * mx + Real(beta) * kx;
  const SpX k_eff = kx + a0 * mx + (2 / Real(dt)) * c_mat;
  Eigen::SimplicialLDLT<SpX> ldlt(k_eff);
  ASSERT_EQ(ldlt.info(), Eigen::Success);
  const int n = model.dof_count();
  VecX d = VecX::Zero(n), v = VecX::Zero(n), a = VecX::Zero(n);
  int cw = -1, cm = -1, ca = -1;
  for (size_t o = 0; o < prepared->outputs.size(); ++o) {
    if (r.output_columns[o] == "deflection:mid") cw = static_cast<int>(o);
    if (r.output_columns[o] == "moment:mid") cm = static_cast<int>(o);
    if (r.output_columns[o] == "acceleration:mid") ca = static_cast<int>(o);
  }
  ASSERT_GE(cw, 0);
  ASSERT_GE(cm, 0);
  ASSERT_GE(ca, 0);
  auto dense = [n](const SparseRow& row) {
    VecX x = VecX::Zero(n);
    for (size_t i = 0; i < row.index.size(); ++i) x(row.index[i]) += row.value[i];
    return x;
  };
  const VecX row_w = dense(prepared->outputs[cw].functional.row);
  const VecX row_m = dense(prepared->outputs[cm].functional.row);
  const VecX row_a = dense(prepared->outputs[ca].functional.row_acceleration);
  double peak_w = 0, peak_m = 0, peak_a = 0, err_w = 0, err_m = 0, err_a = 0, err_w_end = 0;
  for (int s = 1; s <= steps; ++s) {
    VecX f = VecX::Zero(n);
    const double x = 40.0 * r.time[s];
    if (x <= b.length) {
      const LoadSite site = model.vertical_load(x, 0.0);
      if (site.on_bridge)
        for (size_t i = 0; i < site.load.index.size(); ++i) f(site.load.index[i]) += Real(b.p) * site.load.value[i];
    }
    const VecX rhs = f + mx * (a0 * d + a2 * v + a) + c_mat * ((2 / Real(dt)) * d + v);
    const VecX d_new = ldlt.solve(rhs);
    const VecX a_new = a0 * (d_new - d) - a2 * v - a;
    v += Real(dt) / 2 * (a + a_new);
    a = a_new;
    d = d_new;
    const double w = static_cast<double>(row_w.dot(d));
    const double acc = static_cast<double>(row_a.dot(a));
    peak_w = std::max(peak_w, std::abs(w));
    err_w = std::max(err_w, std::abs(r.outputs(s, cw) - w));
    peak_a = std::max(peak_a, std::abs(acc));
    err_a = std::max(err_a, std::abs(r.outputs(s, ca) - acc));
    if (x > b.length) {  // the moment once the force has left (no element-load term)
      const double mo = static_cast<double>(row_m.dot(d));
      peak_m = std::max(peak_m, std::abs(mo));
      err_m = std::max(err_m, std::abs(r.outputs(s, cm) - mo));
    }
    if (s == steps) err_w_end = std::abs(r.outputs(s, cw) - w);
  }
  std::printf("full step over %d steps against long-double Newmark: deflection %.2e, moment %.2e, "
              "acceleration %.2e of peak (deflection at the last step %.2e)\n",
              steps, err_w / peak_w, err_m / peak_m, err_a / peak_a, err_w_end / peak_w);
  EXPECT_LT(err_w, 1e-10 * peak_w);
  EXPECT_LT(err_m, 1e-10 * peak_m);
  EXPECT_LT(err_a, 1e-9 * peak_a);
}

// Mode shapes carry a sign that round-off cannot flip: the largest vertical
// deflection positive, and of deflections equal in size to 1e-6 (a
// symmetric deck's torsion modes peak at mirrored points) the first in node
// order. Check: the Ma Tau Wai deck and the same deck with the girders'
// modulus 1e-11 larger (other round-off everywhere, the same modes to ~1e-10)
// give every one of 20 modes with the same sign: the modes' mass inner
// product is +1 within 1e-6 (-1 for a flipped mode; a rotated pair of close
// modes would show as well). With the previous rule (the single largest
// deflection) modes 6, 7, 13 and 19 flip under this perturbation (and modes
// 4 and 7 between two fill-reducing orderings of the factor).
// The modal outputs' quasi-static part adds only the columns of the W dofs
// the wheels load (AddNonzeroColumns) and must keep the dense product's bits:
// the calibration's finite differences amplify a last-bit change of the
// outputs to 2e-7 of its uncertainties (measured). Expectation: Eigen's own
// `y = b * q + a * x` with x dense (zeros outside the indices),
// compared with ==, for W sets below and above Eigen's 128-column blocking
// threshold and for 9, 3 and 17 rows (packet and scalar row paths).
TEST(Dynamics, SparseColumnsAsDenseProduct) {
  std::srand(3);
  for (int rows : {9, 3, 17})
    for (int cols : {40, 127, 128, 400, 1000}) {
      const Matrix a = Matrix::Random(rows, cols), b = Matrix::Random(rows, 30);
      const Vector q = Vector::Random(30);
      for (int trial = 0; trial < 20; ++trial) {
        std::vector<int> nz;
        Vector x = Vector::Zero(cols);
        const int count = 1 + trial % 12;  // up to 12: three wheels' shell nodes
        for (int t = 0; t < count; ++t) {
          // clustered, as a wheel's element dofs are, and sometimes spread
          const int i = trial % 2 ? (std::rand() % cols) : std::min(cols - 1, (trial * 7) % cols + t);
          if (x(i) != 0) continue;
          x(i) = 1e5 * (0.5 + std::rand() / double(RAND_MAX));
          nz.push_back(i);
        }
        std::sort(nz.begin(), nz.end());
        Vector dense(rows), sparse(rows);
        dense = b * q + a * x;  // the expression ModalDynamics::outputs had
        sparse.noalias() = b * q;
        AddNonzeroColumns(a, nz, x, sparse);
        for (int r = 0; r < rows; ++r)
          ASSERT_EQ(dense(r), sparse(r)) << rows << " x " << cols << ", trial " << trial << ", row " << r;
      }
    }
}

// Runs on one preparation keep the wheels' load-site tables for the next
// runs along the same paths (PreparedBridge::wheel_sites). Expectation: every
// run on the shared preparation, whether its table was kept, made anew or
// evicted and made again, equals (==) the run on its own fresh preparation;
// the same paths give the same table, other paths another.
TEST(Dynamics, KeptWheelSiteTablesGiveFreshRunsBits) {
  const Config base = ShippedConfig("table1_20m_slab.yaml", {"analysis.method=modal", "analysis.modes=10"});
  const auto prepared = PrepareBridge(base);
  std::vector<double> speeds;
  for (size_t i = 0; i < PreparedBridge::kSiteTables + 2; ++i) speeds.push_back(10.0 + 0.5 * i);
  speeds.push_back(speeds.front());  // evicted by then: made again
  speeds.push_back(speeds.back());   // kept
  for (size_t i = 0; i < speeds.size(); ++i) {
    Config c = base;
    c.vehicles[0].speed = speeds[i];
    c.road.roughness.seed = 3 + static_cast<int>(i);  // another road each run, as a sweep's seeds
    const SimulationResult shared = Simulate(c, prepared.get()), fresh = Simulate(c);
    ASSERT_EQ(shared.outputs.rows(), fresh.outputs.rows()) << "speed " << speeds[i];
    EXPECT_TRUE(shared.outputs == fresh.outputs) << "run " << i << ", speed " << speeds[i];
    EXPECT_TRUE(shared.wheel_forces == fresh.wheel_forces) << "run " << i << ", speed " << speeds[i];
  }
  int made = 0;
  const auto make = [&] {
    ++made;
    return std::shared_ptr<const crossing::WheelSiteTable>();
  };
  const auto fresh_prep = PrepareBridge(base);
  fresh_prep->wheel_sites({4, 1.0, 2.0}, make);
  fresh_prep->wheel_sites({4, 1.0, 2.0}, make);
  EXPECT_EQ(made, 1);
  fresh_prep->wheel_sites({4, 1.0, 2.0 + 1e-15}, make);
  EXPECT_EQ(made, 2);
}

TEST(Dynamics, ModeSignsDoNotDependOnRoundOff) {
  const Config a = ShippedConfig("ma_tau_wai.yaml");
  Config b = a;
  for (double& e : b.bridge.girders.youngs_modulus) e *= 1 + 1e-11;
  const auto ma = BuildBridgeModel(a.bridge, RequiredMeshLinesX(a.outputs));
  const auto mb = BuildBridgeModel(b.bridge, RequiredMeshLinesX(b.outputs));
  const NaturalModes pa = SolveNaturalModes(*ma, 20, false), pb = SolveNaturalModes(*mb, 20, false);
  for (int k = 0; k < 20; ++k) {
    const double inner = pa.shapes.col(k).dot(ma->mass() * pb.shapes.col(k));
    EXPECT_NEAR(inner, 1.0, 1e-6) << "mode " << k + 1;
  }
}

// The full and modal operators converge to each other as the mode count
// grows (both with Rayleigh damping; modal without and with the static
// correction of the truncated modes).
TEST(Dynamics, ModalConvergesToFullWithModeCount) {
  const Config base = ShippedConfig("ma_tau_wai.yaml", {"analysis.free_vibration=0.3"});
  const SimulationResult full = Simulate(base);
  const int cm = Column(full, "moment:mid");
  const double peak = full.outputs.col(cm).cwiseAbs().maxCoeff();
  double previous = 1e30;
  for (const int modes : {5, 20, 60}) {
    Config c = base;
    c.analysis.method = SolverMethod::kModal;
    c.analysis.modes = modes;
    c.analysis.static_correction = false;
    const double err = (Simulate(c).outputs.col(cm) - full.outputs.col(cm)).cwiseAbs().maxCoeff() / peak;
    std::printf("modal %d modes, no static correction: moment error %.3f%% of peak\n", modes, 100 * err);
    EXPECT_LT(err, previous) << modes << " modes";
    previous = err;
  }
  Config c = base;
  c.analysis.method = SolverMethod::kModal;
  c.analysis.modes = 30;
  const double corrected = (Simulate(c).outputs.col(cm) - full.outputs.col(cm)).cwiseAbs().maxCoeff() / peak;
  std::printf("modal 30 modes with static correction: moment error %.3f%% of peak\n", 100 * corrected);
  EXPECT_LT(corrected, 0.005);
}

// Seed paper Fig. 4: at 2 m/s on the Table 1 bridges (smooth deck) the
// dynamic midspan displacement and moment follow the static influence lines
// within 1% of the peak.
TEST(Dynamics, CrawlSpeedFollowsStaticInfluenceLines) {
  for (const std::string span : {"10", "20", "30"}) {
    for (const std::string kind : {"beam", "slab"}) {
      const SimulationResult r = Simulate(ShippedConfig("table1_" + span + "m_" + kind + ".yaml"));
      for (const std::string col : {"moment:mid", "deflection:mid"}) {
        const int c = Column(r, col);
        const double peak = r.static_outputs.col(c).cwiseAbs().maxCoeff();
        const double err = (r.outputs.col(c) - r.static_outputs.col(c)).cwiseAbs().maxCoeff();
        std::printf("crawl %s m %s %s: max |dynamic - static| %.3f%% of peak\n", span.c_str(),
                    kind.c_str(), col.c_str(), 100 * err / peak);
        EXPECT_LT(err, 0.01 * peak) << span << " m " << kind << " " << col;
      }
    }
  }
}

// Halving the time step changes the peak responses by less than 0.5% (Ma Tau
// Wai, rough road, hysteretic vehicle).
TEST(Dynamics, TimeStepConvergenceOnMaTauWai) {
  const SimulationResult a = Simulate(ShippedConfig("ma_tau_wai.yaml"));
  const SimulationResult b = Simulate(ShippedConfig("ma_tau_wai.yaml", {"analysis.time_step=0.0005"}));
  for (size_t c = 0; c < a.output_columns.size(); ++c) {
    const double pa = a.outputs.col(c).maxCoeff(), pb = b.outputs.col(c).maxCoeff();
    std::printf("time step 1 ms vs 0.5 ms, %s: peak ratio %.5f\n", a.output_columns[c].c_str(), pa / pb);
    EXPECT_NEAR(pa / pb, 1.0, 0.005) << a.output_columns[c];
  }
}

// Six Mile Creek (seed paper Table 2): measured peak midspan moments 305,
// 310, 315, 320, 330 kN m at 6, 12, 18, 24, 30 m/s; the model with the
// config's roughness (seed 1) within 10%; at crawl speed on a smooth deck
// within 3% of the static ~311 kN m.
TEST(Dynamics, SixMileCreekPeakMoments) {
  const double measured[5] = {305e3, 310e3, 315e3, 320e3, 330e3};
  for (int k = 0; k < 5; ++k) {
    const int speed = 6 * (k + 1);
    const SimulationResult r = Simulate(ShippedConfig(
        "six_mile_creek.yaml", {"vehicles[0].speed=" + std::to_string(speed), "analysis.method=modal"}));
    const double peak = r.outputs.col(Column(r, "moment:mid")).maxCoeff();
    std::printf("Six Mile Creek %2d m/s: peak midspan moment %.1f kN m (measured %.0f)\n", speed,
                peak / 1e3, measured[k] / 1e3);
    EXPECT_NEAR(peak / measured[k], 1.0, 0.10) << speed << " m/s: " << peak;
  }
  const SimulationResult crawl = Simulate(ShippedConfig(
      "six_mile_creek.yaml", {"vehicles[0].speed=2", "road.roughness.model=none", "analysis.method=modal"}));
  const double crawl_peak = crawl.outputs.col(Column(crawl, "moment:mid")).maxCoeff();
  std::printf("Six Mile Creek 2 m/s smooth: %.1f kN m\n", crawl_peak / 1e3);
  EXPECT_NEAR(crawl_peak / 311e3, 1.0, 0.03);
}

// Ma Tau Wai: the auto-spectrum of a simulated gauge record peaks at the
// loaded fundamental frequency, which the paper measured at 3.91 Hz and
// estimated by Rayleigh's method at 4.32 Hz (between the two, +-0.2 Hz);
// our Eq. (32) estimate lies in the same range.
TEST(Dynamics, MaTauWaiSpectrumShowsLoadedFundamental) {
  const SimulationResult r = Simulate(ShippedConfig("ma_tau_wai.yaml", {"analysis.method=modal"}));
  const Vector gauge = r.outputs.col(Column(r, "strain:ch4"));
  const Spectrum s = AutoSpectrum(gauge, 0.001, SpectrumOptions{});
  const auto peaks = SpectralPeaks(s, 1, 1.0);
  ASSERT_EQ(peaks.size(), 1u);
  std::printf("Ma Tau Wai ch4 spectral peak %.3f Hz; Rayleigh loaded %.3f Hz, unloaded %.3f Hz\n",
              peaks[0].frequency, r.rayleigh_loaded_hz, r.rayleigh_unloaded_hz);
  EXPECT_GT(peaks[0].frequency, 3.7);
  EXPECT_LT(peaks[0].frequency, 4.5);
  EXPECT_GT(r.rayleigh_loaded_hz, 3.9);
  EXPECT_LT(r.rayleigh_loaded_hz, 4.4);
  EXPECT_LT(r.rayleigh_loaded_hz, r.rayleigh_unloaded_hz);
}

// Two vehicles on a linear bridge with constant forces superpose exactly.
TEST(Dynamics, TwoVehiclesSuperpose) {
  const FrybaBeam b;
  Config both = FrybaConfig(b, 15.0, SolverMethod::kFull);
  both.analysis.free_vibration = 0.5;
  VehicleConfig second = both.vehicles[0];
  second.speed = 10.0;
  second.entry_time = 0.4;
  second.get<MovingForceParameters>()->axle_load = {3.0e4};
  both.vehicles.push_back(second);
  Config first_only = both, second_only = both;
  first_only.vehicles[1].get<MovingForceParameters>()->axle_load = {1e-9};
  second_only.vehicles[0].get<MovingForceParameters>()->axle_load = {1e-9};
  const SimulationResult r = Simulate(both), a = Simulate(first_only), c = Simulate(second_only);
  const double peak = r.outputs.cwiseAbs().maxCoeff();
  EXPECT_LT((r.outputs - a.outputs - c.outputs).cwiseAbs().maxCoeff(), 1e-6 * peak);
}

// A light sprung mass at speed on a very rough road leaves the road; the
// contact force is then zero, never tensile.
TEST(Dynamics, WheelLiftOffIsHandled) {
  Config c = ShippedConfig("table1_20m_beam.yaml");
  VehicleConfig v;
  v.model = "sprung_mass";
  v.speed = 25;
  v.parameters = SprungMassParameters{500, 5e6, 2e3};
  c.vehicles = {v};
  c.road.approach = 20;
  c.road.roughness.model = RoughnessModel::kIso8608;
  c.road.roughness.iso_class = "E";
  c.analysis.time_step = 0.0005;
  const SimulationResult r = Simulate(c);
  EXPECT_GT(r.airborne_wheel_steps, 0);
  EXPECT_GE(r.wheel_forces.minCoeff(), 0.0);
  EXPECT_EQ(r.wheel_forces.minCoeff(), 0.0);
}

}  // namespace
}  // namespace brvean

namespace brvean {
namespace {

// A time step too coarse for the retained modes is reported.
TEST(Dynamics, CoarseTimeStepIsWarned) {
  const SimulationResult ok = Simulate(ShippedConfig("table1_20m_beam.yaml", {"analysis.method=modal", "analysis.modes=5"}));
  EXPECT_TRUE(ok.warnings.empty());
  const SimulationResult coarse = Simulate(
      ShippedConfig("table1_20m_beam.yaml", {"analysis.method=modal", "analysis.modes=20", "analysis.time_step=0.01"}));
  ASSERT_EQ(coarse.warnings.size(), 1u);
  EXPECT_NE(coarse.warnings[0].find("steps per period"), std::string::npos);
}

}  // namespace
}  // namespace brvean


namespace brvean {
namespace {

// Small deck on a road of cubic knots every 0.5 m (a smooth random profile,
// +-5 mm), modal, 1 ms steps.
Config KnotRoadDeck(double friction) {
  std::string text = brvean_test::kSmallDeck +
                     "road: {approach: 8.0}\nanalysis: {time_step: 0.001, free_vibration: 0.3, method: modal, modes: 12}\n";
  Config c = ParseConfig(ConfigDocumentFromString(text, "knot_road"));
  c.vehicles[0].get<RigidTruckParameters>()->interleaf_friction = friction;
  RoughnessConfig& r = c.road.roughness;
  r.model = RoughnessModel::kKnots;
  const double x0 = -c.road.approach, x1 = c.bridge.span + 4.0 + 1.0;
  const int n = static_cast<int>(std::round((x1 - x0) / 0.5)) + 1;
  for (int i = 0; i < n; ++i) {
    r.profile_x.push_back(x0 + i * (x1 - x0) / (n - 1));
    r.profile_elevation.push_back(0.005 * std::sin(1.7 * i) * std::cos(0.37 * i));
  }
  return c;
}

// The tangent-linear road sensitivities (RoadSensitivity) against central
// differences of the forward run itself (h = 1e-5 m on one knot elevation,
// coupling converged to 1e-12), small deck, knots every 0.5 m, modal.
// Without friction the run is linear in the road, so the two agree to the
// differencing error: measured relative difference 4e-9 .. 2e-8 (required
// < 1e-6). With interleaf friction the derivative is that of the branches
// taken, and the +-h runs also cross branch switches: measured 5e-4 .. 4e-3
// (required < 2e-2). Also: asking for the knots in another order (which turns
// off the "only excited columns" shortcut) gives the same columns.
TEST(RoadSensitivity, TangentLinearMatchesFiniteDifferences) {
  for (double mu : {0.0, 0.1}) {
    Config c = KnotRoadDeck(mu);
    c.analysis.coupling_tolerance = 1e-12;
    c.analysis.coupling_max_iterations = 200;
    ASSERT_TRUE(RoadSensitivitySupported(c));
    const int nk = static_cast<int>(c.road.roughness.profile_x.size());
    RoadSensitivity s;
    for (int j = 0; j < nk; ++j) s.knots.push_back(j);
    const auto prepared = PrepareBridge(c);
    const SimulationResult tl = Simulate(c, prepared.get(), &s);
    const int nout = static_cast<int>(tl.output_columns.size());
    ASSERT_EQ(static_cast<int>(tl.output_sensitivity.size()), nout);
    double worst = 0;
    for (int j : {10, 20, 30, 40}) {  // on the approach, the span, the span, leaving
      const double h = 1e-5;
      Config cp = c, cm = c;
      cp.road.roughness.profile_elevation[j] += h;
      cm.road.roughness.profile_elevation[j] -= h;
      const SimulationResult rp = Simulate(cp, prepared.get()), rm = Simulate(cm, prepared.get());
      for (int o = 0; o < nout; ++o) {
        const Vector fd = (rp.outputs.col(o) - rm.outputs.col(o)) / (2 * h);
        const Vector t = tl.output_sensitivity[o].row(j).transpose();
        ASSERT_GT(fd.norm(), 0.0);
        worst = std::max(worst, (fd - t).norm() / fd.norm());
      }
    }
    std::printf("road sensitivity, friction %.1f: worst relative difference tangent vs finite difference %.3g\n",
                mu, worst);
    EXPECT_LT(worst, mu == 0 ? 1e-6 : 2e-2) << mu;
    RoadSensitivity shuffled;
    shuffled.knots = {30, 10, 20};
    const SimulationResult ts = Simulate(c, prepared.get(), &shuffled);
    for (int o = 0; o < nout; ++o)
      for (int q = 0; q < 3; ++q) {
        const Vector a = ts.output_sensitivity[o].row(q).transpose();
        const Vector b = tl.output_sensitivity[o].row(shuffled.knots[q]).transpose();
        EXPECT_LT((a - b).norm(), 1e-12 * b.norm()) << o << " " << q;
      }
  }
}

}  // namespace
}  // namespace brvean

namespace brvean {
namespace {

// A damped sprung mass (5750 kg, 1.595e6 N/m, 4e5 N s/m)
// at 25 m/s over a 25 m beam on a measured-style profile with two kinks:
// flat to x = 8.333 m, a ramp to 10 mm at 12.5 m, level after.
Config KinkedRoadRun(double damping, double flexural_rigidity, SolverMethod method, double dt,
                     double bridge_damping = 0.0) {
  Config c = ParseConfig(ConfigDocumentFromString(R"(bridge:
  type: beam
  span: 25.0
  flexural_rigidity: 2.87e9
  mass_per_length: 2303
  mesh: {longitudinal: 60}
  damping: {ratio: 0.0, modes: [1, 2]}
vehicles:
  - {model: sprung_mass, speed: 25.0, mass: 5750, stiffness: 1.595e6, damping: 4.0e5}
road: {approach: 0.0}
analysis: {time_step: 0.001, method: full, modes: 20, free_vibration: 0.2}
outputs:
  deflections: [{name: mid, x: 12.5}]
)", "kinked"));
  c.vehicles[0].get<SprungMassParameters>()->damping = damping;
  c.bridge.flexural_rigidity = flexural_rigidity;
  c.bridge.damping.ratio = bridge_damping;
  c.analysis.method = method;
  c.analysis.time_step = dt;
  RoughnessConfig& r = c.road.roughness;
  r.model = RoughnessModel::kProfile;
  r.profile_x = {-1, 25.0 / 3, 12.5, 40};
  r.profile_elevation = {0, 0, 0.01, 0.01};
  return c;
}

// The contact force of the same sprung mass on a rigid road of exactly that
// profile (u' the profile's slope times the speed), by RK4 at 10 us: the
// independent reference. m z'' = -k (z - u) - c (z' - u'), P = m g + k (z - u)
// + c (z' - u'), z and u downward.
std::vector<double> RigidRoadForce(double damping, const std::vector<double>& times) {
  const double m = 5750, k = 1.595e6, v = 25.0, h = 1e-5;
  auto u = [&](double t) {  // downward road under the wheel
    const double x = v * t;
    return x <= 25.0 / 3 ? 0.0 : x >= 12.5 ? -0.01 : -0.01 * (x - 25.0 / 3) / (12.5 - 25.0 / 3);
  };
  auto ud = [&](double t) {
    const double x = v * t;
    return x <= 25.0 / 3 || x >= 12.5 ? 0.0 : -0.01 * v / (12.5 - 25.0 / 3);
  };
  auto accel = [&](double t, double z, double zd) { return (-k * (z - u(t)) - damping * (zd - ud(t))) / m; };
  std::vector<double> force;
  double t = 0, z = 0, zd = 0;
  for (double target : times) {
    while (t < target - 1e-12) {
      const double step = std::min(h, target - t);
      const double k1z = zd, k1v = accel(t, z, zd);
      const double k2z = zd + 0.5 * step * k1v, k2v = accel(t + 0.5 * step, z + 0.5 * step * k1z, k2z);
      const double k3z = zd + 0.5 * step * k2v, k3v = accel(t + 0.5 * step, z + 0.5 * step * k2z, k3z);
      const double k4z = zd + step * k3v, k4v = accel(t + step, z + step * k3z, k4z);
      z += step / 6 * (k1z + 2 * k2z + 2 * k3z + k4z);
      zd += step / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
      t += step;
    }
    force.push_back(m * kGravity + k * (z - u(t)) + damping * (zd - ud(t)));
  }
  return force;
}

// Whether t is within 1.5 steps of the wheel crossing a kink (x = 8.333 m,
// 12.5 m at 25 m/s): there the damper's force jumps within a step, and a
// sample's value depends on where in the step the kink falls (and, at 1 cm,
// on the tabulated profile's rounding of the corner).
bool NearKink(double t, double dt) {
  return std::abs(t - 1.0 / 3) < 1.5 * dt || std::abs(t - 0.5) < 1.5 * dt;
}

// Largest |P - reference| over the run away from the kinks, relative to the
// static force.
double WorstForceError(const SimulationResult& r, const std::vector<double>& reference) {
  double worst = 0;
  const double dt = r.time[1] - r.time[0];
  for (size_t k = 0; k < reference.size(); ++k)
    if (!NearKink(r.time[k], dt))
      worst = std::max(worst, std::abs(r.wheel_forces(static_cast<Eigen::Index>(k), 0) - reference[k]));
  return worst / (5750 * kGravity);
}

// On a rigid road (EI x 1e6: the bridge moves nanometres) the run's contact
// force follows the independent RK4 reference within 1% of the static force
// (56.4 kN) at every step but the one or two where the wheel crosses a kink,
// with and without the damper, full and modal. The damper's force jumps at a
// kink (c x the change of the road's rate, 4e5 x 0.06 = 24 kN); Newmark
// resolves the jump within the step it falls in (measured: 0.73% of static
// one step after the first kink, decaying within 10 steps). Before the fix
// the rate came from the trapezoidal rule and rang for ever: +-10 kN after
// the first kink, +-34 kN after the second (18% and 60% of static).
TEST(RoadRate, DamperOnAKinkedRoadFollowsAnIndependentReference) {
  for (const double damping : {4.0e5, 0.0})
    for (const SolverMethod method : {SolverMethod::kFull, SolverMethod::kModal}) {
      const SimulationResult r = Simulate(KinkedRoadRun(damping, 2.87e15, method, 0.001));
      const double worst = WorstForceError(r, RigidRoadForce(damping, r.time));
      std::printf("kinked road, rigid bridge, damping %.0f, %s: worst force error %.3f%% of static\n", damping,
                  method == SolverMethod::kFull ? "full" : "modal", 100 * worst);
      EXPECT_LT(worst, 0.01) << damping << " " << static_cast<int>(method);
    }
}

// On the flexible 25 m beam (2% Rayleigh damping: undamped, the 0.1 ms run
// carries bridge modes above 500 Hz that the 1 ms run cannot resolve, +-500 N
// of contact force, a difference of time steps, not of the formulation) the
// 1 ms run agrees with a 0.1 ms run of the same model (sampled at 1 ms)
// within 1% of the static force away from the kink steps (measured 0.84%
// full, 0.86% modal, two steps after the first kink; 0.1% elsewhere). The
// old formulation rang whatever the step: +-10 to 34 kN from the kinks, and
// +-420 N after the wheel left the bridge (the bridge's part of the contact
// rate jumps there from v dw/dx to 0).
TEST(RoadRate, DamperOnAKinkedRoadConvergesOnAFlexibleBridge) {
  for (const SolverMethod method : {SolverMethod::kFull, SolverMethod::kModal}) {
    const SimulationResult coarse = Simulate(KinkedRoadRun(4.0e5, 2.87e9, method, 0.001, 0.02));
    const SimulationResult fine = Simulate(KinkedRoadRun(4.0e5, 2.87e9, method, 0.0001, 0.02));
    double worst = 0;
    for (size_t k = 0; k < coarse.time.size(); ++k) {
      const size_t kf = 10 * k;
      if (kf >= fine.time.size()) break;
      if (!NearKink(coarse.time[k], 0.001))
        worst = std::max(worst, std::abs(coarse.wheel_forces(k, 0) - fine.wheel_forces(kf, 0)));
    }
    worst /= 5750 * kGravity;
    std::printf("kinked road, 25 m beam, %s: 1 ms vs 0.1 ms worst force difference %.3f%% of static\n",
                method == SolverMethod::kFull ? "full" : "modal", 100 * worst);
    EXPECT_LT(worst, 0.01) << static_cast<int>(method);
  }
}

}  // namespace
}  // namespace brvean
