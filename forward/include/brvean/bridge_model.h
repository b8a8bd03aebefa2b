// The bridge as a linear finite-element operator: stiffness K and mass M over
// the free dofs, how a vertical point load enters (Eq. 16 of the seed paper:
// the load through the element shape functions), and the responses brvean
// reports as linear functionals of the displacement vector.
//
// Sign conventions (docs/config.md): x along the span from the first support, y across
// from the left edge, loads and reported deflections positive downward, sagging
// moment positive, tensile strain positive. Internally each model may use its
// own dof signs; the functionals hide them.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "brvean/config.h"
#include "brvean/errors.h"
#include "brvean/linear_algebra.h"

namespace brvean {

// Where a unit downward point load at (x, y) acts: its consistent nodal load
// vector over the free dofs, and the element it lies in with its element-local
// load vector (needed where a response reads the element's own loads, e.g. the
// Hermite beam's section moment at a node next to the loaded element).
struct LoadSite {
  bool on_bridge = false;
  SparseRow load;  // nodal forces for a unit downward force
  int element = -1;
  std::vector<double> element_load;  // element-local load components, unit force
};

// A response r = row . d + row_velocity . v + row_acceleration . a
//              + sum over cuts (e, i, scale) of scale * sum_{loads P in element e} P * element_load[i]:
// a displacement functional (deflection, moment, strain: rows on d only), an
// acceleration (row_acceleration only), or a support reaction (all three: the
// stiffness, damping and inertia forces of the supported dof, plus the part
// of loads in the adjacent elements that goes straight into the support).
struct ResponseFunctional {
  struct Cut {
    int element = -1;
    int load_index = -1;
    double scale = 0.0;
  };
  SparseRow row;
  SparseRow row_velocity, row_acceleration;
  std::vector<Cut> cuts;

  bool reads_motion() const { return !row_velocity.index.empty() || !row_acceleration.index.empty(); }
  template <typename Derived>
  double evaluate(const Eigen::MatrixBase<Derived>& d) const {
    return row.dot(d);
  }
  // Contribution of a force `force` (N, downward) acting at `site`.
  double load_term(const LoadSite& site, double force) const {
    double r = 0.0;
    for (const Cut& c : cuts)
      if (site.element == c.element) r += c.scale * force * site.element_load[c.load_index];
    return r;
  }
};

class BridgeModel {
 public:
  virtual ~BridgeModel() = default;

  int dof_count() const { return static_cast<int>(stiffness_.rows()); }
  const SparseMatrix& stiffness() const { return stiffness_; }
  const SparseMatrix& mass() const { return mass_; }
  // Where the structure is along x and where its supports are (config.h).
  const BridgeExtent& extent() const { return extent_; }
  virtual double width() const = 0;  // 0 for a beam
  virtual std::string description() const = 0;

  virtual LoadSite vertical_load(double x, double y) const = 0;
  // Vertical deflection (downward) at (x, y).
  virtual ResponseFunctional deflection(double x, double y) const = 0;
  // Total cross-section sagging bending moment at x (a mesh line).
  virtual ResponseFunctional section_moment(double x) const = 0;
  // Total cross-section shear force at x (a mesh line), OutputsConfig's
  // sign: the upward resultant on the part left of x. From the element end
  // forces K_e d_e - f_e of the elements left of x (at the first end, right
  // of it), as the section moment: the elements' own inertia and damping
  // forces are left out (their share is that of one element's length).
  virtual ResponseFunctional section_shear(double x) const = 0;
  // Bending rotation at (x, y): the slope of the downward deflection along x.
  virtual ResponseFunctional rotation(double x, double y) const = 0;
  // Bottom-fibre strain at x averaged over the listed girders (0-based);
  // a beam ignores the list.
  virtual ResponseFunctional gauge_strain(double x, const std::vector<int>& girders) const = 0;
  // Vertical acceleration (downward) at (x, y): the deflection's functional on a.
  ResponseFunctional acceleration(double x, double y) const {
    ResponseFunctional r;
    r.row_acceleration = deflection(x, y).row;
    return r;
  }
  // Total upward reaction of support line k, dynamic, with Rayleigh damping
  // C = alpha M + beta K (the damping the run uses). InputError where the
  // model cannot give it.
  virtual ResponseFunctional support_reaction(int k, double alpha, double beta) const = 0;

  // Every mesh line along x (ascending; a simple-span joint once) with the
  // deck's nodes on it (a beam: its node, y = 0): where envelopes are taken.
  struct MeshLine {
    double x = 0.0;                 // centre-line x (what section_moment takes)
    std::vector<double> node_x, y;  // the line's nodes (on a skewed deck node_x differs from x)
  };
  virtual std::vector<MeshLine> mesh_lines() const = 0;

  // Vertical deflection (downward) of every deck node for a dof vector, with
  // the node coordinates: used for mode shapes and labelling.
  struct DeckField {
    std::vector<double> x, y, w;
  };
  virtual DeckField deck_deflection(const Vector& d) const = 0;
  // Fraction of the kinetic energy phi^T M phi carried by vertical translation.
  virtual double vertical_mass_fraction(const Vector& phi) const = 0;

  // Sum of the vertical support reactions (upward, N) for displacement d under
  // external load f (both over free dofs): total applied minus what the
  // free dofs carry, computed from the unconstrained system.
  virtual double vertical_reaction_sum(const Vector& d) const = 0;

  // Dof vector of a unit downward rigid translation of the deck (zero on
  // constrained dofs): M times it, times g, is the self-weight load.
  virtual Vector downward_unit() const = 0;

  // Sum over the deck of a uniform downward pressure q (N/m^2) as nodal loads
  // (beam: q is a line load, N/m).
  virtual Vector uniform_load(double q) const = 0;

 protected:
  SparseMatrix stiffness_;
  SparseMatrix mass_;
  BridgeExtent extent_;
};

// Positions along x that must be mesh lines (output sections, gauges,
// deflection points), in addition to the supports.
std::vector<double> RequiredMeshLinesX(const OutputsConfig& outputs);

// Builds the model the config asks for. `required_x` become mesh lines.
std::unique_ptr<BridgeModel> BuildBridgeModel(const BridgeConfig& config,
                                              const std::vector<double>& required_x);

// Mesh-line generator: sorted union of `required` (inside [lo, hi]) and the
// ends, each interval subdivided into about-equal parts of target length
// (hi-lo)/target_count. Positions closer than 1e-9*(hi-lo) are merged.
std::vector<double> MeshLines(double lo, double hi, int target_count,
                              std::vector<double> required);

}  // namespace brvean
