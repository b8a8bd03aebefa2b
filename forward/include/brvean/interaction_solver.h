// The coupled bridge-vehicle time integration (BRVEAN, seed paper 3.2,
// steps 1-8): at each Newmark step the vehicles' wheel forces and the
// bridge's deflection under the wheels are made consistent by iterating on
// the wheel forces until the relative change of every force is below
// `analysis.coupling.tolerance`. The iteration is Newton's method on the
// wheel forces (the paper's plain substitution is its first-order special
// case): the bridge answers with its exact history deflection and
// flexibility at the wheel sites, the vehicles with their forces and
// stiffness, so a piecewise-linear tire law converges in one or two passes.
#pragma once

#include <string>
#include <vector>

#include "brvean/bridge_model.h"
#include "brvean/config.h"
#include "brvean/errors.h"
#include "brvean/natural_modes.h"
#include "brvean/outputs.h"
#include "brvean/sparse_solver.h"
#include "brvean/trajectory.h"

#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>

namespace brvean {

// outputs.envelopes: per mesh line (x ascending) the max and min over the
// run of the dynamic section moment, shear and deflection (the deflection's
// over the line's nodes: on a deck, across the width). NaN where a quantity
// is not available (a clamped deck end's moment).
struct Envelopes {
  std::vector<double> x;
  std::vector<double> moment_max, moment_min, shear_max, shear_min, deflection_max, deflection_min;
  bool empty() const { return x.empty(); }
};

struct SimulationResult {
  std::vector<double> time;
  Matrix front_x;  // steps x vehicles
  std::vector<std::string> output_columns;
  Matrix outputs;         // steps x outputs (dynamic)
  Matrix static_outputs;  // the same outputs under the static axle loads at the same positions
  std::vector<std::string> wheel_columns;  // wheel:<v>:<axle>:<side>
  Matrix wheel_forces;                     // steps x wheel columns (N)
  std::vector<std::string> axle_columns;   // axle:<v>:<axle>
  Matrix axle_forces;
  std::vector<std::string> vehicle_columns;
  Matrix vehicle_response;
  Envelopes envelopes;  // empty unless outputs.envelopes
  // Coupling statistics over the steps.
  double mean_iterations = 0.0;
  int max_iterations = 0;
  long airborne_wheel_steps = 0;  // wheel-steps with zero contact force
  Vector natural_frequencies_hz;
  double rayleigh_loaded_hz = 0.0;    // Eq. (32) with the first vehicle at midspan
  double rayleigh_unloaded_hz = 0.0;  // Eq. (32), bridge self-weight only
  double setup_seconds = 0.0, loop_seconds = 0.0;
  int dofs = 0;
  int modes_used = 0;
  std::vector<std::string> warnings;  // e.g. a time step too coarse for the retained modes
  // With a RoadSensitivity: d outputs / d (knot elevation), one matrix per
  // output column, knots asked for x steps (a step's sensitivities contiguous).
  std::vector<Matrix> output_sensitivity;
};

// Sensitivities of the run to the elevations of the road's knots
// (road.roughness.model: knots), by the tangent-linear model of the coupled
// integration along the run itself: the bridge and the vehicles linearised
// on the branch each hysteretic unit took, all knots at once. Exact for a
// linear vehicle (up to the coupling tolerance); with interleaf friction it is
// the derivative of the piecewise-linear law on the branches taken, where a
// finite difference would also see branch changes. Available for the modal
// method with vehicle models that have a tangent-linear model (the registry's
// road_tangent: moving_force; the rigid trucks without dampers, or with
// axle_hop with or without) (RoadSensitivitySupported).
struct RoadSensitivity {
  std::vector<int> knots;  // indices into road.roughness.x / elevation; one column each
};
bool RoadSensitivitySupported(const Config& config);

// The static flexibility a run needs on a set W of loaded dofs: the rows W
// of K^-1 E_W (the modal static correction) and the compiled outputs' rows
// times K^-1 E_W (the static history).
struct StaticFlexibility {
  Matrix at_w;        // |W| x |W|
  Matrix at_outputs;  // outputs x |W|
};

// What a run needs of the bridge alone: the FE model, the compiled outputs,
// the natural modes, Rayleigh damping and the factored stiffness. Runs that
// differ only in vehicle or road values can share one (calibration does);
// it is read-only during a run and may be shared between threads.
//
// A perturbed preparation (PerturbPreparation) has no factorisation of its
// own: it holds the one it was perturbed from (`base`) and K - K_base, and
// its stiffness solves and flexibilities are first order in K - K_base.
namespace crossing {
class WheelSiteTable;  // forward/src/crossing.h
}

struct PreparedBridge {
  std::string key;  // PreparationKey of the config it was made from
  std::unique_ptr<BridgeModel> model;
  std::vector<CompiledOutput> outputs;  // the configured outputs, then the envelopes' (`envelope`)
  EnvelopeLayout envelope;
  NaturalModes modes;
  RayleighCoefficients damping;
  SparseSpdSolver k_solver;  // factored (not in a perturbed preparation)
  std::shared_ptr<const PreparedBridge> base;  // a perturbed preparation's base
  SparseMatrix delta_k;                        // K - K_base (perturbed)

  // Computed once per set W and shared (thread-safe).
  std::shared_ptr<const StaticFlexibility> static_flexibility(const std::vector<int>& w_dofs) const;
  // K^-1 b.
  Vector solve_stiffness(const Vector& b) const;
  // Where the wheels load the bridge at every step, for wheel paths `paths`
  // (every wheel's x and y at every step: the table is a function of them
  // and of the mesh alone); made by `make` on a miss and kept, the last
  // kSiteTables while their keys hold at most kSiteCacheValues numbers
  // (~300 bytes of table per 2 of them: ~150 MB; a long traffic run's table
  // is not kept), for the next runs along the same paths (a sweep's road
  // seeds at one speed). Keys compared exactly; thread-safe.
  static constexpr size_t kSiteTables = 8, kSiteCacheValues = 1000000;
  std::shared_ptr<const crossing::WheelSiteTable> wheel_sites(
      const std::vector<double>& paths, const std::function<std::shared_ptr<const crossing::WheelSiteTable>()>& make) const;

 private:
  // K^-1 E_W (n x |W|) of a factored preparation, kept for the perturbed
  // preparations made from it.
  std::shared_ptr<const Matrix> full_flexibility(const std::vector<int>& w_dofs) const;
  struct Flexibility {
    std::shared_ptr<const Matrix> full;
    std::shared_ptr<const StaticFlexibility> restricted;
  };
  mutable std::mutex cache_mutex_;
  mutable std::map<std::vector<int>, Flexibility> flexibility_cache_;
  mutable std::deque<std::pair<std::vector<double>, std::shared_ptr<const crossing::WheelSiteTable>>> site_cache_;
};
std::shared_ptr<const PreparedBridge> PrepareBridge(const Config& config);

// The preparation of `config`, a bridge that differs from base's by a small
// change of its values (a finite-difference step of a calibrated bridge
// parameter), to first order in K - K_base and M - M_base and without a
// factorisation or an eigen solve: eigenvalues by lambda' = lambda +
// phi^T (dK - lambda dM) phi; each mode's change within the retained modes by
// first-order perturbation theory and outside them by a few block iterations
// on (K - lambda M) y = -(dK - lambda dM) phi deflated of the retained modes
// (the first is the mode-acceleration correction); the static flexibility by
// K'^-1 = K^-1 - K^-1 dK K^-1. A finite difference against base of a run on
// it is the derivative of the modal model up to what those iterations leave
// of the truncated modes' part (measured in docs/calibration.md).
// nullptr where this does not apply: the full method, another dof set or
// mode count, a base that is itself perturbed, a change that is not small
// (|dK| > 5% of |K| or |dM| > 5% of |M|), or modes so close that the change
// couples them (|phi_j^T (dK - lambda_i dM) phi_i| > 10% of their eigenvalue gap).
std::shared_ptr<const PreparedBridge> PerturbPreparation(const std::shared_ptr<const PreparedBridge>& base,
                                                         const Config& config);

// Everything PrepareBridge reads of a config (the bridge, the outputs, the
// method and mode count, the damping), as text: two configs with the same
// key can share one preparation. The one rule for "does this value change the
// bridge?" (calibration, sweep).
std::string PreparationKey(const Config& config);

// Runs the configured crossing. Throws RunError on non-convergence or NaN,
// InputError on inputs that only the run can check. `prepared` (optional)
// must come from PrepareBridge of a config with the same bridge, outputs and
// analysis.
SimulationResult Simulate(const Config& config, const PreparedBridge* prepared = nullptr,
                          const RoadSensitivity* sensitivity = nullptr);

// Peaks of output column `o` of a run: the static peak is the extreme of
// larger magnitude of the static history, the dynamic peak the extreme of the
// same sign of the dynamic one; their ratio is the dynamic amplification
// (summary.yaml, sweep.csv).
struct OutputPeaks {
  double peak = 0.0, static_peak = 0.0;
  double amplification() const { return static_peak != 0 ? peak / static_peak : 0.0; }
};
OutputPeaks PeaksOf(const SimulationResult& result, int o);


}  // namespace brvean
