// The shipped configs: each loads, and the bridges match their references.
#include <gtest/gtest.h>

#include <filesystem>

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

// Every shipped config run as shipped, and its outputs against the golden
// digest: golden_test.cpp.

}  // namespace
}  // namespace brvean
