// Hermite Euler-Bernoulli beam model. See beam_model.h.
#include "brvean/beam_model.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "brvean/errors.h"

namespace brvean {
namespace {

Eigen::Matrix4d HermiteStiffness(double ei, double h) {
  Eigen::Matrix4d k;
  k << 12, 6 * h, -12, 6 * h, 6 * h, 4 * h * h, -6 * h, 2 * h * h, -12, -6 * h, 12, -6 * h, 6 * h,
      2 * h * h, -6 * h, 4 * h * h;
  return k * (ei / (h * h * h));
}

Eigen::Matrix4d HermiteMass(double m, double h) {
  Eigen::Matrix4d k;
  k << 156, 22 * h, 54, -13 * h, 22 * h, 4 * h * h, 13 * h, -3 * h * h, 54, 13 * h, 156, -22 * h,
      -13 * h, -3 * h * h, -22 * h, 4 * h * h;
  return k * (m * h / 420.0);
}

Eigen::Vector4d HermiteShape(double s, double h) {
  return Eigen::Vector4d(1 - 3 * s * s + 2 * s * s * s, h * (s - 2 * s * s + s * s * s),
                         3 * s * s - 2 * s * s * s, h * (-s * s + s * s * s));
}

}  // namespace

BeamModel::BeamModel(const BeamSpec& spec) : spec_(spec) {
  if (spec_.supports.empty()) spec_.supports = {0.0, spec.span};
  {
    std::vector<double> spans;
    for (size_t k = 1; k < spec_.supports.size(); ++k) spans.push_back(spec_.supports[k] - spec_.supports[k - 1]);
    extent_ = BridgeExtent(spans, 0.0, spec.overhang_left, spec.overhang_right);
  }
  BRVEAN_CHECK(spec.x_lines.size() >= 2, "beam needs two nodes");
  // Nodes: the mesh lines, a simple-span joint twice (the left span's end,
  // then the right span's start); the support line of each.
  const double tol = 1e-9 * extent_.length();
  const int lines = static_cast<int>(spec_.supports.size());
  for (double x : spec.x_lines) {
    int line = -1;
    for (int k = 0; k < lines; ++k)
      if (std::abs(x - spec_.supports[k]) <= tol) line = k;
    const bool joint = line > 0 && line + 1 < lines && !spec.continuous;
    for (int copy = 0; copy < (joint ? 2 : 1); ++copy) {
      node_x_.push_back(x);
      node_support_.push_back(line);
    }
  }
  const int nodes = static_cast<int>(node_x_.size());
  for (int i = 0; i + 1 < nodes; ++i)
    if (node_x_[i + 1] > node_x_[i]) {
      element_node_.push_back(i);
      element_x_.push_back(node_x_[i]);
      // Segment ends are mesh lines: an element is inside a segment or not.
      const double mid = 0.5 * (node_x_[i] + node_x_[i + 1]);
      double ei = spec.flexural_rigidity, m = spec.mass_per_length;
      for (const auto& seg : spec.segments)
        if (mid > seg.from && mid < seg.to) ei *= seg.stiffness_factor, m *= seg.mass_factor;
      element_ei_.push_back(ei);
      element_mass_.push_back(m);
    }
  free_index_.assign(2 * nodes, -1);
  int n = 0;
  for (int i = 0; i < nodes; ++i) {
    if (node_support_[i] < 0 || node_bearing(i) > 0) free_index_[2 * i] = n++;
    if (!std::isinf(node_rotational(i))) free_index_[2 * i + 1] = n++;  // clamped: the slope held
  }
  std::vector<Triplet> kt, mt;
  Vector reaction = Vector::Zero(n);
  for (size_t e = 0; e < element_node_.size(); ++e) {
    const double h = element_length(static_cast<int>(e));
    const Eigen::Matrix4d ke = HermiteStiffness(element_ei(static_cast<int>(e)), h);
    const Eigen::Matrix4d me = HermiteMass(element_mass_[e], h);
    int full[4];
    element_dofs(static_cast<int>(e), full);
    for (int a = 0; a < 4; ++a) {
      const int ra = free_index_[full[a]];
      for (int b = 0; b < 4; ++b) {
        const int cb = free_index_[full[b]];
        if (ra >= 0 && cb >= 0) {
          kt.emplace_back(ra, cb, ke(a, b));
          mt.emplace_back(ra, cb, me(a, b));
        }
        // Constrained w at a support: the upward reaction is -(K d) there
        // (a clamped slope's row is a moment, not a reaction).
        if (ra < 0 && cb >= 0 && full[a] % 2 == 0) reaction(cb) -= ke(a, b);
      }
    }
  }
  // Bearings: a spring to the ground under the node, its force k w upward.
  for (int i = 0; i < nodes; ++i)
    if (const double k = node_bearing(i); k > 0) {
      kt.emplace_back(free_index_[2 * i], free_index_[2 * i], k);
      reaction(free_index_[2 * i]) += k;
    }
  // Rotational springs: a moment k theta resisting the slope (a support's
  // partial fixity); a clamped slope has no dof.
  for (int i = 0; i < nodes; ++i)
    if (const double k = node_rotational(i); k > 0 && std::isfinite(k))
      kt.emplace_back(free_index_[2 * i + 1], free_index_[2 * i + 1], k);
  stiffness_.resize(n, n);
  stiffness_.setFromTriplets(kt.begin(), kt.end());
  mass_.resize(n, n);
  mass_.setFromTriplets(mt.begin(), mt.end());
  // Element blocks couple fields that do not interact (membrane/bending, mass
  // of different fields): drop the exact zeros, so products in the time loop
  // touch only real entries.
  stiffness_.prune(0.0, 0.0);
  mass_.prune(0.0, 0.0);
  for (int i = 0; i < n; ++i) reaction_.add(i, reaction(i));
}

ResponseFunctional BeamModel::support_reaction(int k, double alpha, double beta) const {
  if (k < 0 || k >= static_cast<int>(spec_.supports.size()))
    throw InputError("reaction: support " + std::to_string(k) + " does not exist (the bridge has " +
                     std::to_string(spec_.supports.size()) + " support lines, 0 .. " +
                     std::to_string(spec_.supports.size() - 1) + ")");
  ResponseFunctional r;
  for (int node = 0; node < static_cast<int>(node_x_.size()); ++node) {
    if (node_support_[node] != k) continue;
    if (const double kb = node_bearing(node); kb > 0) {  // the bearing's spring force, upward for w downward
      r.row.add(free_dof(node, 0), kb);
      continue;
    }
    // Rigid: the support dof's equation of the unconstrained system,
    // R = f_s - (K d + C v + M a)_s with C = alpha M + beta K, over the
    // elements that meet at the node (f_s: the loads' share through their
    // shape functions, read by the cuts).
    for (int e = 0; e < static_cast<int>(element_node_.size()); ++e) {
      const int left = element_node_[e];
      if (left != node && left + 1 != node) continue;
      const int a = left == node ? 0 : 2;
      const double h = element_length(e);
      const Eigen::Matrix4d ke = HermiteStiffness(element_ei(e), h);
      const Eigen::Matrix4d me = HermiteMass(element_mass_[e], h);
      int full[4];
      element_dofs(e, full);
      for (int b = 0; b < 4; ++b) {
        r.row.add(free_index_[full[b]], -ke(a, b));
        r.row_velocity.add(free_index_[full[b]], -(alpha * me(a, b) + beta * ke(a, b)));
        r.row_acceleration.add(free_index_[full[b]], -me(a, b));
      }
      r.cuts.push_back({e, a, 1.0});
    }
  }
  return r;
}

std::string BeamModel::description() const {
  std::ostringstream s;
  s << "Euler-Bernoulli beam, ";
  if (extent_.span_count() > 1)
    s << extent_.span_count() << (spec_.continuous ? " continuous" : " simple") << " spans, ";
  s << element_node_.size() << " Hermite elements, "
    << dof_count() << " dofs";
  return s.str();
}

int BeamModel::element_at(double x, double* s) const {
  int e = static_cast<int>(std::upper_bound(element_x_.begin(), element_x_.end(), x) - element_x_.begin()) - 1;
  e = std::clamp(e, 0, static_cast<int>(element_x_.size()) - 1);
  *s = std::clamp((x - element_x_[e]) / element_length(e), 0.0, 1.0);
  return e;
}

int BeamModel::section_node(double x) const {
  const double tol = 1e-9 * extent_.length();
  for (size_t i = 0; i < node_x_.size(); ++i)
    if (std::abs(node_x_[i] - x) <= tol) {
      // The beam's first and last nodes (a support's or an overhang's tip)
      // and the spans' ends at a simple-span joint carry no moment unless
      // a rotational restraint holds them; a support with an overhang
      // beyond it is an interior node.
      const int line = node_support_[i];
      const bool first_or_last = i == 0 || i + 1 == node_x_.size();
      const bool joint = line > 0 && line + 1 < static_cast<int>(spec_.supports.size()) && !spec_.continuous;
      const bool free_end = (first_or_last || joint) && node_rotational(static_cast<int>(i)) == 0.0;
      return free_end ? -1 : static_cast<int>(i);
    }
  throw InternalError("x = " + std::to_string(x) + " is not a beam node");
}

LoadSite BeamModel::vertical_load(double x, double) const {
  LoadSite site;
  if (!extent_.contains(x)) return site;
  double s = 0;
  const int e = element_at(x, &s);
  const double h = element_length(e);
  const Eigen::Vector4d n = HermiteShape(s, h);
  site.on_bridge = true;
  site.element = e;
  site.element_load.assign(n.data(), n.data() + 4);
  int full[4];
  element_dofs(e, full);
  site.load.index.reserve(4);
  site.load.value.reserve(4);
  for (int a = 0; a < 4; ++a) site.load.add(free_index_[full[a]], n(a));
  return site;
}

ResponseFunctional BeamModel::deflection(double x, double y) const {
  ResponseFunctional r;
  r.row = vertical_load(x, y).load;  // reciprocity: same shape functions
  return r;
}

ResponseFunctional BeamModel::section_moment(double x) const {
  ResponseFunctional r;
  const int c = section_node(x);
  if (c < 0) return r;  // a free end: M = 0
  if (c == 0) {
    // The first end, restrained: the right element's end moment at its left
    // node, m1 = (K_e d_e - f_e)_1 = -EI w''(0) = M_sagging (the restraint's
    // hogging moment is negative).
    const Eigen::Matrix4d ke = HermiteStiffness(element_ei(0), element_length(0));
    int full[4];
    element_dofs(0, full);
    for (int b = 0; b < 4; ++b) r.row.add(free_index_[full[b]], ke(1, b));
    r.cuts.push_back({0, 1, -1.0});
    return r;
  }
  // Left element's end moment at its right node: m2 = (K_e d_e - f_e)_3 =
  // EI w''(x_c) = -M_sagging (w downward), so M = -(K_e d_e)_3 + f_e,3. Over a
  // continuous pier it is the hogging moment (negative); beside a rotational
  // spring over a pier, the moment just left of the support.
  int e = 0;
  while (element_node_[e] + 1 != c) ++e;
  const Eigen::Matrix4d ke = HermiteStiffness(element_ei(e), element_length(e));
  int full[4];
  element_dofs(e, full);
  for (int b = 0; b < 4; ++b) r.row.add(free_index_[full[b]], -ke(3, b));
  r.cuts.push_back({e, 3, 1.0});
  return r;
}

int BeamModel::node_at(double x) const {
  const double tol = 1e-9 * extent_.length();
  for (size_t i = 0; i < node_x_.size(); ++i)
    if (std::abs(node_x_[i] - x) <= tol) return static_cast<int>(i);
  throw InternalError("x = " + std::to_string(x) + " is not a beam node");
}

ResponseFunctional BeamModel::section_shear(double x) const {
  // Element end forces p = K_e d_e - f_e (w downward) are what the rest of
  // the beam exerts on the element. Left of the cut the right part pushes
  // the left element's right node down by V: V = p_3 = (K_e d_e)_3 - N_3 P.
  // At the first node there is no left element: the right element's left
  // node is pushed down by the support side with p_1 = -V, so
  // V = -(K_e d_e)_1 + N_1 P.
  ResponseFunctional r;
  const int i = node_at(x);
  int e = 0, a = 0;
  double sign = 1.0;
  if (i == 0) {
    sign = -1.0;
  } else {
    while (element_node_[e] + 1 != i) ++e;
    a = 2;
  }
  const Eigen::Matrix4d ke = HermiteStiffness(element_ei(e), element_length(e));
  int full[4];
  element_dofs(e, full);
  for (int b = 0; b < 4; ++b) r.row.add(free_index_[full[b]], sign * ke(a, b));
  r.cuts.push_back({e, a, -sign});
  return r;
}

ResponseFunctional BeamModel::rotation(double x, double) const {
  // The slope dof is d w / d x of the downward w: the output's sign. A
  // clamped slope has no dof (0).
  ResponseFunctional r;
  r.row.add(free_dof(node_at(x), 1), 1.0);
  return r;
}

std::vector<BridgeModel::MeshLine> BeamModel::mesh_lines() const {
  std::vector<MeshLine> lines;
  for (double x : node_x_)
    if (lines.empty() || x > lines.back().x) lines.push_back({x, {x}, {0.0}});
  return lines;
}

ResponseFunctional BeamModel::gauge_strain(double x, const std::vector<int>&) const {
  ResponseFunctional r = section_moment(x);
  // strain = M c / EI with the EI of the element the moment is read from (the
  // left one; at a segment end, the segment left of x).
  const double ei = r.cuts.empty() ? spec_.flexural_rigidity : element_ei(r.cuts.front().element);
  const double scale = spec_.bottom_fibre / ei;
  for (double& v : r.row.value) v *= scale;
  for (auto& cut : r.cuts) cut.scale *= scale;
  return r;
}

BridgeModel::DeckField BeamModel::deck_deflection(const Vector& d) const {
  DeckField f;
  for (size_t i = 0; i < node_x_.size(); ++i) {
    f.x.push_back(node_x_[i]);
    f.y.push_back(0.0);
    const int k = free_index_[2 * i];
    f.w.push_back(k >= 0 ? d(k) : 0.0);
  }
  return f;
}

Vector BeamModel::uniform_load(double q) const {
  Vector f = Vector::Zero(dof_count());
  for (size_t e = 0; e < element_node_.size(); ++e) {
    const double h = element_length(static_cast<int>(e));
    const double fe[4] = {q * h / 2, q * h * h / 12, q * h / 2, -q * h * h / 12};
    int full[4];
    element_dofs(static_cast<int>(e), full);
    for (int a = 0; a < 4; ++a) {
      const int k = free_index_[full[a]];
      if (k >= 0) f(k) += fe[a];
    }
  }
  return f;
}

Vector BeamModel::downward_unit() const {
  Vector u = Vector::Zero(dof_count());
  for (size_t i = 0; i < node_x_.size(); ++i)
    if (free_index_[2 * i] >= 0) u(free_index_[2 * i]) = 1.0;  // w is downward
  return u;
}

}  // namespace brvean
