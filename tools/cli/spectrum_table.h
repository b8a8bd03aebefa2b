// The spectrum command's work, shared by the CLI (a CSV file) and the Python
// module (a dict of arrays): the auto-spectra of chosen columns of a
// uniformly sampled table and their peaks.
#pragma once

#include <string>
#include <vector>

#include "brvean/linear_algebra.h"
#include "brvean/spectrum.h"
#include "cli/commands.h"

namespace brvean {

struct SpectraTable {
  std::string source;                // the table's file (or what the caller named it)
  size_t samples = 0;
  double dt = 0.0;                   // s, the table's step
  std::vector<std::string> columns;  // analysed, in order
  Vector frequency;                  // Hz, up to f_max
  Matrix density;                    // frequency x columns (units^2 / Hz)
  std::vector<std::vector<SpectralPeak>> peaks;  // per column, highest first, in [f_min, f_max]
  double resolution = 0.0;           // Hz (padded)
};

// `time` and `values` (samples x names) of a table read from `source` (for
// messages; `lines` its file lines, may be empty). The options are checked
// here (window, detrend, pad 1-64, peaks 1-100, fmin/fmax, columns once):
// InputError naming what is wrong. Columns: the options' (each must be a
// name), or every name but time and front_x:*.
SpectraTable ComputeSpectra(const std::vector<double>& time, const std::vector<std::string>& names,
                            const Matrix& values, const SpectrumCommandOptions& options, const std::string& source,
                            const std::vector<int>& lines = {});

// The same of a CSV file with a `time` column (the spectrum command's input).
SpectraTable SpectraOfCsv(const std::string& file, const SpectrumCommandOptions& options);

}  // namespace brvean
