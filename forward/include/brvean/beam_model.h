// Euler-Bernoulli beam on one or more spans: Hermite cubic elements,
// consistent mass, dofs (w downward, slope dw/dx) per node. Each support line
// holds w = 0 (rigid) or carries a vertical bearing spring, and may restrain
// the slope by a rotational spring (or hold it: clamped). Continuous spans
// share the pier node (moment and rotation carried across); simple spans
// each have their own end node at a joint (two nodes at one x, no moment
// across). One span with rigid supports is the simply supported beam.
#pragma once

#include "brvean/bridge_model.h"

namespace brvean {

struct BeamSpec {
  double span = 0.0;
  double flexural_rigidity = 0.0;
  double mass_per_length = 0.0;
  double bottom_fibre = 0.0;
  std::vector<double> x_lines;  // mesh lines, -overhang_left ... span + overhang_right, the support lines among them
  double overhang_left = 0.0, overhang_right = 0.0;  // cantilever ends beyond the first / last support
  std::vector<double> supports;  // support-line x, ascending, the ends included (empty: 0 and span)
  bool continuous = true;
  std::vector<double> bearing_stiffness;  // N/m per support line, 0 = rigid (empty: all rigid)
  // N m/rad per support line, 0 = pinned, +inf = clamped (empty: all pinned).
  std::vector<double> rotational_stiffness;
  std::vector<BridgeConfig::Segment> segments;  // EI and m x factors over [from, to] (segment ends are mesh lines)
};

class BeamModel : public BridgeModel {
 public:
  explicit BeamModel(const BeamSpec& spec);
  double width() const override { return 0.0; }
  std::string description() const override;
  LoadSite vertical_load(double x, double y) const override;
  ResponseFunctional deflection(double x, double y) const override;
  ResponseFunctional section_moment(double x) const override;
  ResponseFunctional section_shear(double x) const override;
  ResponseFunctional rotation(double x, double y) const override;
  ResponseFunctional gauge_strain(double x, const std::vector<int>& girders) const override;
  ResponseFunctional support_reaction(int k, double alpha, double beta) const override;
  std::vector<MeshLine> mesh_lines() const override;
  DeckField deck_deflection(const Vector& d) const override;
  double vertical_mass_fraction(const Vector&) const override { return 1.0; }
  double vertical_reaction_sum(const Vector& d) const override { return reaction_.dot(d); }
  Vector uniform_load(double q) const override;
  Vector downward_unit() const override;
  // Node positions (a simple-span joint appears twice).
  const std::vector<double>& nodes() const { return node_x_; }

 private:
  int free_dof(int node, int field) const { return free_index_[2 * node + field]; }
  int element_at(double x, double* s) const;
  // The node at x whose left element gives the section there (throws
  // InternalError if x is not a node); -1 where the moment is 0 (a free
  // end: the bridge's ends and the ends at a simple-span joint).
  int section_node(double x) const;
  // The first node at x (at a simple-span joint the left span's end);
  // InternalError if x is not a node.
  int node_at(double x) const;
  double element_length(int e) const { return node_x_[element_node_[e] + 1] - node_x_[element_node_[e]]; }
  double element_ei(int e) const { return element_ei_[e]; }
  // The bearing stiffness under a node (0: rigid support, or no support).
  double node_bearing(int node) const {
    const int line = node_support_[node];
    return line < 0 || spec_.bearing_stiffness.empty() ? 0.0 : spec_.bearing_stiffness[line];
  }
  // The rotational restraint at a node (0: none or pinned, +inf: clamped).
  double node_rotational(int node) const {
    const int line = node_support_[node];
    return line < 0 || spec_.rotational_stiffness.empty() ? 0.0 : spec_.rotational_stiffness[line];
  }
  void element_dofs(int e, int full[4]) const {
    for (int a = 0; a < 4; ++a) full[a] = 2 * element_node_[e] + a;
  }

  BeamSpec spec_;
  std::vector<double> node_x_;
  std::vector<int> node_support_;   // support line of each node, -1 if none
  std::vector<int> element_node_;   // left node of each element
  std::vector<double> element_x_;   // left x of each element (ascending)
  std::vector<double> element_ei_;    // bending stiffness of each element (segments applied)
  std::vector<double> element_mass_;  // mass per length of each element (segments applied)
  std::vector<int> free_index_;
  SparseRow reaction_;
};

}  // namespace brvean
