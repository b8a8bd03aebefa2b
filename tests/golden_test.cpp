// Golden outputs (the regression net, see golden_digest.h), through the
// executable a user runs:
//  - ShippedConfig/*: every config in configs/ run as shipped with the
//    command it is written for (a `calibration:` section -> calibrate, an
//    `identification:` section -> identify, `wim:` -> wim, `plan:` -> plan,
//    otherwise simulate): exit 0, every
//    documented output file written, no NaN or inf in them (forces.csv is NaN off
//    the span by design), and their digest equal to the stored one;
//  - GoldenCase/*: the other commands and models on shipped data (modes,
//    influence, spectrum, sweep, Moses, the smooth prior, the modal method)
//    and the configs in tests/golden/configs (moving forces, a sprung mass on
//    a profile, two trucks on a knot road, ISO 8608).
// The library-level goldens (benchmark identification, road sensitivities)
// are in golden_library_test.cpp.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "golden_digest.h"
#include "test_files.h"

namespace fs = std::filesystem;

namespace brvean_test {
namespace {

const std::string kSource = BRVEAN_SOURCE_DIR;

// Keys of YAML outputs that are not results: timings, paths, Ceres' wording.
const std::vector<std::string> kSkip = {"wall_time_s", "setup_time_s", "time_loop_s", "time_s",   "record",
                                        "config",      "threads",      "file",        "termination", "source", "runs_resumed", "reference"};

struct Case {
  std::string name;
  std::string command;  // simulate | calibrate | identify | modes | influence | spectrum | sweep
  std::string input;    // relative to the source tree
  std::string args;     // further command-line arguments
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

// The files each command writes (docs/user_guide.md), digested in this order.
std::vector<std::string> FilesOf(const std::string& command) {
  if (command == "simulate") return {"response.csv", "wheel_forces.csv", "vehicle_response.csv", "summary.yaml"};
  if (command == "calibrate") return {"calibration.yaml", "fit.csv", "wheel_forces.csv", "calibrated.yaml"};
  if (command == "identify") return {"forces.csv", "identification.yaml", "fit.csv"};
  if (command == "modes") return {"modes.yaml", "mode_shapes.csv"};
  if (command == "influence") return {"influence.csv"};
  if (command == "spectrum") return {"spectrum.csv", "spectrum.yaml"};
  if (command == "sweep") return {"sweep.csv", "sweep.yaml"};
  if (command == "wim") return {"vehicles.csv", "wim.yaml", "accuracy.yaml"};
  if (command == "plan") return {"plan.yaml", "plan_noise.csv", "plan_gauges.csv"};
  return {};
}

// Runs the case, checks its files and returns their digest.
Digest RunCase(const Case& c) {
  Digest digest;
  const fs::path work = fs::temp_directory_path() / ("brvean_golden_" + std::to_string(::getpid()) + "_" + c.name);
  fs::remove_all(work);
  fs::create_directories(work);
  const fs::path out = work / "out";
  const std::string cmd = std::string(BRVEAN_EXE) + " " + c.command + " " + kSource + "/" + c.input + " " + c.args +
                          " -q -o " + out.string() + " 2>" + (work / "stderr").string() + " </dev/null";
  const int raw = std::system(cmd.c_str());
  EXPECT_EQ(WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, 0) << cmd << ": " << Slurp(work / "stderr");
  // A non-finite number as a CSV cell or a YAML value.
  const std::regex not_finite("(^|,|: |\\[|, )[-+]?\\.?(nan|inf)(,|\\]|\n|$)", std::regex::icase);
  for (const std::string& f : FilesOf(c.command)) {
    const std::string body = Slurp(out / f);
    EXPECT_GT(body.size(), 20u) << c.name << ": " << f;
    if (body.size() <= 20) continue;
    if (f == "forces.csv") {
      int finite_rows = 0;
      std::string line;
      for (std::istringstream rows(body); std::getline(rows, line);) finite_rows += line.find("nan") == std::string::npos;
      EXPECT_GT(finite_rows, 100) << c.name << ": forces while the axles are on the span";
    } else {
      EXPECT_FALSE(std::regex_search(body, not_finite)) << c.name << ": " << f;
    }
    if (fs::path(f).extension() == ".csv")
      digest.add_csv((out / f).string(), f);
    else
      digest.add_yaml((out / f).string(), f, kSkip);
  }
  fs::remove_all(work);
  return digest;
}

class ShippedConfig : public ::testing::TestWithParam<std::string> {};

TEST_P(ShippedConfig, RunsAsShippedAndMatchesGolden) {
  const std::string name = GetParam();
  const std::string yaml = Slurp(kSource + "/configs/" + name + ".yaml");
  std::string command = "simulate";
  if (yaml.find("\ncalibration:") != std::string::npos) command = "calibrate";
  else if (yaml.find("\nidentification:") != std::string::npos) command = "identify";
  else if (yaml.find("\nwim:") != std::string::npos) command = "wim";
  else if (yaml.find("\nplan:") != std::string::npos) command = "plan";
  CheckGolden("shipped_" + name, RunCase({name, command, "configs/" + name + ".yaml", ""}));
}

std::vector<std::string> ShippedConfigs() {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(kSource + "/configs"))
    if (entry.path().extension() == ".yaml") names.push_back(entry.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

INSTANTIATE_TEST_SUITE_P(All, ShippedConfig, ::testing::ValuesIn(ShippedConfigs()),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

TEST(ShippedConfig, AtLeastThirteen) { EXPECT_GE(ShippedConfigs().size(), 13u); }

class GoldenCase : public ::testing::TestWithParam<Case> {};

TEST_P(GoldenCase, MatchesGolden) { CheckGolden("case_" + GetParam().name, RunCase(GetParam())); }

const std::vector<Case> kCases = {
    {"ma_tau_wai_modal", "simulate", "configs/ma_tau_wai.yaml", "--set analysis.method=modal"},
    {"ma_tau_wai_modes", "modes", "configs/ma_tau_wai.yaml", "--count 10"},
    {"ma_tau_wai_influence", "influence", "configs/ma_tau_wai.yaml", ""},
    {"ma_tau_wai_influence_unit", "influence", "configs/ma_tau_wai.yaml", "--unit --step 0.1"},
    {"ma_tau_wai_moses", "identify", "configs/ma_tau_wai_identify.yaml", "--set identification.method=moses"},
    {"ma_tau_wai_smooth_prior", "identify", "configs/ma_tau_wai_identify.yaml",
     "--set identification.regularization.prior=smooth"},
    {"test3_spectrum", "spectrum", "datasets/ma_tau_wai/test3_synthetic.csv", "--fmax 30"},
    {"impact_sweep", "sweep", "configs/impact_study_20m.yaml",
     "--vary vehicles[0].speed=5:30:3 --vary road.roughness.seed=1:3:3"},
    {"beam_moving_forces", "simulate", "tests/golden/configs/beam_moving_forces.yaml", ""},
    {"beam_sprung_mass_profile", "simulate", "tests/golden/configs/beam_sprung_mass_profile.yaml", ""},
    {"slab_two_trucks_knots", "simulate", "tests/golden/configs/slab_two_trucks_knots.yaml", ""},
    {"slab_moving_force_iso", "simulate", "tests/golden/configs/slab_moving_force_iso.yaml", ""},
};

INSTANTIATE_TEST_SUITE_P(Cli, GoldenCase, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<Case>& p) { return p.param.name; });

}  // namespace
}  // namespace brvean_test
