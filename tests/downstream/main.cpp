// A downstream program: a moving force over a simply supported beam through
// the installed library's plain structs. Prints the midspan moment at crawl
// speed against the static value P L / 4 (closed form) and exits non-zero if
// they differ by more than 1%.
#include <brvean/interaction_solver.h>

#include <cmath>
#include <cstdio>

int main() {
  brvean::Config c;
  c.bridge.type = brvean::BridgeType::kBeam;
  c.bridge.span = 20.0;
  c.bridge.flexural_rigidity = 1.0e10;
  c.bridge.mass_per_length = 5000;
  c.bridge.mesh_longitudinal = 20;
  brvean::VehicleConfig v;
  v.model = "moving_force";
  v.speed = 0.5;
  v.parameters = brvean::MovingForceParameters{{0.0}, {1.0e5}};
  c.vehicles = {v};
  c.road.approach = 0.0;
  c.analysis.time_step = 0.01;
  c.analysis.method = brvean::SolverMethod::kModal;
  c.analysis.modes = 10;
  c.analysis.free_vibration = 0.1;
  c.outputs.sections = {{"mid", 10.0}};
  const brvean::SimulationResult r = brvean::Simulate(c);
  const double peak = r.outputs.col(0).maxCoeff(), expected = 1.0e5 * 20.0 / 4;
  std::printf("downstream: midspan moment %.6g N m, P L / 4 = %.6g N m\n", peak, expected);
  return std::abs(peak / expected - 1) < 0.01 ? 0 : 1;
}
