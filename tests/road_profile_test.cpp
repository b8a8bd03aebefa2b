// Road roughness synthesis against its target PSD and variance, and the FFT
// auto-spectrum against Parseval and a known sine.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <tuple>

#include "brvean/road_profile.h"
#include "brvean/spectrum.h"

namespace brvean {
namespace {

RoughnessConfig Psd(long seed) {
  RoughnessConfig c;
  c.model = RoughnessModel::kPsd;
  c.coefficient = 0.64e-6;
  c.exponent = 2.0;
  c.band = {0.01, 4.0};
  c.terms = 1000;
  c.seed = seed;
  return c;
}

Vector Sample(const RoadProfile& r, double length, double dx) {
  const int n = static_cast<int>(length / dx);
  Vector v(n);
  for (int i = 0; i < n; ++i) v(i) = r.elevation(i * dx);
  return v;
}

// One-sided convention: variance = integral of S over the band
// = A_r (1/Omega_min - 1/Omega_max) for n = 2 (6.38e-5 m^2 here). Over a
// 4 km record (40 of the longest wavelengths) the sample variance is within 5%.
TEST(RoadProfile, VarianceMatchesOneSidedPsd) {
  const RoadProfile r(Psd(7), 0.0, 4000.0, 0.0);
  const Vector z = Sample(r, 4000.0, 0.02);
  const double variance = (z.array() - z.mean()).square().mean();
  const double target = 0.64e-6 * (1 / 0.01 - 1 / 4.0);
  EXPECT_NEAR(variance / target, 1.0, 0.05);
}

// The estimated PSD (periodogram of the profile as a signal in x) averaged
// over 0.1-1 cycles/m equals the mean of A_r Omega^-2 there, within 15%.
TEST(RoadProfile, SpectrumMatchesTargetPsd) {
  const RoadProfile r(Psd(3), 0.0, 4000.0, 0.0);
  const double dx = 0.02;
  const Spectrum s = AutoSpectrum(Sample(r, 4000.0, dx), dx, {Window::kHann, Detrend::kMean, 1});
  double est = 0, target = 0;
  int n = 0;
  for (int k = 0; k < s.frequency.size(); ++k) {
    const double f = s.frequency(k);
    if (f < 0.1 || f > 1.0) continue;
    est += s.density(k);
    target += 0.64e-6 * std::pow(f, -2.0);
    ++n;
  }
  ASSERT_GT(n, 100);
  EXPECT_NEAR(est / target, 1.0, 0.15);
}

// Two-sided reading (Eq. 18 as printed, sqrt(4 S dOmega)) is sqrt(2) larger;
// ISO 8608 class B (G_d(n0) = 64e-6 m^3) is A_r = G_d n0^2 = 0.64e-6: the same
// profile for the same seed.
TEST(RoadProfile, ConventionsAndIsoClassAgree) {
  RoughnessConfig two = Psd(5);
  two.two_sided = true;
  RoughnessConfig iso = Psd(5);
  iso.model = RoughnessModel::kIso8608;
  iso.iso_class = "B";
  const RoadProfile a(Psd(5), 0, 200, 0), b(two, 0, 200, 0), c(iso, 0, 200, 0);
  for (double x = 0; x < 200; x += 3.7) {
    EXPECT_NEAR(b.elevation(x), std::sqrt(2.0) * a.elevation(x), 1e-12);
    EXPECT_NEAR(c.elevation(x), a.elevation(x), 1e-12);
  }
  EXPECT_DOUBLE_EQ(RoadProfile::Iso8608Gd0("A"), 16e-6);
  EXPECT_DOUBLE_EQ(RoadProfile::Iso8608Gd0("H"), 262144e-6);
}

// Same seed, same profile (bit for bit); another seed, another profile; the
// taper starts the road flat; the slope is the derivative of the elevation.
TEST(RoadProfile, SeededTaperedAndDifferentiable) {
  const RoadProfile a(Psd(1), -20, 60, 5), b(Psd(1), -20, 60, 5), c(Psd(2), -20, 60, 5);
  double diff = 0;
  for (double x = -20; x < 60; x += 0.37) {
    EXPECT_EQ(a.elevation(x), b.elevation(x));
    diff = std::max(diff, std::abs(a.elevation(x) - c.elevation(x)));
    const double h = 1e-5;
    EXPECT_NEAR(a.slope(x), (a.elevation(x + h) - a.elevation(x - h)) / (2 * h), 1e-4);
  }
  EXPECT_GT(diff, 1e-3);
  EXPECT_EQ(a.elevation(-20), 0.0);
  EXPECT_EQ(a.elevation(-25), 0.0);
}

// Parseval: sum S df = variance of the windowed record; a sine of amplitude A
// at 4.25 Hz gives a peak at 4.25 Hz.
TEST(Spectrum, SinePeakAndParseval) {
  const double dt = 0.002, a = 3.0;
  Vector x(4000);
  for (int i = 0; i < x.size(); ++i) x(i) = a * std::sin(2 * M_PI * 4.25 * i * dt);
  const Spectrum flat = AutoSpectrum(x, dt, {Window::kNone, Detrend::kNone, 1});
  const double df = flat.frequency(1);
  EXPECT_NEAR(flat.density.sum() * df, x.squaredNorm() / x.size(), 1e-9 * a * a);
  const Spectrum s = AutoSpectrum(x, dt, SpectrumOptions{});
  const auto peaks = SpectralPeaks(s, 2, 0.5);
  ASSERT_FALSE(peaks.empty());
  EXPECT_NEAR(peaks[0].frequency, 4.25, 0.01);
}

// ColumnCosineSineSums against the sums written out, term by term in long
// double: an odd and an even length, rows short of the length (the zero
// padding), and bins past n / 2 (their aliases: cos(2 pi b k / n) =
// cos(2 pi (n - b) k / n), the sine's sign flipped). The FFT's error is
// O(log n) roundings of the column's norm; asserted to 1e-12 of the largest
// sum (measured ~1e-15).
TEST(Spectrum, ColumnCosineSineSumsEqualTheSumsWrittenOut) {
  for (const auto& [n, rows, bins] : {std::tuple{15, 11, 13}, {16, 16, 9}, {1400, 700, 281}}) {
    Matrix x(rows, 3);
    for (int k = 0; k < rows; ++k)
      for (int j = 0; j < 3; ++j) x(k, j) = std::sin(1.3 * k + 0.7 * j) + 0.1 * j;
    Matrix c, s;
    ColumnCosineSineSums(x, n, bins, &c, &s);
    ASSERT_EQ(c.rows(), bins);
    ASSERT_EQ(s.cols(), 3);
    double worst = 0, largest = 0;
    for (int b = 0; b < bins; ++b)
      for (int j = 0; j < 3; ++j) {
        long double ce = 0, se = 0;
        for (int k = 0; k < rows; ++k) {
          const long double arg = 2 * 3.14159265358979323846264338327950288L * ((b * k) % n) / n;
          ce += x(k, j) * std::cos(arg);
          se += x(k, j) * std::sin(arg);
        }
        worst = std::max({worst, std::abs(static_cast<double>(ce) - c(b, j)), std::abs(static_cast<double>(se) - s(b, j))});
        largest = std::max({largest, std::abs(static_cast<double>(ce)), std::abs(static_cast<double>(se))});
      }
    EXPECT_LT(worst, 1e-12 * largest) << n;
  }
}

}  // namespace
}  // namespace brvean

namespace brvean {
namespace {

// Built-in road features against their closed forms (config.h RoadFeature),
// read through the profile's cubic Hermite interpolation of the 1 cm grid:
// a raised-cosine bump 1 m long and 20 mm high peaks at its middle (the
// interpolation error of a cosine of 1 m wavelength sampled at 1 cm:
// (2 pi / 100)^4 / 384 of the height, 4e-8 m); a ramp reaches its height at
// its end and keeps it; a step is there one grid interval after x; a sine
// of 2 m wavelength over 4 m.
TEST(RoadFeatures, ElevationsFollowTheirClosedForms) {
  RoughnessConfig c;
  c.features = {{RoadFeature::Type::kBump, 5.0, 1.0, 0.02, 0.0},
                {RoadFeature::Type::kRamp, 10.0, 2.0, 0.01, 0.0},
                {RoadFeature::Type::kStep, 20.0, 0.0, -0.005, 0.0},
                {RoadFeature::Type::kSine, 30.0, 4.0, 0.003, 2.0}};
  const RoadProfile r(c, -10.0, 50.0, 0.0);
  EXPECT_FALSE(r.flat());
  EXPECT_NEAR(r.elevation(5.5), 0.02, 1e-9);
  EXPECT_NEAR(r.elevation(5.25), 0.01, 1e-7);
  EXPECT_NEAR(r.elevation(5.137), 0.02 * 0.5 * (1 - std::cos(2 * M_PI * 0.137)), 1e-7);
  EXPECT_EQ(r.elevation(4.0), 0.0);
  EXPECT_NEAR(r.elevation(11.0), 0.005, 1e-9);
  EXPECT_NEAR(r.elevation(15.0), 0.01, 1e-12);
  EXPECT_NEAR(r.elevation(19.98), 0.01, 1e-12);
  EXPECT_NEAR(r.elevation(20.02), 0.005, 1e-12);  // ramp 0.01 + step -0.005
  EXPECT_NEAR(r.elevation(30.5), 0.005 + 0.003, 1e-7);  // sine's crest a quarter wavelength in
  EXPECT_NEAR(r.elevation(31.5), 0.005 - 0.003, 1e-7);
  EXPECT_NEAR(r.elevation(40.0), 0.005, 1e-12);
  // Slope of the bump at its quarter point: h pi / L.
  EXPECT_NEAR(r.slope(5.25), 0.02 * M_PI / 1.0, 1e-4);
}

// On a rough road the features add: at the profile's grid points
// (-20 + i dx, dx = 1 / (16 x 4 cycles/m) = 0.015625 m) profile(PSD +
// features) minus profile(PSD) is the features' exact elevation to
// round-off; between them it differs by the cubic Hermite reading's error of
// the features alone, largest at the ramp's kinks: about the slope's jump
// times dx / 8 = 0.004 x 0.0156 / 8 = 8e-6 m.
TEST(RoadFeatures, AddToAnyRoughness) {
  RoughnessConfig rough = Psd(3);
  const RoadProfile plain(rough, -20.0, 40.0, 5.0);
  rough.features = {{RoadFeature::Type::kBump, 8.0, 0.6, 0.015, 0.0}, {RoadFeature::Type::kRamp, 15.0, 1.0, 0.004, 0.0}};
  const RoadProfile featured(rough, -20.0, 40.0, 5.0);
  ASSERT_EQ(featured.spacing(), 0.015625);
  auto expected = [&](double x) { return FeatureElevation(rough.features[0], x) + FeatureElevation(rough.features[1], x); };
  double at_grid = 0, between = 0;
  for (int i = 1280; i < 3200; ++i) {
    const double x = -20.0 + i * 0.015625;
    at_grid = std::max(at_grid, std::abs(featured.elevation(x) - plain.elevation(x) - expected(x)));
    const double m = x + 0.0071;
    between = std::max(between, std::abs(featured.elevation(m) - plain.elevation(m) - expected(m)));
  }
  EXPECT_LT(at_grid, 1e-15);
  EXPECT_LT(between, 1e-5);
  EXPECT_GT(between, 1e-8);  // the reading is cubic, not exact: the check sees it
}

}  // namespace
}  // namespace brvean

#include "brvean/interaction_solver.h"
#include "config/config_loader.h"

namespace brvean {
namespace {

// A sprung mass (m 4000 kg, k 1.6e6 N/m, c 2e4 N s/m: 3.2 Hz, 4% of
// critical) at 15 m/s over a 20 mm raised-cosine bump 1 m long on a beam so
// stiff that it does not move (EI 1e15: deflection under the truck 4e-9 m).
// Against the test's own RK4 of m z'' = k (r - z) + c (r' - z') with the
// bump in closed form, the contact force F = m g + k (r - z) + c (r' - z')
// at 0.1 ms: the peak dynamic force (measured 36.4 kN, 0.93 x the static, against RK4 to
// 0.02%; the history to 76 N) within 1%, the
// history within 2% of that peak (Newmark's trapezoidal rule at 0.5 ms,
// and the profile read from its 1 cm grid).
TEST(RoadFeatures, SprungMassOverABumpAgainstRungeKutta) {
  const double m = 4000, k = 1.6e6, c = 2e4, v = 15.0, h = 0.02, len = 1.0, x0 = 5.0, g = 9.81;
  const std::string text =
      "bridge: {type: beam, span: 20.0, flexural_rigidity: 1.0e15, mass_per_length: 5000, mesh: {longitudinal: 20}}\n"
      "vehicles: [{model: sprung_mass, speed: 15.0, mass: 4000, stiffness: 1.6e6, damping: 2.0e4}]\n"
      "road: {approach: 5.0, features: [{type: bump, x: 5.0, length: 1.0, height: 0.02}]}\n"
      "analysis: {time_step: 0.0005, method: full, free_vibration: 0.0}\n"
      "outputs: {sections: [{name: mid, x: 10.0}]}\n";
  const SimulationResult run = Simulate(ParseConfig(ConfigDocumentFromString(text, "bump.yaml")));
  // The front (only) contact starts at x = -5 at t = 0.
  auto road = [&](double t, double* r, double* rd) {
    const double s = -5.0 + v * t - x0;
    const bool on = s > 0 && s < len;
    *r = on ? h * 0.5 * (1 - std::cos(2 * M_PI * s / len)) : 0.0;
    *rd = on ? h * 0.5 * 2 * M_PI / len * v * std::sin(2 * M_PI * s / len) : 0.0;
  };
  auto accel = [&](double t, double z, double zd) {
    double r, rd;
    road(t, &r, &rd);
    return (k * (r - z) + c * (rd - zd)) / m;
  };
  const double dt = 1e-4;
  double t = 0, z = 0, zd = 0, peak_rk = 0, peak_bv = 0, worst = 0;
  size_t j = 0;
  const Matrix& f = run.wheel_forces;
  while (t < run.time.back() - 1e-9) {
    // RK4 step of (z, zd).
    const double a1 = accel(t, z, zd);
    const double z2 = z + 0.5 * dt * zd, v2 = zd + 0.5 * dt * a1, a2 = accel(t + 0.5 * dt, z2, v2);
    const double z3 = z + 0.5 * dt * v2, v3 = zd + 0.5 * dt * a2, a3 = accel(t + 0.5 * dt, z3, v3);
    const double z4 = z + dt * v3, v4 = zd + dt * a3, a4 = accel(t + dt, z4, v4);
    z += dt / 6 * (zd + 2 * v2 + 2 * v3 + v4);
    zd += dt / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
    t += dt;
    while (j < run.time.size() && run.time[j] <= t + 1e-12) {
      if (std::abs(run.time[j] - t) < 1e-9) {
        double r, rd;
        road(t, &r, &rd);
        const double force = m * g + k * (r - z) + c * (rd - zd);
        peak_rk = std::max(peak_rk, force - m * g);
        peak_bv = std::max(peak_bv, f(static_cast<Eigen::Index>(j), 0) - m * g);
        worst = std::max(worst, std::abs(f(static_cast<Eigen::Index>(j), 0) - force));
      }
      ++j;
    }
  }
  std::printf("bump: peak dynamic force brvean %.1f N, RK4 %.1f N, worst difference %.1f N\n", peak_bv, peak_rk, worst);
  EXPECT_GT(peak_rk, 0.5 * m * g);  // the bump matters
  EXPECT_NEAR(peak_bv, peak_rk, 0.01 * peak_rk);
  EXPECT_LT(worst, 0.02 * peak_rk);
}

}  // namespace
}  // namespace brvean
