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
