// Every column name of a run's tables is unique, for every vehicle model on
// a beam and on a deck: response.csv (time, front axle positions, outputs),
// wheel_forces.csv (wheels, axles) and vehicle_response.csv. A name twice
// would make a reader (the Python module's dicts, pandas) drop or mix a
// column. On a beam an axle's two wheels both act on the centre line and
// keep their sides' names (left, right).
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "brvean/interaction_solver.h"
#include "config/config_loader.h"

namespace brvean {
namespace {

const char* kBeam =
    "bridge: {type: beam, span: 12.0, flexural_rigidity: 2.0e9, mass_per_length: 5000, mesh: {longitudinal: 12}}\n";
const char* kDeck = R"(bridge:
  type: slab_on_girder
  span: 12.0
  width: 6.0
  deck: {thickness: 0.2, youngs_modulus: 3.0e10, poisson_ratio: 0.2, density: 2400}
  girders: {y: [1.0, 3.0, 5.0], eccentricity: 0.6, area: 0.3, inertia: 0.03, inertia_lateral: 0.005,
            youngs_modulus: 3.0e10, density: 2500, bottom_fibre: 0.5}
  mesh: {longitudinal: 8, transverse: 4}
)";

std::set<std::string> Duplicates(const std::vector<std::vector<std::string>>& tables) {
  std::set<std::string> dup;
  for (const auto& t : tables) {
    std::set<std::string> seen;
    for (const auto& n : t)
      if (!seen.insert(n).second) dup.insert(n);
  }
  return dup;
}

TEST(ColumnNames, UniqueForEveryVehicleOnEveryBridge) {
  const std::vector<std::string> vehicles = {
      "{model: moving_force, speed: 15, axle_offsets: [0, 4], axle_load: [5e4, 8e4]}",
      "{model: moving_force, speed: 15, axle_offsets: [0, 4], axle_load: [5e4, 8e4], track_width: 2.0}",
      "{model: sprung_mass, speed: 15, mass: 3000, stiffness: 1.0e6, damping: 1.0e4}",
      "{include: vehicles/control_truck.yaml, speed: 15}",
      "{include: vehicles/rigid_3axle.yaml, speed: 15}",
      "{include: vehicles/tractor_3s2.yaml, speed: 15}",
      "{include: vehicles/tractor_3s2.yaml, speed: 15, direction: backward}"};
  int runs = 0;
  for (const char* bridge : {kBeam, kDeck}) {
    for (const std::string& v : vehicles) {
      const std::string text = std::string(bridge) + "vehicles: [" + v + ", " + v + "]\n" +
                               "road: {approach: 5.0}\nanalysis: {time_step: 0.005, method: modal, modes: 6}\n" +
                               "outputs: {sections: [{name: mid, x: 6.0}, {name: q, x: 3.0}], reactions: [{name: r0, support: 0}]}\n";
      ConfigDocument doc = ConfigDocumentFromString(text, std::string(BRVEAN_SOURCE_DIR) + "/configs/c.yaml");
      ExpandVehicleIncludes(&doc);
      const SimulationResult r = Simulate(ParseConfig(doc));
      std::vector<std::string> wheels = r.wheel_columns;
      wheels.insert(wheels.end(), r.axle_columns.begin(), r.axle_columns.end());
      const std::set<std::string> dup = Duplicates({r.output_columns, wheels, r.vehicle_columns});
      EXPECT_TRUE(dup.empty()) << (bridge == kBeam ? "beam, " : "deck, ") << v << ": " << *dup.begin();
      EXPECT_FALSE(r.wheel_columns.empty());
      ++runs;
    }
  }
  EXPECT_EQ(runs, 14);
}

}  // namespace
}  // namespace brvean
