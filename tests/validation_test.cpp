// The library validates the plain structs it is given (validation.h): a C++
// caller that skips the config loader gets the project's InputError, one
// line naming the field, never an abort, a hang or a meaningless result.
// Each case breaks one field of a valid config; the expected phrase is the
// field's struct path.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "brvean/calibration.h"
#include "brvean/errors.h"
#include "brvean/force_identification.h"
#include "brvean/interaction_solver.h"
#include "brvean/validation.h"
#include "config/config_loader.h"
#include "small_deck.h"

namespace brvean {
namespace {

Config Valid() {
  return ParseConfig(ConfigDocumentFromString(
      brvean_test::kSmallDeck + "analysis: {time_step: 0.002, free_vibration: 0.1, method: modal, modes: 8}\n",
      "small.yaml"));
}

// The message of the InputError `run` throws ("" if none).
std::string InputErrorOf(const std::function<void()>& run) {
  try {
    run();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

struct Case {
  const char* name;
  std::function<void(Config*)> breaks;
  const char* path;  // the field the message must name
};

TEST(Validation, SimulateRefusesBrokenStructsNamingTheField) {
  const std::vector<Case> cases = {
      {"speed zero", [](Config* c) { c->vehicles[0].speed = 0; }, "vehicles[0].speed"},
      {"speed NaN", [](Config* c) { c->vehicles[0].speed = NAN; }, "vehicles[0].speed"},
      {"span negative", [](Config* c) { c->bridge.span = -3; }, "bridge.span"},
      {"no girders", [](Config* c) { c->bridge.girders = GirderConfig{}; }, "bridge.girders.y"},
      {"girder list short", [](Config* c) { c->bridge.girders.area.pop_back(); }, "bridge.girders.area"},
      {"girders not increasing", [](Config* c) { c->bridge.girders.y[1] = c->bridge.girders.y[0]; },
       "bridge.girders.y[1]"},
      {"mesh zero", [](Config* c) { c->bridge.mesh_longitudinal = 0; }, "bridge.mesh_longitudinal"},
      {"mesh too large", [](Config* c) { c->bridge.mesh_longitudinal = c->bridge.mesh_transverse = 100000; },
       "bridge.mesh_longitudinal"},
      {"time step zero", [](Config* c) { c->analysis.time_step = 0; }, "analysis.time_step"},
      {"gamma below 1/2", [](Config* c) { c->analysis.newmark_gamma = 0.4; }, "analysis.newmark_gamma"},
      {"output off the bridge", [](Config* c) { c->outputs.sections[0].x = 40; }, "outputs.sections[0].x"},
      {"gauge girder index", [](Config* c) { c->outputs.gauges[0].girders = {7}; }, "outputs.gauges[0].girders"},
      {"unknown model", [](Config* c) { c->vehicles[0].model = "unicycle"; }, "vehicles[0].model"},
      {"parameters of another model", [](Config* c) { c->vehicles[0].parameters = SprungMassParameters{1e3, 1e6, 0}; },
       "vehicles[0].model"},
      {"axle mass list short", [](Config* c) { c->vehicles[0].get<RigidTruckParameters>()->axle_mass.pop_back(); },
       "vehicles[0].axle_mass"},
      {"unsprung heavier than axle",
       [](Config* c) { c->vehicles[0].get<RigidTruckParameters>()->unsprung_mass[1] = 9000; },
       "vehicles[0].unsprung_mass[1]"},
      {"offsets not increasing",
       [](Config* c) { c->vehicles[0].get<RigidTruckParameters>()->axle_offsets[1] = 0; },
       "vehicles[0].axle_offsets[1]"},
      {"wheels off the deck", [](Config* c) { c->vehicles[0].centreline_y = 0.2; }, "vehicles[0].centreline_y"},
      // 12 m + 4 m at 1e-6 m/s: 1.6e7 s, 8e9 steps of 2 ms (an int would overflow).
      {"crawl", [](Config* c) { c->vehicles[0].speed = 1e-6; }, "analysis.time_step"},
      {"roughness band", [](Config* c) {
         c->road.roughness.model = RoughnessModel::kPsd;
         c->road.roughness.band = {2.0, 1.0};
       }, "road.roughness.band"},
  };
  for (const Case& k : cases) {
    Config c = Valid();
    k.breaks(&c);
    const std::string message = InputErrorOf([&] { Simulate(c); });
    EXPECT_NE(message.find(k.path), std::string::npos) << k.name << ": '" << message << "'";
    EXPECT_EQ(message.find('\n'), std::string::npos) << k.name;
    EXPECT_EQ(message.rfind("small.yaml: ", 0), 0u) << k.name << ": names the config it came from: " << message;
  }
  // And the valid config runs.
  EXPECT_NO_THROW(Simulate(Valid()));
}

// The loader reports the library's findings at the YAML key: a struct field
// the config writes differently (the two-axle truck's offsets are its
// axle_spacing) is mapped back.
TEST(Validation, LoaderMapsStructPathsToYamlKeys) {
  Config c = Valid();
  EXPECT_TRUE(ConfigProblems(c).empty());
  c.vehicles[0].get<RigidTruckParameters>()->axle_offsets[1] = -1;
  const std::vector<ConfigProblem> p = ConfigProblems(c);
  ASSERT_FALSE(p.empty());
  EXPECT_EQ(p[0].path, "vehicles[0].axle_offsets[1]");
}

// A preparation belongs to its config (PreparationKey): sharing it with
// another bridge is refused, sharing it with other vehicles or roads is not.
TEST(Validation, PreparedBridgeMustMatchTheConfig) {
  const Config a = Valid();
  const auto prepared = PrepareBridge(a);
  Config other_vehicle = a;
  other_vehicle.vehicles[0].speed = 14;
  EXPECT_NO_THROW(Simulate(other_vehicle, prepared.get()));
  Config other_bridge = a;
  other_bridge.bridge.girders.youngs_modulus[0] *= 1.1;
  EXPECT_NE(InputErrorOf([&] { Simulate(other_bridge, prepared.get()); }).find("prepared bridge"), std::string::npos);
}

// Identification and calibration check their inputs too.
TEST(Validation, InverseEntryPointsRefuseBrokenInputs) {
  Config c = Valid();
  c.vehicles[0].speed = -1;
  MeasuredRecord record;
  record.file = "rec";
  record.channels = {"g1"};
  record.time = {0, 0.01, 0.02, 0.03, 0.04};
  record.values = Matrix::Constant(5, 1, 1e-6);
  EXPECT_NE(InputErrorOf([&] { IdentifyForces(c, record, IdentificationSpec{}); }).find("vehicles[0].speed"),
            std::string::npos);
  EXPECT_NE(InputErrorOf([&] { IdentifyStaticWeights(c, record); }).find("vehicles[0].speed"), std::string::npos);
  CalibrationSpec spec;
  spec.parameters = {{"tire", 2e6, 3e6, 1e6}};  // bounds reversed
  const ConfigFactory factory = [](const std::vector<double>&) { return Valid(); };
  EXPECT_NE(InputErrorOf([&] { Calibrate(factory, record, spec); }).find("bounds"), std::string::npos);
  spec.parameters.clear();
  EXPECT_NE(InputErrorOf([&] { Calibrate(factory, record, spec); }).find("nothing to fit"), std::string::npos);
}

}  // namespace
}  // namespace brvean
