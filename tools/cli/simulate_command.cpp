// brvean simulate: the coupled crossing, written as docs/user_guide.md describes.
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "brvean/errors.h"
#include "brvean/interaction_solver.h"
#include "cli/commands.h"
#include "config/config_loader.h"
#include "io/output_set.h"

namespace brvean {
namespace {

Matrix WithTime(const std::vector<double>& time, const Matrix& a, const Matrix* b = nullptr) {
  const int extra = b ? static_cast<int>(b->cols()) : 0;
  Matrix m(static_cast<int>(time.size()), 1 + extra + a.cols());
  m.col(0) = Eigen::Map<const Vector>(time.data(), time.size());
  if (b) m.middleCols(1, extra) = *b;
  m.rightCols(a.cols()) = a;
  return m;
}

std::vector<std::string> Header(const std::vector<std::string>& a, const std::vector<std::string>& b = {}) {
  std::vector<std::string> h = {"time"};
  h.insert(h.end(), b.begin(), b.end());
  h.insert(h.end(), a.begin(), a.end());
  return h;
}

}  // namespace

void WriteSimulation(const Config& config, const SimulationResult& r, double wall, OutputSet* files) {
  std::vector<std::string> front;
  for (size_t v = 0; v < config.vehicles.size(); ++v) front.push_back("front_x:" + std::to_string(v));
  files->write_csv("response.csv", Header(r.output_columns, front), WithTime(r.time, r.outputs, &r.front_x));
  Matrix forces(r.wheel_forces.rows(), r.wheel_forces.cols() + r.axle_forces.cols());
  forces << r.wheel_forces, r.axle_forces;
  std::vector<std::string> fcols = r.wheel_columns;
  fcols.insert(fcols.end(), r.axle_columns.begin(), r.axle_columns.end());
  files->write_csv("wheel_forces.csv", Header(fcols), WithTime(r.time, forces));
  files->write_csv("vehicle_response.csv", Header(r.vehicle_columns), WithTime(r.time, r.vehicle_response));
  if (!r.envelopes.empty()) {
    const Envelopes& e = r.envelopes;
    const std::vector<const std::vector<double>*> cols = {&e.x,        &e.moment_max,     &e.moment_min,    &e.shear_max,
                                                          &e.shear_min, &e.deflection_max, &e.deflection_min};
    Matrix m(static_cast<Eigen::Index>(e.x.size()), static_cast<Eigen::Index>(cols.size()));
    for (size_t c = 0; c < cols.size(); ++c)
      m.col(static_cast<Eigen::Index>(c)) = Eigen::Map<const Vector>(cols[c]->data(), static_cast<Eigen::Index>(e.x.size()));
    files->write_csv("envelopes.csv",
                     {"x", "moment_max", "moment_min", "shear_max", "shear_min", "deflection_max", "deflection_min"}, m);
  }

  YAML::Emitter y;
  y.SetDoublePrecision(10);
  y << YAML::BeginMap;
  y << YAML::Key << "title" << YAML::Value << config.title;
  y << YAML::Key << "method" << YAML::Value
    << (config.analysis.method == SolverMethod::kFull ? "full" : "modal");
  y << YAML::Key << "dofs" << YAML::Value << r.dofs;
  if (r.modes_used) y << YAML::Key << "modes" << YAML::Value << r.modes_used;
  y << YAML::Key << "time_step" << YAML::Value << config.analysis.time_step;
  y << YAML::Key << "steps" << YAML::Value << static_cast<int>(r.time.size()) - 1;
  y << YAML::Key << "duration" << YAML::Value << r.time.back();
  y << YAML::Key << "natural_frequencies_hz" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (int k = 0; k < r.natural_frequencies_hz.size(); ++k) y << r.natural_frequencies_hz(k);
  y << YAML::EndSeq;
  y << YAML::Key << "rayleigh_fundamental_hz" << YAML::Value << YAML::BeginMap << YAML::Key
    << "loaded" << YAML::Value << r.rayleigh_loaded_hz << YAML::Key << "unloaded" << YAML::Value
    << r.rayleigh_unloaded_hz << YAML::Key << "note" << YAML::Value
    << "Eq. (32), self-weight plus vehicle 0's static wheel loads with its axles centred at midspan"
    << YAML::EndMap;
  y << YAML::Key << "coupling" << YAML::Value << YAML::BeginMap << YAML::Key << "tolerance"
    << YAML::Value << config.analysis.coupling_tolerance << YAML::Key << "iterations_mean"
    << YAML::Value << r.mean_iterations << YAML::Key << "iterations_max" << YAML::Value
    << r.max_iterations << YAML::Key << "airborne_wheel_steps" << YAML::Value
    << static_cast<long long>(r.airborne_wheel_steps) << YAML::EndMap;
  y << YAML::Key << "outputs" << YAML::Value << YAML::BeginMap;
  for (size_t o = 0; o < r.output_columns.size(); ++o) {
    const auto col = r.outputs.col(static_cast<int>(o));
    Eigen::Index imax = 0, imin = 0;
    const double mx = col.maxCoeff(&imax), mn = col.minCoeff(&imin);
    const OutputPeaks peaks = PeaksOf(r, static_cast<int>(o));
    y << YAML::Key << r.output_columns[o] << YAML::Value << YAML::BeginMap;
    y << YAML::Key << "max" << YAML::Value << mx << YAML::Key << "min" << YAML::Value << mn;
    y << YAML::Key << "time_of_max" << YAML::Value << r.time[imax];
    y << YAML::Key << "time_of_min" << YAML::Value << r.time[imin];
    y << YAML::Key << "static_peak" << YAML::Value << peaks.static_peak;
    // An acceleration has no static part: no amplification either.
    if (peaks.static_peak != 0 || r.output_columns[o].rfind("acceleration:", 0) != 0)
      y << YAML::Key << "dynamic_amplification" << YAML::Value << peaks.amplification();
    y << YAML::EndMap;
  }
  y << YAML::EndMap;
  if (!r.warnings.empty()) y << YAML::Key << "warnings" << YAML::Value << r.warnings;
  y << YAML::Key << "wall_time_s" << YAML::Value << wall;
  y << YAML::Key << "setup_time_s" << YAML::Value << r.setup_seconds;
  y << YAML::Key << "time_loop_s" << YAML::Value << r.loop_seconds;
  y << YAML::EndMap;
  files->write_text("summary.yaml", std::string(y.c_str()) + "\n");
}

int RunSimulate(const CommonOptions& common) {
  const auto start = std::chrono::steady_clock::now();
  const Config config = LoadConfig(common.config, common.overrides);
  OutputSet files(common.output_dir);
  const SimulationResult r = Simulate(config);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  WriteSimulation(config, r, wall, &files);
  files.commit();
  for (const auto& w : r.warnings) std::fprintf(stderr, "brvean: warning: %s\n", w.c_str());
  if (!common.quiet) {
    std::printf("simulate: %zu steps of %g s, %s, %d dofs%s\n", r.time.size() - 1,
                config.analysis.time_step,
                config.analysis.method == SolverMethod::kFull ? "full" : "modal", r.dofs,
                r.modes_used ? (", " + std::to_string(r.modes_used) + " modes").c_str() : "");
    std::printf("  coupling iterations mean %.2f max %d; airborne wheel-steps %ld\n",
                r.mean_iterations, r.max_iterations, r.airborne_wheel_steps);
    // The peak of the sign of the static peak (a hogging moment's is negative), as in summary.yaml.
    for (size_t o = 0; o < r.output_columns.size(); ++o) {
      const OutputPeaks peaks = PeaksOf(r, static_cast<int>(o));
      if (peaks.static_peak == 0)
        std::printf("  %-24s max |value| %.6g\n", r.output_columns[o].c_str(),
                    r.outputs.col(static_cast<int>(o)).cwiseAbs().maxCoeff());
      else
        std::printf("  %-24s peak %.6g  static %.6g  DAF %.4f\n", r.output_columns[o].c_str(), peaks.peak,
                    peaks.static_peak, peaks.amplification());
    }
    std::printf("wrote %s/response.csv, wheel_forces.csv, vehicle_response.csv, %ssummary.yaml (%.2f s)\n",
                common.output_dir.c_str(), r.envelopes.empty() ? "" : "envelopes.csv, ", wall);
  }
  return 0;
}

}  // namespace brvean
