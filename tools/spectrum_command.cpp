// brvean spectrum: FFT auto-spectrum of time-history columns.
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>

#include "brvean/errors.h"
#include "brvean/record.h"
#include "brvean/spectrum.h"
#include "commands.h"
#include "csv_table.h"
#include "output_set.h"

namespace brvean {

namespace {
// --fmin / --fmax: not negative and finite (0: the default), fmin below fmax;
// each --column once.
void CheckOptions(const SpectrumCommandOptions& o) {
  if (!(std::isfinite(o.f_min) && o.f_min >= 0)) throw InputError("--fmin: must be a frequency >= 0 Hz");
  if (!(std::isfinite(o.f_max) && o.f_max >= 0)) throw InputError("--fmax: must be a frequency > 0 Hz");
  if (o.f_max > 0 && o.f_min >= o.f_max) throw InputError("--fmin: must be below --fmax");
  for (size_t a = 0; a < o.columns.size(); ++a)
    for (size_t b = 0; b < a; ++b)
      if (o.columns[a] == o.columns[b]) throw InputError("--column " + o.columns[a] + ": given twice");
}
}  // namespace

int RunSpectrum(const CommonOptions& common, const SpectrumCommandOptions& o) {
  CheckOptions(o);
  const CsvTable t = ReadCsv(common.config);
  const int ct = t.require_column("time");
  RequireIncreasing(t, ct);
  const Eigen::Index n = t.values.rows();
  if (n < 8) throw InputError(t.file + ": a spectrum needs at least 8 samples");
  const std::vector<double> time(t.values.col(ct).data(), t.values.col(ct).data() + n);
  UniformTimeStep(time, t.lines, t.file, "time step is not uniform (the FFT needs uniform sampling)");
  const double dt = (t.values(n - 1, ct) - t.values(0, ct)) / (n - 1);
  std::vector<int> cols;
  if (o.columns.empty()) {
    for (size_t c = 0; c < t.header.size(); ++c)
      if (static_cast<int>(c) != ct && t.header[c].rfind("front_x:", 0) != 0) cols.push_back(static_cast<int>(c));
  } else {
    for (const auto& name : o.columns) cols.push_back(t.require_column(name));
  }
  if (cols.empty()) throw InputError(t.file + ": no columns to analyse");
  SpectrumOptions so;
  so.window = o.window == "none" ? Window::kNone : Window::kHann;
  so.detrend = o.detrend == "none" ? Detrend::kNone : o.detrend == "mean" ? Detrend::kMean : Detrend::kLinear;
  so.pad_factor = o.pad;
  OutputSet files(common.output_dir);
  std::vector<Spectrum> spectra;
  for (int c : cols) spectra.push_back(AutoSpectrum(t.values.col(c), dt, so));
  const double f_min = o.f_min > 0 ? o.f_min : 2.0 / (n * dt);
  const double f_max = o.f_max > 0 ? o.f_max : 0.5 / dt;
  int rows = 0;
  for (int k = 0; k < spectra[0].frequency.size(); ++k) rows += spectra[0].frequency(k) <= f_max;
  Matrix table(rows, static_cast<int>(cols.size()) + 1);
  for (int k = 0; k < rows; ++k) {
    table(k, 0) = spectra[0].frequency(k);
    for (size_t c = 0; c < cols.size(); ++c) table(k, c + 1) = spectra[c].density(k);
  }
  std::vector<std::string> header = {"frequency"};
  for (int c : cols) header.push_back(t.header[c]);
  files.write_csv("spectrum.csv", header, table);
  YAML::Emitter y;
  y.SetDoublePrecision(8);
  y << YAML::BeginMap << YAML::Key << "source" << YAML::Value << t.file;
  y << YAML::Key << "sampling_hz" << YAML::Value << 1.0 / dt;
  y << YAML::Key << "resolution_hz" << YAML::Value << spectra[0].frequency(1);
  y << YAML::Key << "window" << YAML::Value << o.window << YAML::Key << "detrend" << YAML::Value << o.detrend;
  y << YAML::Key << "density_units" << YAML::Value << "column units squared per Hz (one-sided)";
  y << YAML::Key << "peaks" << YAML::Value << YAML::BeginMap;
  for (size_t c = 0; c < cols.size(); ++c) {
    y << YAML::Key << t.header[cols[c]] << YAML::Value << YAML::BeginSeq;
    for (const auto& p : SpectralPeaks(spectra[c], o.peaks, f_min))
      if (p.frequency <= f_max)
        y << YAML::Flow << YAML::BeginMap << YAML::Key << "frequency_hz" << YAML::Value << p.frequency
          << YAML::Key << "density" << YAML::Value << p.density << YAML::EndMap;
    y << YAML::EndSeq;
  }
  y << YAML::EndMap << YAML::EndMap;
  files.write_text("spectrum.yaml", std::string(y.c_str()) + "\n");
  files.commit();
  if (!common.quiet) {
    std::printf("spectrum: %ld samples at %.6g Hz, resolution %.4g Hz (padded)\n", static_cast<long>(n),
                1.0 / dt, spectra[0].frequency(1));
    for (size_t c = 0; c < cols.size(); ++c) {
      std::printf("  %-24s", t.header[cols[c]].c_str());
      for (const auto& p : SpectralPeaks(spectra[c], 3, f_min)) std::printf(" %.4g Hz", p.frequency);
      std::printf("\n");
    }
    std::printf("wrote %s/spectrum.csv, spectrum.yaml\n", common.output_dir.c_str());
  }
  return 0;
}

}  // namespace brvean
