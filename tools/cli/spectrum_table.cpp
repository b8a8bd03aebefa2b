#include "cli/spectrum_table.h"

#include <algorithm>
#include <cmath>

#include "brvean/errors.h"
#include "brvean/record.h"
#include "io/csv_table.h"

namespace brvean {

namespace {
// The options within what the command line's checks allow (a Python caller
// has no such checks); --fmin / --fmax not negative and finite (0: the
// default), fmin below fmax; each column once.
void CheckOptions(const SpectrumCommandOptions& o) {
  if (o.window != "hann" && o.window != "none") throw InputError("window: '" + o.window + "' is not one of hann, none");
  if (o.detrend != "linear" && o.detrend != "mean" && o.detrend != "none")
    throw InputError("detrend: '" + o.detrend + "' is not one of linear, mean, none");
  if (o.pad < 1 || o.pad > 64) throw InputError("pad: must be in 1 .. 64 (got " + std::to_string(o.pad) + ")");
  if (o.peaks < 1 || o.peaks > 100) throw InputError("peaks: must be in 1 .. 100 (got " + std::to_string(o.peaks) + ")");
  if (!(std::isfinite(o.f_min) && o.f_min >= 0)) throw InputError("--fmin: must be a frequency >= 0 Hz");
  if (!(std::isfinite(o.f_max) && o.f_max >= 0)) throw InputError("--fmax: must be a frequency > 0 Hz");
  if (o.f_max > 0 && o.f_min >= o.f_max) throw InputError("--fmin: must be below --fmax");
  for (size_t a = 0; a < o.columns.size(); ++a)
    for (size_t b = 0; b < a; ++b)
      if (o.columns[a] == o.columns[b]) throw InputError("--column " + o.columns[a] + ": given twice");
}
}  // namespace

SpectraTable ComputeSpectra(const std::vector<double>& time, const std::vector<std::string>& names,
                            const Matrix& values, const SpectrumCommandOptions& o, const std::string& source,
                            const std::vector<int>& lines) {
  CheckOptions(o);
  const auto n = static_cast<Eigen::Index>(time.size());
  if (values.rows() != n || values.cols() != static_cast<Eigen::Index>(names.size()))
    throw InputError(source + ": the columns' lengths differ from the time's");
  for (Eigen::Index k = 1; k < n; ++k)
    if (!(time[k] > time[k - 1]))
      throw InputError(source + ": time does not increase at sample " + std::to_string(k + 1));
  if (n < 8) throw InputError(source + ": a spectrum needs at least 8 samples");
  UniformTimeStep(time, lines, source, "time step is not uniform (the FFT needs uniform sampling)");
  SpectraTable out;
  out.source = source;
  out.samples = time.size();
  out.dt = (time[n - 1] - time[0]) / static_cast<double>(n - 1);
  std::vector<int> cols;
  if (o.columns.empty()) {
    for (size_t c = 0; c < names.size(); ++c)
      if (names[c] != "time" && names[c].rfind("front_x:", 0) != 0) cols.push_back(static_cast<int>(c));
  } else {
    for (const auto& name : o.columns) {
      const auto it = std::find(names.begin(), names.end(), name);
      if (it == names.end()) throw InputError(source + ": no column '" + name + "'");
      cols.push_back(static_cast<int>(it - names.begin()));
    }
  }
  if (cols.empty()) throw InputError(source + ": no columns to analyse");
  for (int c : cols)
    if (!values.col(c).allFinite()) throw InputError(source + ": column '" + names[c] + "' has a value that is not finite");
  SpectrumOptions so;
  so.window = o.window == "none" ? Window::kNone : Window::kHann;
  so.detrend = o.detrend == "none" ? Detrend::kNone : o.detrend == "mean" ? Detrend::kMean : Detrend::kLinear;
  so.pad_factor = o.pad;
  std::vector<Spectrum> spectra;
  for (int c : cols) spectra.push_back(AutoSpectrum(values.col(c), out.dt, so));
  const double f_min = o.f_min > 0 ? o.f_min : 2.0 / (static_cast<double>(n) * out.dt);
  const double f_max = o.f_max > 0 ? o.f_max : 0.5 / out.dt;
  int rows = 0;
  for (int k = 0; k < spectra[0].frequency.size(); ++k) rows += spectra[0].frequency(k) <= f_max;
  out.frequency = spectra[0].frequency.head(rows);
  out.density.resize(rows, static_cast<int>(cols.size()));
  out.resolution = spectra[0].frequency(1);
  for (size_t c = 0; c < cols.size(); ++c) {
    out.columns.push_back(names[cols[c]]);
    out.density.col(static_cast<int>(c)) = spectra[c].density.head(rows);
    std::vector<SpectralPeak> kept;
    for (const auto& p : SpectralPeaks(spectra[c], o.peaks, f_min))
      if (p.frequency <= f_max) kept.push_back(p);
    out.peaks.push_back(kept);
  }
  return out;
}

SpectraTable SpectraOfCsv(const std::string& file, const SpectrumCommandOptions& options) {
  const CsvTable t = ReadCsv(file);
  const int ct = t.require_column("time");
  RequireIncreasing(t, ct);  // with the file's line (ComputeSpectra knows samples only)
  const std::vector<double> time(t.values.col(ct).data(), t.values.col(ct).data() + t.values.rows());
  return ComputeSpectra(time, t.header, t.values, options, t.file, t.lines);
}

}  // namespace brvean
