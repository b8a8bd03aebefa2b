// Road profile synthesis and interpolation. See road_profile.h.
#include "brvean/road_profile.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <random>

#include "brvean/errors.h"

namespace brvean {
namespace {

// Uniform [0, 1) from the top 53 bits: the same on every platform (the
// standard distributions are implementation-defined, the engine is not).
double Uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

}  // namespace

std::vector<double> TyrePatchAverage(const std::vector<double>& raw, double dx, double length) {
  // The trapezoidal rule on the window [x - h dx, x + h dx], h = round(L / 2 dx)
  // (>= 1): the exact mean of the piecewise-linear profile; flat beyond the ends.
  const long h = std::max(1L, std::lround(length / (2 * dx)));
  const long n = static_cast<long>(raw.size());
  auto at = [&](long i) { return raw[std::clamp(i, 0L, n - 1)]; };
  std::vector<double> out(raw.size());
  for (long i = 0; i < n; ++i) {
    double sum = 0.5 * (at(i - h) + at(i + h));
    for (long j = i - h + 1; j < i + h; ++j) sum += at(j);
    out[i] = sum / (2 * h);
  }
  return out;
}

double RoadProfile::Iso8608Gd0(const std::string& c) {
  static const char* kClasses = "ABCDEFGH";
  for (int k = 0; k < 8; ++k)
    if (c.size() == 1 && c[0] == kClasses[k]) return 16e-6 * std::pow(4.0, k);
  throw InternalError("unknown ISO 8608 class " + c);
}

double FeatureElevation(const RoadFeature& f, double x) {
  const double s = x - f.x;
  switch (f.type) {
    case RoadFeature::Type::kStep:
      return s >= 0 ? f.height : 0.0;
    case RoadFeature::Type::kRamp:
      return s <= 0 ? 0.0 : s >= f.length ? f.height : f.height * s / f.length;
    case RoadFeature::Type::kBump:
      return s <= 0 || s >= f.length ? 0.0 : f.height * 0.5 * (1 - std::cos(2 * M_PI * s / f.length));
    case RoadFeature::Type::kSine:
      return s <= 0 || s >= f.length ? 0.0 : f.height * std::sin(2 * M_PI * s / f.wavelength);
  }
  return 0.0;
}

namespace {

// Tabulated points on a grid of n points from start at spacing dx, flat
// beyond the ends: a measured profile read linearly, calibration knots by
// cubic Hermite with Catmull-Rom tangents.
std::vector<double> TabulatedProfile(const RoughnessConfig& c, double start, int n, double dx) {
  const bool cubic = c.model == RoughnessModel::kKnots;
  std::vector<double> raw(n);
  const auto& px = c.profile_x;
  const auto& pz = c.profile_elevation;
  const size_t m = px.size();
  BRVEAN_CHECK(m >= 2 && pz.size() == m, "a tabulated profile needs two points");
  auto tangent = [&](size_t k) {
    const size_t a = k == 0 ? 0 : k - 1, b = std::min(m - 1, k + 1);
    return (pz[b] - pz[a]) / (px[b] - px[a]);
  };
  for (int i = 0; i < n; ++i) {
    const double x = start + i * dx;
    if (x <= px.front()) {
      raw[i] = pz.front();
    } else if (x >= px.back()) {
      raw[i] = pz.back();
    } else {
      const size_t k = std::upper_bound(px.begin(), px.end(), x) - px.begin() - 1;
      const double h = px[k + 1] - px[k], s = (x - px[k]) / h;
      raw[i] = cubic ? (1 + 2 * s) * (1 - s) * (1 - s) * pz[k] + s * (1 - s) * (1 - s) * h * tangent(k) +
                           s * s * (3 - 2 * s) * pz[k + 1] + s * s * (s - 1) * h * tangent(k + 1)
                     : pz[k] + s * (pz[k + 1] - pz[k]);
    }
  }
  return raw;
}

}  // namespace

RoadProfile::RoadProfile(const RoughnessConfig& c, double start, double end, double taper, double end_taper) {
  if (c.model == RoughnessModel::kNone && c.features.empty()) return;
  BRVEAN_CHECK(end > start, "empty road range");
  start_ = start;
  std::vector<double> raw;
  if (c.model == RoughnessModel::kNone) {
    // Features on a smooth road: a 1 cm grid.
    dx_ = 0.01;
    raw.assign(static_cast<size_t>(std::ceil((end - start) / dx_)) + 1, 0.0);
  } else if (c.model == RoughnessModel::kKnots || c.model == RoughnessModel::kProfile) {
    dx_ = 0.01;
    raw = TabulatedProfile(c, start, static_cast<int>(std::ceil((end - start) / dx_)) + 1, dx_);
  } else {
    const double lo = c.band[0], hi = c.band[1];
    dx_ = std::min(0.02, 1.0 / (16.0 * hi));
    const int n = static_cast<int>(std::ceil((end - start) / dx_)) + 1;
    raw.assign(n, 0.0);
    const int terms = c.terms;
    const double d_omega = (hi - lo) / terms;
    double gd0 = c.model == RoughnessModel::kIso8608 ? (c.gd0 ? *c.gd0 : Iso8608Gd0(c.iso_class)) : 0.0;
    if (c.model == RoughnessModel::kIso8608 && c.random_level) {
      // Log-uniform within the class, [G/2, 2 G] about its geometric mean G
      // (class A's lower bound taken as 8e-6 m^3, the standard's being 0),
      // from its own stream so the phases stay those of the seed.
      std::mt19937_64 level(static_cast<std::mt19937_64::result_type>(c.seed) ^ 0x9E3779B97F4A7C15ULL);
      gd0 *= std::pow(4.0, Uniform01(level) - 0.5);
    }
    std::mt19937_64 rng(static_cast<std::mt19937_64::result_type>(c.seed));
    const double sided = c.two_sided ? 4.0 : 2.0;
    std::vector<double> amplitude(terms), theta(terms), wavenumber(terms);
    for (int t = 0; t < terms; ++t) {
      // Mid-point frequencies Omega_n = Omega_min + dOmega (n - 1/2). (The seed's
      // Omega_min + dOmega (n - 1) over-weights the steep low end of Omega^-n:
      // +20% variance for the default band; the mid-point rule keeps the sum of
      // S dOmega equal to the integral.)
      const double omega = lo + d_omega * (t + 0.5);
      const double s = c.model == RoughnessModel::kIso8608 ? gd0 * std::pow(omega / 0.1, -2.0)
                                                           : c.coefficient * std::pow(omega, -c.exponent);
      amplitude[t] = std::sqrt(sided * s * d_omega);
      theta[t] = 2 * M_PI * Uniform01(rng);
      wavenumber[t] = 2 * M_PI * omega;
    }
    // cos(2 pi Omega x - theta) on the grid by complex rotation, re-anchored
    // every 256 points to keep round-off from accumulating. kLanes terms at a
    // time, each added to the point in term order as one term at a time did
    // (the same bits): the rotations of one term form a chain of dependent
    // multiplications, several chains side by side keep the multiplier busy.
    // (The product written out: std::complex's operator* keeps a NaN check
    // that sends z through memory; the same two products and sum each.)
    // Eight chains: a sweep of the 20 m impact study 1.28 -> 1.10 s against
    // four, the same bits (16: 1.08 s).
    constexpr int kLanes = 8;
    for (int t0 = 0; t0 < terms; t0 += kLanes) {
      const int lanes = std::min(kLanes, terms - t0);
      double sr[kLanes] = {}, si[kLanes] = {}, zr[kLanes] = {}, zi[kLanes] = {}, amp[kLanes] = {};
      for (int l = 0; l < lanes; ++l) {
        const std::complex<double> step = std::polar(1.0, wavenumber[t0 + l] * dx_);
        sr[l] = step.real();
        si[l] = step.imag();
        amp[l] = amplitude[t0 + l];
      }
      for (int i = 0; i < n; ++i) {
        if (i % 256 == 0)
          for (int l = 0; l < lanes; ++l) {
            const std::complex<double> z = std::polar(1.0, wavenumber[t0 + l] * (start + i * dx_) - theta[t0 + l]);
            zr[l] = z.real();
            zi[l] = z.imag();
          }
        double sum = raw[i];
        for (int l = 0; l < lanes; ++l) {
          sum += amp[l] * zr[l];
          const double r = zr[l] * sr[l] - zi[l] * si[l];
          zi[l] = zr[l] * si[l] + zi[l] * sr[l];
          zr[l] = r;
        }
        raw[i] = sum;
      }
    }
  }
  // Taper from zero at `start` to full over `taper` metres (and, with
  // `end_taper`, from full to zero at `end`).
  for (size_t i = 0; taper > 0 && i < raw.size() && i * dx_ < taper; ++i)
    raw[i] *= 0.5 * (1 - std::cos(M_PI * (i * dx_) / taper));
  for (size_t i = 0; end_taper > 0 && i < raw.size() && i * dx_ < end_taper; ++i)
    raw[raw.size() - 1 - i] *= 0.5 * (1 - std::cos(M_PI * (i * dx_) / end_taper));
  // Features on top (not tapered: where the user put them), before the
  // tyre's averaging (which smooths a step or a joint as the tyre does).
  for (const RoadFeature& f : c.features)
    for (size_t i = 0; i < raw.size(); ++i) raw[i] += FeatureElevation(f, start + i * dx_);
  if (c.tyre_patch > 0) raw = TyrePatchAverage(raw, dx_, c.tyre_patch);
  values_ = raw;
  // Slopes for the cubic Hermite reading: central differences.
  const size_t n = values_.size();
  slopes_.assign(n, 0.0);
  for (size_t i = 0; i < n; ++i) {
    const size_t a = i == 0 ? 0 : i - 1, b = std::min(n - 1, i + 1);
    slopes_[i] = (values_[b] - values_[a]) / ((b - a) * dx_);
  }
}

double RoadProfile::elevation(double x) const {
  if (values_.empty()) return 0.0;
  const double u = (x - start_) / dx_;
  if (u <= 0) return values_.front();
  const size_t i = static_cast<size_t>(u);
  if (i + 1 >= values_.size()) return values_.back();
  const double s = u - i;
  const double h00 = (1 + 2 * s) * (1 - s) * (1 - s), h10 = s * (1 - s) * (1 - s);
  const double h01 = s * s * (3 - 2 * s), h11 = s * s * (s - 1);
  return h00 * values_[i] + h10 * dx_ * slopes_[i] + h01 * values_[i + 1] + h11 * dx_ * slopes_[i + 1];
}

double RoadProfile::slope(double x) const {
  if (values_.empty()) return 0.0;
  const double u = (x - start_) / dx_;
  if (u <= 0) return 0.0;
  const size_t i = static_cast<size_t>(u);
  if (i + 1 >= values_.size()) return 0.0;
  const double s = u - i;
  const double d00 = 6 * s * s - 6 * s, d10 = 3 * s * s - 4 * s + 1;
  const double d01 = -6 * s * s + 6 * s, d11 = 3 * s * s - 2 * s;
  return (d00 * values_[i] + d01 * values_[i + 1]) / dx_ + d10 * slopes_[i] + d11 * slopes_[i + 1];
}

}  // namespace brvean
