// The calibration section's setup, without running a calibration: the
// config factory's memory and the warnings about a profile basis.
#include <gtest/gtest.h>
#include <malloc.h>

#include "config/calibration_config.h"
#include "config/config_loader.h"

namespace brvean {
namespace {

// The factory substitutes into a fresh copy of the tree on every call.
// yaml-cpp's Node::operator= on a copied document rebinds the shared node to
// the clone and merges the clone's node memory into the long-lived document,
// so with `d.root = YAML::Clone(work.root)` every evaluation leaked a whole
// tree: a 480-knot profile fit grew ~0.5 GB per iteration until the machine
// (24 GB) killed it. Measured with glibc's in-use heap (mallinfo2) over 100
// factory calls of a 480-knot profile document: before the fix +67.75 MB,
// after it flat; asserted < 1 MB.
TEST(Calibration, FactoryDoesNotAccumulateMemory) {
  ConfigDocument doc =
      LoadConfigDocument(std::string(BRVEAN_SOURCE_DIR) + "/configs/ma_tau_wai_calibrate.yaml");
  ApplyOverride(&doc, "calibration.parameters=[{path: road.roughness, fit: profile, knots: 480}]");
  const double before = NumericValueAt(doc, "vehicles[0].tire_stiffness");
  const CalibrationSetup s = LoadCalibration(doc);
  std::vector<double> values(s.spec.parameters.size(), 0.001);
  s.factory(values);  // warm-up
  const size_t start = mallinfo2().uordblks;
  for (int k = 0; k < 100; ++k) {
    values[k] = 0.002;
    const Config c = s.factory(values);
    ASSERT_EQ(c.road.roughness.profile_elevation.size(), 480u);
  }
  const double grown_mb = (static_cast<double>(mallinfo2().uordblks) - static_cast<double>(start)) / 1e6;
  std::printf("factory: in-use heap after 100 calls %+.2f MB\n", grown_mb);
  EXPECT_LT(grown_mb, 1.0);
  EXPECT_EQ(NumericValueAt(doc, "vehicles[0].tire_stiffness"), before);
}

// calibrate warns about a coarse profile basis with a friction vehicle only
// (and about a profile fitted together with vehicle values):
// the Ma Tau Wai profile runs from -20 m (the approach) to 1 m past where the
// rear axle leaves the span, 53.6 m, so 60 knots are 0.91 m apart, 0.1 m
// needs 537 knots and 0.2 m (the threshold) 269.
TEST(Calibration, CoarseProfileKnotsWithFrictionAreWarned) {
  auto warnings = [](const std::vector<std::string>& sets) {
    ConfigDocument doc =
        LoadConfigDocument(std::string(BRVEAN_SOURCE_DIR) + "/configs/ma_tau_wai_calibrate.yaml");
    for (const auto& s : sets) ApplyOverride(&doc, s);
    return LoadCalibration(doc).warnings;
  };
  const std::string coarse = "calibration.parameters=[{path: road.roughness, fit: profile, knots: 60}]";
  const std::vector<std::string> w = warnings({coarse});
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("knot spacing of 0.91 m"), std::string::npos) << w[0];
  EXPECT_NE(w[0].find("use about 537 knots"), std::string::npos) << w[0];
  EXPECT_TRUE(warnings({coarse, "vehicles[0].interleaf_friction=0"}).empty());
  EXPECT_TRUE(warnings({"calibration.parameters=[{path: road.roughness, fit: profile, knots: 300}]"}).empty());
  EXPECT_TRUE(warnings({}).empty());
  // A profile fitted together with a vehicle value is warned about too (the
  // road takes up the vehicle); with bridge values only it is not.
  const std::vector<std::string> joint = warnings(
      {"calibration.parameters=[{path: road.roughness, fit: profile, knots: 600}, "
       "{path: \"vehicles[0].tire_stiffness\", initial: 3.0e6, bounds: [1.5e6, 5.0e6]}]"});
  ASSERT_EQ(joint.size(), 1u);
  EXPECT_NE(joint[0].find("the road can take up the vehicle's effect"), std::string::npos) << joint[0];
  EXPECT_TRUE(warnings({"calibration.parameters=[{path: road.roughness, fit: profile, knots: 600}, "
                        "{path: bridge.girders.youngs_modulus, initial: 4.0e10, bounds: [3.0e10, 5.0e10]}]"})
                  .empty());
}

}  // namespace
}  // namespace brvean
