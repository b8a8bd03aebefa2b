// Slab-on-girder deck (section 2 and 6.1 of the seed paper): a rectilinear
// mesh of flat shell elements stiffened by eccentric beam elements along each
// girder line (girder lines are mesh lines).
//
// Supports (simply supported span): on the end lines x = 0 and x = span every
// deck node has w = 0 and theta_x = 0 (a line support with a stiff end
// diaphragm, the "hard" simply supported condition of a plate edge); theta_y is
// free. In-plane, only the three rigid-body motions are removed: u and v at the
// end-line node nearest the deck centre line at x = 0, and v at the same node
// at x = span. So the span is free to rotate and to extend: no arching force.
// `support_long_edges` adds w = 0, theta_y = 0 on y = 0 and y = width (a plate
// simply supported on all four edges, for verification).
#pragma once

#include "brvean/bridge_model.h"
#include "brvean/sections.h"

namespace brvean {

struct SlabGirderSpec {
  double span = 0.0;
  double width = 0.0;
  ShellSection deck;
  std::vector<double> girder_y;
  std::vector<GirderSection> girders;
  std::vector<double> x_lines, y_lines;  // include 0, span / 0, width and every girder_y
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
  ResponseFunctional gauge_strain(double x, const std::vector<int>& girders) const override;
  // Not yet for the deck (the beam has them): InputError.
  ResponseFunctional support_reaction(int k, double alpha, double beta) const override;
  DeckField deck_deflection(const Vector& d) const override;
  double vertical_mass_fraction(const Vector& phi) const override;
  double vertical_reaction_sum(const Vector& d) const override { return reaction_.dot(d); }
  Vector uniform_load(double q) const override;
  Vector downward_unit() const override;

  int nx() const { return static_cast<int>(spec_.x_lines.size()) - 1; }
  int ny() const { return static_cast<int>(spec_.y_lines.size()) - 1; }
  const SlabGirderSpec& spec() const { return spec_; }

 private:
  int node(int i, int j) const { return i * (ny() + 1) + j; }
  int free_dof(int node_id, int field) const { return free_index_[6 * node_id + field]; }
  Eigen::Matrix<double, 4, 2> element_coords(int i, int j) const;  // QuadCoords
  int girder_line(int g) const { return girder_j_[g]; }
  int x_line_at(double x) const;  // throws InputError if x is not a mesh line
  bool locate(double x, double y, int* i, int* j, Eigen::Vector4d* shape) const;

  SlabGirderSpec spec_;
  std::vector<int> girder_j_;
  std::vector<int> free_index_;
  SparseRow reaction_;
};

}  // namespace brvean
