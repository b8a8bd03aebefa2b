// Slab-on-girder deck (section 2 and 6.1 of the seed paper): a mesh of flat
// shell elements stiffened by eccentric beam elements along each girder line
// (girder lines are mesh lines), on one or more spans, square or skewed.
//
// Geometry. Mesh lines X_i run along the deck's centre line (y = width/2);
// the node of line i on row y_j sits at x = X_i + (y_j - width/2) tan(skew),
// so with a skew every line across the deck (supports, sections, diaphragms)
// is parallel to the support lines: a parallelogram mesh. Girders run along x.
//
// Supports. Rigid (no bearings stated): every deck node of a support line has
// w = 0 and the rotation about the line's normal theta_n = 0 (a line support
// with a stiff diaphragm, the "hard" simply supported condition of a plate
// edge; on a square deck theta_n is theta_x); on a skewed line the node's two
// rotations are carried in the line's (normal, tangent) basis. Elastic
// bearings (`bearing_stiffness`): a vertical spring under each girder on each
// support line, the line's other nodes free (state a diaphragm on the line for
// the cross-beam that spans between bearings). In-plane, at the node of each
// support line nearest the centre line: v = 0 on every line (guided bearings:
// without them a continuous deck has a spurious in-plane bending mode over
// its whole length) and u = 0 on each structure's first line only (a fixed
// bearing; the others slide), one structure when continuous, one per span
// when simple. So spans rotate and extend freely: no arching force. Continuous spans share the pier line's nodes;
// simple spans each have their own line of nodes at a joint (no moment or
// force across it). `support_long_edges` adds w = 0, theta_y = 0 on y = 0 and
// y = width (a plate simply supported on four edges, for verification).
#pragma once

#include "brvean/bridge_model.h"
#include "brvean/errors.h"
#include "brvean/sections.h"

namespace brvean {

struct SlabGirderSpec {
  double span = 0.0;
  double width = 0.0;
  ShellSection deck;
  std::vector<double> girder_y;
  std::vector<GirderSection> girders;
  std::vector<double> x_lines, y_lines;  // X along the centre line (0 .. span, the supports among them) / 0 .. width (every girder_y)
  std::vector<double> supports;           // X of the support lines, ascending (empty: 0 and span)
  double overhang_left = 0.0, overhang_right = 0.0;  // the deck beyond the first / last support line
  bool continuous = true;
  double skew = 0.0;                      // radians, |skew| < pi/2
  // N/m per support line per girder (empty: rigid line supports).
  std::vector<std::vector<double>> bearing_stiffness;
  // N m/rad about the support line per support line per girder, 0 = pinned,
  // +inf = clamped (empty: every girder free to rotate on its support).
  std::vector<std::vector<double>> rotational_stiffness;
  std::vector<BridgeConfig::Segment> segments;  // girders' E, G, GJ x factor, girders' and slab's mass x mass_factor where the element's mid x is inside
  struct Diaphragm {
    double x = 0.0;  // centre-line X (a mesh line)
    GirderSection section;
  };
  std::vector<Diaphragm> diaphragms;
  bool hard_supports = true;  // false: w = 0 only on rigid support lines (the Kirchhoff plate's condition)
  bool support_long_edges = false;
};

class SlabGirderModel : public BridgeModel {
 public:
  explicit SlabGirderModel(const SlabGirderSpec& spec);
  double width() const override { return spec_.width; }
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
  double vertical_mass_fraction(const Vector& phi) const override;
  double vertical_reaction_sum(const Vector& d) const override { return reaction_.dot(d); }
  Vector uniform_load(double q) const override;
  Vector downward_unit() const override;

  int nx() const { return static_cast<int>(strip_column_.size()); }  // element strips along x
  int ny() const { return static_cast<int>(spec_.y_lines.size()) - 1; }
  const SlabGirderSpec& spec() const { return spec_; }
  // Plan x of the node of column c on row j.
  double node_x(int c, int j) const { return column_x_[c] + (spec_.y_lines[j] - spec_.width / 2) * tan_skew_; }

 private:
  int columns() const { return static_cast<int>(column_x_.size()); }
  int node(int c, int j) const { return c * (ny() + 1) + j; }
  // The value of global field f (u v w theta_x theta_y theta_z) of a node as
  // a combination of its model dofs (a skewed support node carries its
  // rotations as theta_n, theta_s): up to two (model dof, factor) terms.
  int model_terms(int node_id, int field, int dof[2], double factor[2]) const;
  // Adds c times the global field f of a node to a row over free dofs.
  void add_field(SparseRow* row, int node_id, int field, double c) const;
  int free_w(int node_id) const { return free_index_[6 * node_id + 2]; }
  // The rotational restraint of girder g's support at column c (0: none).
  double girder_rotational(int c, size_t g) const {
    return column_support_[c] < 0 || spec_.rotational_stiffness.empty()
               ? 0.0
               : spec_.rotational_stiffness[column_support_[c]][g];
  }
  // The rotation about the support line (theta_s) of a node as model-dof
  // terms: theta_s = sin theta_x + cos theta_y of the skew, or the node's own
  // theta_s dof where its rotations are in the (normal, tangent) basis.
  int support_line_rotation(int node_id, int dof[2], double factor[2]) const;
  Eigen::Matrix<double, 4, 2> element_coords(int s, int j) const;  // QuadCoords
  void element_nodes(int s, int j, int nodes[4]) const;
  int column_at(double x) const;  // first column on centre-line X = x; InputError if none
  bool locate(double x, double y, int* s, int* j, Eigen::Vector4d* shape) const;
  GirderSection girder_element_section(int g, int s) const;  // segments applied
  ShellSection slab_element_section(int s, int j) const;     // segments' mass factors applied
  // Every element with its matrices over global dofs (6 per node), its kind
  // (0 shell, 1 girder, 2 diaphragm) and, for a shell, its load-site index.
  template <class Fn> void for_each_element(Fn&& fn) const;
  std::vector<bool> Constraints();  // fixed model dofs (sets rotated_)
  void Assemble(int free_dofs);     // K, M and the reaction row

  SlabGirderSpec spec_;
  double tan_skew_ = 0.0;
  std::vector<double> column_x_;     // centre-line X of each column of nodes (a simple-span joint twice)
  std::vector<int> column_support_;  // support line of each column, -1 if none
  std::vector<int> strip_column_;    // left column of each element strip
  std::vector<int> girder_j_;
  std::vector<bool> rotated_;        // per node: rotations in the (normal, tangent) basis
  std::vector<int> free_index_;      // per model dof
  SparseRow reaction_;
};

}  // namespace brvean
