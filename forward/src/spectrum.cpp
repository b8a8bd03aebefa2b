// FFTW auto-spectrum and peak picking. See spectrum.h.
#include "brvean/spectrum.h"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>

#include "brvean/errors.h"

namespace brvean {

namespace {
// A real-to-complex plan of length n on `in` / `out`. FFTW's planner (plan
// creation and destruction) is not thread-safe, fftw_execute on distinct
// arrays is: one lock for every plan made here.
class RealPlan {
 public:
  RealPlan(int n, double* in, fftw_complex* out) {
    const std::lock_guard<std::mutex> hold(Lock());
    plan_ = fftw_plan_dft_r2c_1d(n, in, out, FFTW_ESTIMATE);
  }
  ~RealPlan() {
    const std::lock_guard<std::mutex> hold(Lock());
    fftw_destroy_plan(plan_);
  }
  RealPlan(const RealPlan&) = delete;
  RealPlan& operator=(const RealPlan&) = delete;
  void execute() const { fftw_execute(plan_); }

 private:
  static std::mutex& Lock() {
    static std::mutex lock;
    return lock;
  }
  fftw_plan plan_;
};
}  // namespace

Spectrum AutoSpectrum(const Vector& x, double dt, const SpectrumOptions& o) {
  const int n = static_cast<int>(x.size());
  BRVEAN_CHECK(n >= 4 && dt > 0, "spectrum needs at least 4 samples");
  Vector y = x;
  if (o.detrend == Detrend::kMean) {
    y.array() -= y.mean();
  } else if (o.detrend == Detrend::kLinear) {
    // Least-squares line through the samples.
    const Vector t = Vector::LinSpaced(n, 0.0, n - 1.0);
    const double tm = t.mean(), ym = y.mean();
    const double slope = (t.array() - tm).matrix().dot((y.array() - ym).matrix()) /
                         (t.array() - tm).square().sum();
    y = (y.array() - ym - slope * (t.array() - tm)).matrix();
  }
  double wsum2 = 0;
  for (int i = 0; i < n; ++i) {
    const double w = o.window == Window::kHann ? 0.5 * (1 - std::cos(2 * M_PI * i / (n - 1))) : 1.0;
    y(i) *= w;
    wsum2 += w * w;
  }
  int nfft = 1;
  while (nfft < std::max(1, o.pad_factor) * n) nfft *= 2;
  std::unique_ptr<double, decltype(&fftw_free)> in(fftw_alloc_real(nfft), fftw_free);
  std::unique_ptr<fftw_complex, decltype(&fftw_free)> out(fftw_alloc_complex(nfft / 2 + 1), fftw_free);
  const RealPlan plan(nfft, in.get(), out.get());
  std::fill(in.get(), in.get() + nfft, 0.0);
  std::copy(y.data(), y.data() + n, in.get());
  plan.execute();
  Spectrum s;
  const int nf = nfft / 2 + 1;
  s.frequency.resize(nf);
  s.density.resize(nf);
  for (int k = 0; k < nf; ++k) {
    const double re = out.get()[k][0], im = out.get()[k][1];
    const double c = (k == 0 || k == nfft / 2) ? 1.0 : 2.0;
    s.frequency(k) = k / (nfft * dt);
    s.density(k) = c * (re * re + im * im) * dt / wsum2;
  }
  return s;
}

void ColumnCosineSineSums(const Matrix& x, int n, int bins, Matrix* c, Matrix* s) {
  BRVEAN_CHECK(n >= 1 && x.rows() <= n && bins >= 0, "ColumnCosineSineSums: rows beyond the transform length");
  const int cols = static_cast<int>(x.cols()), half = n / 2 + 1;
  c->resize(bins, cols);
  s->resize(bins, cols);
  if (cols == 0 || bins == 0) return;
  // One plan of length n, executed column by column on one buffer (a plan
  // of `cols` transforms at once was 10x slower under FFTW_ESTIMATE).
  std::unique_ptr<double, decltype(&fftw_free)> in(fftw_alloc_real(n), fftw_free);
  std::unique_ptr<fftw_complex, decltype(&fftw_free)> out(fftw_alloc_complex(half), fftw_free);
  const RealPlan plan(n, in.get(), out.get());
  std::fill(in.get(), in.get() + n, 0.0);
  for (int j = 0; j < cols; ++j) {
    for (Eigen::Index k = 0; k < x.rows(); ++k) in.get()[k] = x(k, j);
    plan.execute();
    // X_b = sum_k x_k exp(-2 pi i b k / n) = c_b - i s_b; X_{n-b} = conj(X_b).
    for (int b = 0; b < bins; ++b) {
      const int r = b % n;
      const bool mirrored = r >= half;
      const fftw_complex& v = out.get()[mirrored ? n - r : r];
      (*c)(b, j) = v[0];
      (*s)(b, j) = mirrored ? v[1] : -v[1];
    }
  }
}

std::vector<SpectralPeak> SpectralPeaks(const Spectrum& s, int count, double f_min) {
  std::vector<SpectralPeak> peaks;
  const auto& d = s.density;
  for (int k = 1; k + 1 < d.size(); ++k) {
    if (s.frequency(k) < f_min || !(d(k) > d(k - 1) && d(k) >= d(k + 1))) continue;
    // Parabola through the three bins.
    const double denom = d(k - 1) - 2 * d(k) + d(k + 1);
    const double shift = denom != 0 ? 0.5 * (d(k - 1) - d(k + 1)) / denom : 0.0;
    const double df = s.frequency(1) - s.frequency(0);
    peaks.push_back({s.frequency(k) + shift * df, d(k) - 0.25 * (d(k - 1) - d(k + 1)) * shift});
  }
  std::sort(peaks.begin(), peaks.end(),
            [](const SpectralPeak& a, const SpectralPeak& b) { return a.density > b.density; });
  if (static_cast<int>(peaks.size()) > count) peaks.resize(count);
  return peaks;
}

}  // namespace brvean
