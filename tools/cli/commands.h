// The brvean subcommands, each a function from parsed options to an exit
// status. main.cpp owns the command line; these own the work and the files.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace brvean {

struct CommonOptions {
  std::string config;
  std::string output_dir = "out";
  std::vector<std::string> overrides;  // --set PATH=VALUE
  bool quiet = false;
  // sweep and batch: called (under a lock, from any of the worker threads)
  // each time a run or row is done, with the number done (a resumed run's
  // earlier ones included) and the total; wim: after each chunk of the
  // record, with its bytes read and its size (0, 0 for standard input or
  // --follow). The Python module's `progress`.
  std::function<void(size_t done, size_t total)> progress;
};

struct ModesOptions {
  int count = 10;
};
struct InfluenceOptions {
  bool unit = false;
  double step = 0.05;  // m between load positions
};

struct SpectrumCommandOptions {
  std::vector<std::string> columns;  // default: every column but time and front_x:*
  std::string window = "hann";       // hann | none
  std::string detrend = "linear";    // linear | mean | none
  int pad = 4;
  int peaks = 5;
  double f_min = 0.0;  // Hz; 0: two bins of the unpadded record
  double f_max = 0.0;  // Hz; 0: Nyquist
};

struct BatchOptions {
  std::string manifest;
  std::string command = "identify";  // identify | calibrate
  int jobs = 0;                      // threads per process; 0: all cores
};

int RunSimulate(const CommonOptions& common);
int RunBatch(const CommonOptions& common, const BatchOptions& options);
// --follow: the record is still being written (or measured.file is "-",
// standard input): read as it grows, vehicles.csv written in place row by
// row; the run ends when nothing new came for `idle` s (0: at the end of
// standard input, or when stopped).
struct WimOptions {
  bool follow = false;
  double idle = 0.0;
};
int RunWim(const CommonOptions& common, const WimOptions& options = {});
int RunCalibrate(const CommonOptions& common);
int RunIdentify(const CommonOptions& common);
int RunSweep(const CommonOptions& common, const std::vector<std::string>& vary, int jobs);
// brvean plan: the expected errors of a sensor layout (section plan).
int RunPlan(const CommonOptions& common);
int RunSpectrum(const CommonOptions& common, const SpectrumCommandOptions& options);
int RunModes(const CommonOptions& common, const ModesOptions& options);
int RunInfluence(const CommonOptions& common, const InfluenceOptions& options);

// A message as one line (line breaks as spaces, trailing spaces dropped): the
// CLI's error line, a batch.csv cell.
std::string OneLine(std::string s);

}  // namespace brvean
