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
  extent_ = BridgeExtent(spec.span);
  const int nodes = static_cast<int>(spec.x_lines.size());
  BRVEAN_CHECK(nodes >= 2, "beam needs two nodes");
  free_index_.assign(2 * nodes, -1);
  int n = 0;
  for (int i = 0; i < nodes; ++i) {
    if (i != 0 && i != nodes - 1) free_index_[2 * i] = n++;
    free_index_[2 * i + 1] = n++;
  }
  std::vector<Triplet> kt, mt;
  Vector reaction = Vector::Zero(n);
  for (int e = 0; e + 1 < nodes; ++e) {
    const double h = spec.x_lines[e + 1] - spec.x_lines[e];
    const Eigen::Matrix4d ke = HermiteStiffness(spec.flexural_rigidity, h);
    const Eigen::Matrix4d me = HermiteMass(spec.mass_per_length, h);
    const int full[4] = {2 * e, 2 * e + 1, 2 * e + 2, 2 * e + 3};
    for (int a = 0; a < 4; ++a) {
      const int ra = free_index_[full[a]];
      for (int b = 0; b < 4; ++b) {
        const int cb = free_index_[full[b]];
        if (ra >= 0 && cb >= 0) {
          kt.emplace_back(ra, cb, ke(a, b));
          mt.emplace_back(ra, cb, me(a, b));
        }
        // Constrained w at a support: the upward reaction is -(K d) there.
        if (ra < 0 && cb >= 0) reaction(cb) -= ke(a, b);
      }
    }
  }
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

std::string BeamModel::description() const {
  std::ostringstream s;
  s << "Euler-Bernoulli beam, " << spec_.x_lines.size() - 1 << " Hermite elements, "
    << dof_count() << " dofs";
  return s.str();
}

int BeamModel::element_at(double x, double* s) const {
  const auto& xs = spec_.x_lines;
  int e = static_cast<int>(std::upper_bound(xs.begin(), xs.end(), x) - xs.begin()) - 1;
  e = std::clamp(e, 0, static_cast<int>(xs.size()) - 2);
  *s = std::clamp((x - xs[e]) / (xs[e + 1] - xs[e]), 0.0, 1.0);
  return e;
}

int BeamModel::node_at(double x) const {
  const auto& xs = spec_.x_lines;
  const double tol = 1e-9 * extent_.length();
  for (size_t i = 0; i < xs.size(); ++i)
    if (std::abs(xs[i] - x) <= tol) return static_cast<int>(i);
  throw InternalError("x = " + std::to_string(x) + " is not a beam node");
}

Eigen::Matrix4d BeamModel::element_stiffness(int e) const {
  return HermiteStiffness(spec_.flexural_rigidity, spec_.x_lines[e + 1] - spec_.x_lines[e]);
}

LoadSite BeamModel::vertical_load(double x, double) const {
  LoadSite site;
  if (!extent_.contains(x)) return site;
  double s = 0;
  const int e = element_at(x, &s);
  const double h = spec_.x_lines[e + 1] - spec_.x_lines[e];
  const Eigen::Vector4d n = HermiteShape(s, h);
  site.on_bridge = true;
  site.element = e;
  site.element_load.assign(n.data(), n.data() + 4);
  const int full[4] = {2 * e, 2 * e + 1, 2 * e + 2, 2 * e + 3};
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
  const int c = node_at(x);
  if (c == 0 || c + 1 == static_cast<int>(spec_.x_lines.size())) return r;  // support: M = 0
  // Left element's end moment at its right node: m2 = (K_e d_e - f_e)_3 =
  // EI w''(x_c) = -M_sagging (w downward), so M = -(K_e d_e)_3 + f_e,3.
  const int e = c - 1;
  const Eigen::Matrix4d ke = element_stiffness(e);
  const int full[4] = {2 * e, 2 * e + 1, 2 * e + 2, 2 * e + 3};
  for (int b = 0; b < 4; ++b) r.row.add(free_index_[full[b]], -ke(3, b));
  r.cut_element = e;
  r.cut_load_index = 3;
  r.load_scale = 1.0;
  return r;
}

ResponseFunctional BeamModel::gauge_strain(double x, const std::vector<int>&) const {
  ResponseFunctional r = section_moment(x);
  const double scale = spec_.bottom_fibre / spec_.flexural_rigidity;
  for (double& v : r.row.value) v *= scale;
  r.load_scale *= scale;
  return r;
}

BridgeModel::DeckField BeamModel::deck_deflection(const Vector& d) const {
  DeckField f;
  for (size_t i = 0; i < spec_.x_lines.size(); ++i) {
    f.x.push_back(spec_.x_lines[i]);
    f.y.push_back(0.0);
    const int k = free_index_[2 * i];
    f.w.push_back(k >= 0 ? d(k) : 0.0);
  }
  return f;
}

Vector BeamModel::uniform_load(double q) const {
  Vector f = Vector::Zero(dof_count());
  for (size_t e = 0; e + 1 < spec_.x_lines.size(); ++e) {
    const double h = spec_.x_lines[e + 1] - spec_.x_lines[e];
    const double fe[4] = {q * h / 2, q * h * h / 12, q * h / 2, -q * h * h / 12};
    for (int a = 0; a < 4; ++a) {
      const int k = free_index_[2 * e + a];
      if (k >= 0) f(k) += fe[a];
    }
  }
  return f;
}

Vector BeamModel::downward_unit() const {
  Vector u = Vector::Zero(dof_count());
  for (size_t i = 0; i < spec_.x_lines.size(); ++i)
    if (free_index_[2 * i] >= 0) u(free_index_[2 * i]) = 1.0;  // w is downward
  return u;
}

}  // namespace brvean
