// brvean spectrum: FFT auto-spectrum of time-history columns.
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>

#include "brvean/errors.h"
#include "brvean/record.h"
#include "cli/commands.h"
#include "io/csv_table.h"
#include "io/output_set.h"
#include "cli/spectrum_table.h"

namespace brvean {

int RunSpectrum(const CommonOptions& common, const SpectrumCommandOptions& o) {
  const SpectraTable s = SpectraOfCsv(common.config, o);
  OutputSet files(common.output_dir);
  const int rows = static_cast<int>(s.frequency.size()), nc = static_cast<int>(s.columns.size());
  Matrix table(rows, nc + 1);
  table.col(0) = s.frequency;
  table.rightCols(nc) = s.density;
  std::vector<std::string> header = {"frequency"};
  header.insert(header.end(), s.columns.begin(), s.columns.end());
  files.write_csv("spectrum.csv", header, table);
  YAML::Emitter y;
  y.SetDoublePrecision(8);
  y << YAML::BeginMap << YAML::Key << "source" << YAML::Value << s.source;
  y << YAML::Key << "sampling_hz" << YAML::Value << 1.0 / s.dt;
  y << YAML::Key << "resolution_hz" << YAML::Value << s.resolution;
  y << YAML::Key << "window" << YAML::Value << o.window << YAML::Key << "detrend" << YAML::Value << o.detrend;
  y << YAML::Key << "density_units" << YAML::Value << "column units squared per Hz (one-sided)";
  y << YAML::Key << "peaks" << YAML::Value << YAML::BeginMap;
  for (int c = 0; c < nc; ++c) {
    y << YAML::Key << s.columns[c] << YAML::Value << YAML::BeginSeq;
    for (const auto& p : s.peaks[c])
      y << YAML::Flow << YAML::BeginMap << YAML::Key << "frequency_hz" << YAML::Value << p.frequency << YAML::Key
        << "density" << YAML::Value << p.density << YAML::EndMap;
    y << YAML::EndSeq;
  }
  y << YAML::EndMap << YAML::EndMap;
  files.write_text("spectrum.yaml", std::string(y.c_str()) + "\n");
  files.commit();
  if (!common.quiet) {
    std::printf("spectrum: %ld samples at %.6g Hz, resolution %.4g Hz (padded)\n", static_cast<long>(s.samples),
                1.0 / s.dt, s.resolution);
    for (int c = 0; c < nc; ++c) {
      std::printf("  %-24s", s.columns[c].c_str());
      for (size_t k = 0; k < s.peaks[c].size() && k < 3; ++k) std::printf(" %.4g Hz", s.peaks[c][k].frequency);
      std::printf("\n");
    }
    std::printf("wrote %s/spectrum.csv, spectrum.yaml\n", common.output_dir.c_str());
  }
  return 0;
}

}  // namespace brvean
