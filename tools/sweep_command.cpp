// brvean sweep: cartesian parameter studies in parallel threads (SPEC.md).
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <thread>

#include "brvean/errors.h"
#include "brvean/interaction_solver.h"
#include "brvean/thread_pool.h"
#include "commands.h"
#include "config/config_loader.h"
#include "output_set.h"

namespace brvean {
namespace {

struct Axis {
  std::string path;
  std::vector<double> values;
};

Axis ParseVary(const std::string& spec) {
  const size_t eq = spec.find('=');
  if (eq == std::string::npos || eq == 0) throw InputError("--vary '" + spec + "': expected PATH=LO:HI:N");
  Axis a;
  a.path = spec.substr(0, eq);
  const std::string range = spec.substr(eq + 1);
  double lo = 0, hi = 0;
  long n = 0;
  char tail = 0;
  if (std::sscanf(range.c_str(), "%lf:%lf:%ld%c", &lo, &hi, &n, &tail) != 3 || n < 1 || !std::isfinite(lo) ||
      !std::isfinite(hi))
    throw InputError("--vary " + a.path + ": expected LO:HI:N with N >= 1, got '" + range + "'");
  if (n > 100000) throw InputError("--vary " + a.path + ": N is too large");
  for (long k = 0; k < n; ++k) a.values.push_back(n == 1 ? lo : lo + (hi - lo) * k / (n - 1));
  return a;
}

std::string Number17(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

double Percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const double pos = p * (v.size() - 1);
  const size_t i = static_cast<size_t>(pos);
  return i + 1 < v.size() ? v[i] + (pos - i) * (v[i + 1] - v[i]) : v.back();
}

}  // namespace

int RunSweep(const CommonOptions& common, const std::vector<std::string>& vary, int jobs) {
  const auto start = std::chrono::steady_clock::now();
  if (vary.empty()) throw InputError("sweep: give at least one --vary PATH=LO:HI:N");
  ConfigDocument doc = LoadConfigDocument(common.config);
  for (const auto& o : common.overrides) ApplyOverride(&doc, o);
  std::vector<Axis> axes;
  for (const auto& v : vary) axes.push_back(ParseVary(v));
  size_t total = 1;
  for (const auto& a : axes) total *= a.values.size();
  if (total > 1000000) throw InputError("sweep: more than a million runs");

  // Every run's config, validated before anything runs (bad input -> exit 2).
  std::vector<Config> configs;
  std::vector<std::vector<double>> values;
  for (size_t r = 0; r < total; ++r) {
    size_t rest = r;
    std::vector<double> v(axes.size());
    ConfigDocument d = doc;
    d.root.reset(YAML::Clone(doc.root));  // reset: operator= would make doc.root alias the clone
    for (size_t i = axes.size(); i-- > 0;) {  // last axis fastest
      v[i] = axes[i].values[rest % axes[i].values.size()];
      rest /= axes[i].values.size();
    }
    for (size_t i = 0; i < axes.size(); ++i) ApplyOverride(&d, axes[i].path + "=" + Number17(v[i]), "--vary");
    configs.push_back(ParseConfig(d));
    values.push_back(v);
  }
  // Runs with one bridge preparation (PreparationKey: nothing varied of the
  // bridge, its outputs or the modes) share it.
  bool share = true;
  const std::string key = PreparationKey(configs[0]);
  for (size_t r = 1; r < total && share; ++r) share = PreparationKey(configs[r]) == key;
  std::shared_ptr<const PreparedBridge> prepared = share ? PrepareBridge(configs[0]) : nullptr;

  OutputSet files(common.output_dir);
  const int threads = jobs > 0 ? jobs : HardwareThreads();
  // Per run only what the tables need (peak and static peak per output), so
  // that memory stays flat however many runs there are.
  std::vector<std::vector<OutputPeaks>> results(total);
  std::vector<std::string> cols;
  size_t done = 0;
  std::mutex mutex;
  const bool tty = isatty(fileno(stderr));
  auto progress = [&](bool final_line) {
    if (common.quiet) return;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const size_t d = done;
    const double rate = d / std::max(elapsed, 1e-9);
    const int width = 30, filled = static_cast<int>(width * d / total);
    std::fprintf(stderr, "%ssweep: [%s%s] %zu/%zu  %.2f runs/s  %.0f s left%s", tty ? "\r" : "",
                 std::string(filled, '#').c_str(), std::string(width - filled, ' ').c_str(), d, total, rate,
                 rate > 0 ? (total - d) / rate : 0.0, (tty && !final_line) ? "" : "\n");
    std::fflush(stderr);
  };
  ParallelFor(total, threads, [&](size_t i) {
    try {
      const SimulationResult run = Simulate(configs[i], prepared.get());
      for (Eigen::Index o = 0; o < run.outputs.cols(); ++o) results[i].push_back(PeaksOf(run, static_cast<int>(o)));
      if (i == 0) cols = run.output_columns;
    } catch (const std::exception& e) {
      std::string what;
      for (size_t a = 0; a < axes.size(); ++a) what += (a ? ", " : "") + axes[a].path + "=" + Number17(values[i][a]);
      throw RunError("sweep run (" + what + ") failed: " + e.what());
    }
    std::lock_guard<std::mutex> lock(mutex);
    const size_t d = ++done;
    if (tty || d == total || d % std::max<size_t>(1, total / 10) == 0) progress(d == total);
  });

  // sweep.csv: one row a run, cartesian order.
  std::vector<std::string> header;
  for (const auto& a : axes) header.push_back(a.path);
  for (const auto& c : cols) {
    header.push_back("peak:" + c);
    header.push_back("static_peak:" + c);
    header.push_back("dynamic_amplification:" + c);
  }
  Matrix table(static_cast<int>(total), static_cast<int>(header.size()));
  std::vector<std::vector<double>> daf(total, std::vector<double>(cols.size()));
  for (size_t r = 0; r < total; ++r) {
    int k = 0;
    for (double v : values[r]) table(r, k++) = v;
    for (size_t o = 0; o < cols.size(); ++o) {
      const OutputPeaks& p = results[r][o];
      table(r, k++) = p.peak;
      table(r, k++) = p.static_peak;
      table(r, k++) = daf[r][o] = p.amplification();
    }
  }
  files.write_csv("sweep.csv", header, table);

  // sweep.yaml: statistics of the dynamic amplification across the seed axis
  // (a varied path ending in "seed"), per combination of the other axes.
  int seed_axis = -1;
  for (size_t a = 0; a < axes.size(); ++a)
    if (axes[a].path.size() >= 4 && axes[a].path.compare(axes[a].path.size() - 4, 4, "seed") == 0) seed_axis = static_cast<int>(a);
  std::map<std::vector<double>, std::vector<size_t>> groups;
  for (size_t r = 0; r < total; ++r) {
    std::vector<double> key;
    for (size_t a = 0; a < axes.size(); ++a)
      if (static_cast<int>(a) != seed_axis) key.push_back(values[r][a]);
    groups[key].push_back(r);
  }
  YAML::Emitter y;
  y.SetDoublePrecision(10);
  y << YAML::BeginMap;
  y << YAML::Key << "config" << YAML::Value << common.config;
  y << YAML::Key << "runs" << YAML::Value << static_cast<long long>(total);
  y << YAML::Key << "threads" << YAML::Value << threads;
  y << YAML::Key << "varied" << YAML::Value << YAML::BeginSeq;
  for (const auto& a : axes)
    y << YAML::Flow << YAML::BeginMap << YAML::Key << "path" << YAML::Value << a.path << YAML::Key << "values"
      << YAML::Value << YAML::Flow << a.values << YAML::EndMap;
  y << YAML::EndSeq;
  y << YAML::Key << "statistics_over" << YAML::Value << (seed_axis >= 0 ? axes[seed_axis].path : std::string("(no seed axis: one run per group)"));
  y << YAML::Key << "dynamic_amplification" << YAML::Value << YAML::BeginSeq;
  for (const auto& [key, members] : groups) {
    y << YAML::BeginMap;
    size_t ki = 0;
    for (size_t a = 0; a < axes.size(); ++a)
      if (static_cast<int>(a) != seed_axis) y << YAML::Key << axes[a].path << YAML::Value << key[ki++];
    for (size_t o = 0; o < cols.size(); ++o) {
      std::vector<double> v;
      for (size_t r : members) v.push_back(daf[r][o]);
      double mean = 0, var = 0;
      for (double x : v) mean += x / v.size();
      for (double x : v) var += (x - mean) * (x - mean) / std::max<size_t>(1, v.size() - 1);
      y << YAML::Key << cols[o] << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "mean"
        << YAML::Value << mean << YAML::Key << "std" << YAML::Value << std::sqrt(var) << YAML::Key << "p95"
        << YAML::Value << Percentile(v, 0.95) << YAML::Key << "max" << YAML::Value
        << *std::max_element(v.begin(), v.end()) << YAML::EndMap;
    }
    y << YAML::EndMap;
  }
  y << YAML::EndSeq;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  y << YAML::Key << "wall_time_s" << YAML::Value << wall;
  y << YAML::EndMap;
  files.write_text("sweep.yaml", std::string(y.c_str()) + "\n");
  files.commit();
  if (!common.quiet)
    std::printf("sweep: %zu runs on %d threads in %.2f s -> %s/sweep.csv, sweep.yaml\n", total, threads, wall,
                common.output_dir.c_str());
  return 0;
}

}  // namespace brvean
