// The shipped configs: each loads, and the bridges match their references.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "brvean/bridge_model.h"
#include "brvean/natural_modes.h"
#include "config/config_loader.h"

namespace brvean {
namespace {

std::string ConfigPath(const std::string& name) {
  return std::string(BRVEAN_SOURCE_DIR) + "/configs/" + name;
}

NaturalModes Modes(const std::string& name, int count) {
  const Config c = LoadConfig(ConfigPath(name), {});
  const auto model = BuildBridgeModel(c.bridge, RequiredMeshLinesX(c.outputs));
  return SolveNaturalModes(*model, count);
}

TEST(ShippedConfigs, EveryConfigLoads) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(BRVEAN_SOURCE_DIR) + "/configs")) {
    if (entry.path().extension() != ".yaml") continue;
    EXPECT_NO_THROW(LoadConfig(entry.path().string(), {})) << entry.path();
    ++count;
  }
  EXPECT_GE(count, 8);
}

// Ma Tau Wai: the dataset is tuned to the measured ambient fundamental
// frequency 4.5 Hz (seed paper section 7, Chan et al. 1998): +-2%. Its first
// torsion mode must be found and lie above the first bending mode.
TEST(ShippedConfigs, MaTauWaiFundamentalFrequency) {
  const NaturalModes m = Modes("ma_tau_wai.yaml", 6);
  EXPECT_EQ(m.labels[0].kind, "bending");
  EXPECT_EQ(m.labels[0].half_waves, 1);
  EXPECT_NEAR(m.frequencies_hz()(0), 4.5, 0.02 * 4.5);
  int torsion = -1;
  for (int k = 0; k < m.omega.size() && torsion < 0; ++k)
    if (m.labels[k].kind == "torsion") torsion = k;
  ASSERT_GE(torsion, 1);
  EXPECT_GT(m.frequencies_hz()(torsion), m.frequencies_hz()(0));
}

// Table 1: the slab-on-girder equivalents have the beam's m and EI by
// construction, so their f1 differs from Eq. (31) only by what beam theory
// leaves out (shear deformation of girders and deck, shear lag, rotary
// inertia) and discretisation: about 1%; we require 3%.
TEST(ShippedConfigs, Table1SlabOnGirderAgreesWithBeam) {
  for (const std::string span : {"10", "20", "30"}) {
    const double beam = Modes("table1_" + span + "m_beam.yaml", 2).frequencies_hz()(0);
    const NaturalModes slab = Modes("table1_" + span + "m_slab.yaml", 2);
    EXPECT_EQ(slab.labels[0].kind, "bending");
    EXPECT_NEAR(slab.frequencies_hz()(0) / beam, 1.0, 0.03) << span << " m";
    EXPECT_LT(slab.frequencies_hz()(0), beam * 1.001) << "extra flexibility lowers f1";
  }
}

// Every shipped config runs as shipped through the executable, with the
// command it is written for (a `calibration:` section -> calibrate, an
// `identification:` section -> identify, otherwise simulate): exit 0, the
// SPEC output files present, no NaN or inf in them. All run in full (the
// longest, the Ma Tau Wai calibration, takes ~20 s).
TEST(ShippedConfigs, EveryConfigRunsAsShipped) {
  namespace fs = std::filesystem;
  const fs::path work = fs::temp_directory_path() / ("brvean_shipped_" + std::to_string(::getpid()));
  fs::remove_all(work);
  // A non-finite number as a CSV cell or a YAML value (forces.csv is NaN off
  // the span by design, SPEC.md, and is checked for finite values on it).
  const std::regex not_finite("(^|,|: |\\[|, )[-+]?\\.?(nan|inf)(,|\\]|\n|$)", std::regex::icase);
  int count = 0;
  for (const auto& entry : fs::directory_iterator(std::string(BRVEAN_SOURCE_DIR) + "/configs")) {
    if (entry.path().extension() != ".yaml") continue;
    std::ifstream in(entry.path());
    std::stringstream text;
    text << in.rdbuf();
    const std::string yaml = text.str();
    std::string command = "simulate";
    std::vector<std::string> files = {"response.csv", "wheel_forces.csv", "vehicle_response.csv", "summary.yaml"};
    if (yaml.find("\ncalibration:") != std::string::npos) {
      command = "calibrate";
      files = {"calibrated.yaml", "calibration.yaml", "fit.csv", "wheel_forces.csv"};
    } else if (yaml.find("\nidentification:") != std::string::npos) {
      command = "identify";
      files = {"forces.csv", "identification.yaml", "fit.csv"};
    }
    const fs::path out = work / entry.path().stem();
    const std::string cmd = std::string(BRVEAN_EXE) + " " + command + " " + entry.path().string() + " -q -o " +
                            out.string() + " 2>" + (work / "stderr").string();
    fs::create_directories(work);
    const int raw = std::system(cmd.c_str());
    std::ifstream err_in(work / "stderr");
    std::stringstream err;
    err << err_in.rdbuf();
    EXPECT_EQ(WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, 0) << entry.path() << ": " << err.str();
    for (const auto& f : files) {
      std::ifstream result(out / f);
      std::stringstream body;
      body << result.rdbuf();
      EXPECT_GT(body.str().size(), 20u) << entry.path() << ": " << f;
      if (f == "forces.csv") {
        int finite_rows = 0;
        std::string line;
        for (std::istringstream rows(body.str()); std::getline(rows, line);)
          finite_rows += line.find("nan") == std::string::npos;
        EXPECT_GT(finite_rows, 100) << "forces while the axles are on the span";
      } else {
        EXPECT_FALSE(std::regex_search(body.str(), not_finite)) << entry.path() << ": " << f;
      }
    }
    ++count;
  }
  EXPECT_GE(count, 13);
  fs::remove_all(work);
}

}  // namespace
}  // namespace brvean
