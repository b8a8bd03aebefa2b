// Auto-spectrum of a uniformly sampled record (seed paper section 7: the
// FFT of measured and simulated responses, Fig. 8), by FFTW.
//
// One-sided power spectral density (units^2/Hz) of the detrended, windowed,
// zero-padded record: S_k = c |X_k|^2 dt / sum(w^2), c = 2 except at 0 and
// Nyquist, so that sum S_k df = variance of the windowed record (Parseval).
#pragma once

#include <string>
#include <vector>

#include "brvean/linear_algebra.h"

namespace brvean {

enum class Window { kNone, kHann };
enum class Detrend { kNone, kMean, kLinear };

struct SpectrumOptions {
  Window window = Window::kHann;
  Detrend detrend = Detrend::kLinear;
  int pad_factor = 4;  // FFT length: next power of two >= pad_factor * n
};

struct Spectrum {
  Vector frequency;  // Hz
  Vector density;    // units^2 / Hz
};

Spectrum AutoSpectrum(const Vector& signal, double dt, const SpectrumOptions& options);

struct SpectralPeak {
  double frequency = 0.0;  // Hz, refined by parabolic interpolation
  double density = 0.0;
};
// The `count` highest local maxima above f_min, highest first.
std::vector<SpectralPeak> SpectralPeaks(const Spectrum& s, int count, double f_min);

// The cosine and sine sums of each column of x over its rows k, by FFTW:
//   c(b, j) = sum_k x(k, j) cos(2 pi b k / n),  s(b, j) = sum_k x(k, j) sin(2 pi b k / n),
// b = 0 .. bins - 1 (x.rows() <= n; bins above n / 2 are the aliases). The
// dense products they replace cost rows x bins x columns; these
// columns x n log n. Thread-safe (FFTW's planner is not: one lock for
// every plan made here and in AutoSpectrum).
void ColumnCosineSineSums(const Matrix& x, int n, int bins, Matrix* c, Matrix* s);

}  // namespace brvean
