// Makes a synthetic measured record (the "Test 3" dataset and test records):
// runs the forward model of CONFIG (with --set overrides, e.g. a finer mesh
// and time step and the true parameters), samples the listed channels at
// --rate, adds noise E_p * mean(|response|) * N(0,1) per channel (--noise E_p,
// --seed), and writes CSV `time,<channel>...` in strain or microstrain.
// It also writes the run's wheel_forces.csv next to the record (the true
// dynamic axle loads).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>

#include "brvean/errors.h"
#include "brvean/interaction_solver.h"
#include "brvean/synthetic_record.h"
#include "config/config_loader.h"
#include "io/output_set.h"

int main(int argc, char** argv) {
  CLI::App app{"make_record: synthetic measured records from the brvean forward model"};
  std::string config, output, wheel_output, units = "microstrain";
  std::vector<std::string> sets, channels;
  double rate = 1000, noise = 0.0;
  unsigned long long seed = 1;
  app.add_option("CONFIG", config)->required();
  app.add_option("-o,--output", output, "record CSV to write")->required();
  app.add_option("--wheel-forces", wheel_output, "also write the run's wheel forces here");
  app.add_option("--set", sets, "config override PATH=VALUE (repeatable)");
  app.add_option("--channel", channels, "output name to record (repeatable)")->required();
  app.add_option("--rate", rate, "sampling rate, Hz")->capture_default_str();
  app.add_option("--noise", noise, "E_p: noise std dev as a fraction of mean |response|")->capture_default_str();
  app.add_option("--seed", seed, "noise seed")->capture_default_str();
  app.add_option("--units", units, "strain | microstrain")->check(CLI::IsMember({"strain", "microstrain"}));
  CLI11_PARSE(app, argc, argv);
  try {
    const brvean::Config c = brvean::LoadConfig(config, sets);
    const brvean::SimulationResult run = brvean::Simulate(c);
    const brvean::MeasuredRecord r = brvean::MakeSyntheticRecord(run, channels, rate, noise, seed);
    const double factor = units == "microstrain" ? 1e6 : 1.0;
    std::vector<std::string> header = {"time"};
    header.insert(header.end(), channels.begin(), channels.end());
    brvean::Matrix table(static_cast<int>(r.time.size()), static_cast<int>(channels.size()) + 1);
    table.col(0) = Eigen::Map<const brvean::Vector>(r.time.data(), r.time.size());
    table.rightCols(channels.size()) = factor * r.values;
    const std::filesystem::path out(output);
    brvean::OutputSet files(out.parent_path().empty() ? "." : out.parent_path().string());
    files.write_csv(out.filename().string(), header, table);
    if (!wheel_output.empty()) {
      brvean::Matrix f(run.wheel_forces.rows(), 1 + run.wheel_forces.cols() + run.axle_forces.cols());
      f << Eigen::Map<const brvean::Vector>(run.time.data(), run.time.size()), run.wheel_forces, run.axle_forces;
      std::vector<std::string> h = {"time"};
      h.insert(h.end(), run.wheel_columns.begin(), run.wheel_columns.end());
      h.insert(h.end(), run.axle_columns.begin(), run.axle_columns.end());
      files.write_csv(std::filesystem::path(wheel_output).filename().string(), h, f);
    }
    files.commit();
    std::printf("make_record: %zu samples x %zu channels at %g Hz, noise %g, seed %llu -> %s\n", r.time.size(),
                channels.size(), rate, noise, seed, output.c_str());
  } catch (const brvean::InputError& e) {
    std::cerr << "make_record: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "make_record: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
