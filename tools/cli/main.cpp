// brvean command line: subcommands, common options, exit status (docs/user_guide.md).
// 0 success, 1 a run that failed, 2 bad input. Errors are one line on stderr.
#include <CLI/CLI.hpp>
#include <yaml-cpp/yaml.h>

#include <iostream>
#include <string>

#include "brvean/calibration.h"
#include "brvean/errors.h"
#include "cli/commands.h"
#include "parallel/distributed.h"
#include "io/output_set.h"
#include "cli/process_memory.h"

namespace {

void AddCommon(CLI::App* cmd, brvean::CommonOptions* common, const std::string& positional) {
  cmd->add_option(positional, common->config, positional == "CSV" ? "time-history CSV file"
                                                                  : "YAML config file")
      ->required();
  cmd->add_option("-o,--output", common->output_dir, "output directory (created if missing)")
      ->capture_default_str();
  cmd->add_option("--set", common->overrides,
                  "override one config value, PATH=VALUE (repeatable), e.g. vehicles[0].speed=20");
  cmd->add_flag("-q,--quiet", common->quiet, "print nothing but errors");
}

}  // namespace

int main(int argc, char** argv) {
  brvean::KeepFreedMemory();
  brvean::RanksSession ranks(&argc, &argv);  // MPI, when started by mpirun
  const bool first_rank = brvean::CurrentRanks().rank == 0;
  brvean::QuietCeresLogging();  // brvean reports rank deficiency and failures itself
  brvean::InstallOutputSignalHandlers();
  CLI::App app{"brvean: bridge-vehicle interaction analysis (forward simulation, calibration, "
               "axle-force identification)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "brvean " BRVEAN_VERSION);

  brvean::CommonOptions common;
  brvean::ModesOptions modes_opt;
  brvean::InfluenceOptions influence_opt;
  brvean::SpectrumCommandOptions spectrum_opt;
  std::vector<std::string> sweep_vary;
  int jobs = 0;
  brvean::BatchOptions batch_opt;

  auto* simulate = app.add_subcommand("simulate", "forward bridge-vehicle run");
  AddCommon(simulate, &common, "CONFIG");
  auto* modes = app.add_subcommand("modes", "natural frequencies and mode shapes of the bridge");
  AddCommon(modes, &common, "CONFIG");
  modes->add_option("--count", modes_opt.count, "number of modes")->capture_default_str();
  auto* influence = app.add_subcommand(
      "influence", "static response of every output as the first vehicle's axle loads move across");
  AddCommon(influence, &common, "CONFIG");
  influence->add_flag("--unit", influence_opt.unit,
                      "a unit point load along the first vehicle's centreline instead");
  influence->add_option("--step", influence_opt.step, "distance between load positions, m")
      ->capture_default_str();
  auto* spectrum = app.add_subcommand("spectrum", "FFT auto-spectrum of time-history columns");
  AddCommon(spectrum, &common, "CSV");
  spectrum->add_option("--column", spectrum_opt.columns, "column to analyse (repeatable; default all)");
  spectrum->add_option("--window", spectrum_opt.window, "hann | none")
      ->check(CLI::IsMember({"hann", "none"}))->capture_default_str();
  spectrum->add_option("--detrend", spectrum_opt.detrend, "linear | mean | none")
      ->check(CLI::IsMember({"linear", "mean", "none"}))->capture_default_str();
  spectrum->add_option("--pad", spectrum_opt.pad, "zero-padding factor (FFT length >= pad * samples)")
      ->check(CLI::Range(1, 64))->capture_default_str();
  spectrum->add_option("--peaks", spectrum_opt.peaks, "peaks to report per column")
      ->check(CLI::Range(1, 100))->capture_default_str();
  spectrum->add_option("--fmin", spectrum_opt.f_min, "lowest peak frequency, Hz");
  spectrum->add_option("--fmax", spectrum_opt.f_max, "highest frequency written, Hz");
  auto* calibrate = app.add_subcommand("calibrate", "fit the model to measured records");
  AddCommon(calibrate, &common, "CONFIG");
  auto* identify = app.add_subcommand("identify", "identify moving axle forces from records");
  AddCommon(identify, &common, "CONFIG");
  auto* sweep = app.add_subcommand("sweep", "parametric study over config values");
  AddCommon(sweep, &common, "CONFIG");
  sweep->add_option("--vary", sweep_vary, "PATH=LO:HI:N (repeatable, cartesian)");
  sweep->add_option("-j,--jobs", jobs, "parallel runs (default: all cores)")->check(CLI::NonNegativeNumber);
  auto* wim = app.add_subcommand("wim", "weigh-in-motion on a continuous record (section wim)");
  AddCommon(wim, &common, "CONFIG");
  brvean::WimOptions wim_opt;
  wim->add_flag("--follow", wim_opt.follow,
                "the record is still being written (or measured.file: - reads standard input): vehicles.csv grows "
                "as vehicles are found");
  wim->add_option("--idle", wim_opt.idle, "with --follow: stop when the record has not grown for this many s (0: never)")
      ->check(CLI::Range(0.0, 1e6));
  auto* plan = app.add_subcommand("plan", "expected accuracy of a sensor layout before the field test (section plan)");
  AddCommon(plan, &common, "CONFIG");
  auto* batch = app.add_subcommand("batch", "identify or calibrate every record of a manifest");
  batch->add_option("MANIFEST", batch_opt.manifest, "CSV: a 'record' column, optional id, speed, entry_time, config paths")
      ->required();
  AddCommon(batch, &common, "CONFIG");
  batch->add_option("--command", batch_opt.command, "identify | calibrate")
      ->check(CLI::IsMember({"identify", "calibrate"}))->capture_default_str();
  batch->add_option("-j,--jobs", batch_opt.jobs, "parallel records per process (default: all cores)")->check(CLI::NonNegativeNumber);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    if (first_rank) std::cerr << "brvean: error: " << brvean::OneLine(e.what()) << " (see brvean --help)\n";
    return 2;
  }

  if (brvean::CurrentRanks().size > 1 && !*sweep && !*batch && !*wim) {
    if (first_rank)
      std::cerr << "brvean: error: only sweep, batch and wim split their work over MPI processes; run "
                << app.get_subcommands().front()->get_name() << " without mpirun (or with -n 1)\n";
    return 2;
  }
  try {
    if (*modes) return brvean::RunModes(common, modes_opt);
    if (*influence) return brvean::RunInfluence(common, influence_opt);
    if (*simulate) return brvean::RunSimulate(common);
    if (*spectrum) return brvean::RunSpectrum(common, spectrum_opt);
    if (*calibrate) return brvean::RunCalibrate(common);
    if (*identify) return brvean::RunIdentify(common);
    if (*sweep) return brvean::RunSweep(common, sweep_vary, jobs);
    if (*batch) return brvean::RunBatch(common, batch_opt);
    if (*wim) return brvean::RunWim(common, wim_opt);
    if (*plan) return brvean::RunPlan(common);
  } catch (const brvean::PeerFailed& e) {
    return e.status;  // the failing process printed the error
  } catch (const brvean::InputError& e) {
    std::cerr << "brvean: error: " << brvean::OneLine(e.what()) << "\n";
    return 2;
  } catch (const YAML::Exception& e) {
    std::cerr << "brvean: error: " << common.config << ": " << brvean::OneLine(e.what()) << "\n";
    return 2;
  } catch (const brvean::RunError& e) {
    std::cerr << "brvean: error: " << brvean::OneLine(e.what()) << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "brvean: internal error: " << brvean::OneLine(e.what()) << "\n";
    return 1;
  }
  return 2;
}
