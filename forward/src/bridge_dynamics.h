// The bridge as a second-order operator for the coupled time integration
// (Eq. 16 of the seed paper: M d'' + C d' + K d = sum_i N_i^T P_i), advanced by
// Newmark's method (Eqs. 19, 23, 24). The integrator never sees matrices: at
// each step it asks for the deflection the bridge would have at the wheel
// sites without this step's wheel forces (the "history" part) and the
// flexibility between the sites, both exact for the linear bridge, so the
// coupling loop can iterate on the wheel forces at negligible cost; then it
// commits the converged forces.
//
// - FullDynamics: all FE dofs. K_eff = K + a0 M + a1 C is factored once by
//   CHOLMOD; K_eff^-1 is precomputed on the few dofs the wheels ever load, so
//   each step costs one solve plus two sparse products.
// - ModalDynamics: the lowest `modes` modes, each a single-dof Newmark
//   oscillator, plus (optionally) the quasi-static response of the truncated
//   modes (mode-acceleration correction) at the wheel dofs and the outputs.
// Rayleigh damping C = alpha M + beta K in both (modal ratios
// zeta_k = alpha / 2 w_k + beta w_k / 2), so they converge to each other.
// Internal to forward/ (the crossing's bridge operator); not installed.
#pragma once

#include <memory>
#include <vector>

#include "brvean/bridge_model.h"
#include "brvean/natural_modes.h"
#include "brvean/outputs.h"
#include "brvean/newmark.h"
#include "brvean/sparse_solver.h"

namespace brvean {

struct StaticFlexibility;  // interaction_solver.h

// A wheel position in the integrator's compact dof space W (the dofs any
// wheel load touches during the run).
struct WheelSite {
  bool on_bridge = false;
  int element = -1;
  std::vector<int> w;       // indices into W
  std::vector<double> val;  // unit downward load (and deflection) weights
};

class BridgeDynamics {
 public:
  virtual ~BridgeDynamics() = default;
  // b_hist (per site, m downward) and g (sites x sites, m/N) for the step.
  virtual void predict(const std::vector<const WheelSite*>& sites, Eigen::Ref<Vector> b_hist,
                       Eigen::Ref<Matrix> g) = 0;
  // Ends the step with forces p (N, downward) at the same sites.
  virtual void commit(const std::vector<const WheelSite*>& sites, const Eigen::Ref<const Vector>& p) = 0;
  // Elastic part of each compiled output at the committed state.
  virtual void outputs(Eigen::Ref<Vector> values) const = 0;

  // Tangent-linear model for `columns` parameters at once. The bridge is
  // linear, so its sensitivities follow the same recursion driven by the
  // force sensitivities dP. Call after predict() and commit() of the same
  // step: tangent_predict gives the history part of the wheel-site
  // deflection sensitivities (sites x columns; the flexibility g is the
  // base step's), tangent_commit advances with dP (sites x columns) and
  // tangent_outputs gives the outputs' elastic part (outputs x columns).
  virtual bool supports_tangent() const { return false; }
  virtual void tangent_reset(int /*columns*/) {}
  virtual void tangent_predict(const std::vector<const WheelSite*>& /*sites*/, Eigen::Ref<Matrix> /*db_hist*/) {}
  virtual void tangent_commit(const std::vector<const WheelSite*>& /*sites*/,
                              const Eigen::Ref<const Matrix>& /*dp*/) {}
  virtual void tangent_outputs(Eigen::Ref<Matrix> /*values*/) const {}
};

struct DynamicsSetup {
  const BridgeModel* model = nullptr;
  const std::vector<CompiledOutput>* outputs = nullptr;
  std::vector<int> w_dofs;  // W: global free dofs the wheels load
  NewmarkParameters newmark;
  RayleighCoefficients damping;
  const NaturalModes* modes = nullptr;  // modal: the retained modes
  int mode_count = 0;
  bool static_correction = true;
  const StaticFlexibility* static_flexibility = nullptr;  // on W (modal correction)
  int max_sites = 8;  // wheels in the run
};

std::unique_ptr<BridgeDynamics> MakeFullDynamics(const DynamicsSetup& setup);
std::unique_ptr<BridgeDynamics> MakeModalDynamics(const DynamicsSetup& setup);

}  // namespace brvean
