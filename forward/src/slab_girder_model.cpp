// Slab-on-girder finite-element model. See slab_girder_model.h.
#include "brvean/slab_girder_model.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "brvean/errors.h"
#include "girder_element.h"
#include "shell_element.h"

namespace brvean {
namespace {
enum Field { kU = 0, kV = 1, kW = 2, kTx = 3, kTy = 4, kTz = 5 };

int IndexOf(const std::vector<double>& lines, double v, double tol) {
  for (size_t i = 0; i < lines.size(); ++i)
    if (std::abs(lines[i] - v) <= tol) return static_cast<int>(i);
  return -1;
}
}  // namespace

SlabGirderModel::SlabGirderModel(const SlabGirderSpec& spec) : spec_(spec) {
  extent_ = BridgeExtent(spec.span);
  const double tol_y = 1e-9 * spec.width;
  for (double yg : spec.girder_y) {
    const int j = IndexOf(spec.y_lines, yg, tol_y);
    BRVEAN_CHECK(j >= 0, "girder line is not a mesh line");
    girder_j_.push_back(j);
  }
  const int nnodes = (nx() + 1) * (ny() + 1);

  // Constraints (see header): end lines w = theta_x = 0; in-plane rigid-body
  // restraints at the end-line node nearest the centre line.
  std::vector<bool> fixed(6 * nnodes, false);
  for (int j = 0; j <= ny(); ++j) {
    for (int i : {0, nx()}) {
      fixed[6 * node(i, j) + kW] = true;
      fixed[6 * node(i, j) + kTx] = true;
    }
  }
  if (spec.support_long_edges) {
    for (int i = 0; i <= nx(); ++i) {
      for (int j : {0, ny()}) {
        fixed[6 * node(i, j) + kW] = true;
        fixed[6 * node(i, j) + kTy] = true;
      }
    }
  }
  int j_mid = 0;
  for (int j = 0; j <= ny(); ++j)
    if (std::abs(spec.y_lines[j] - spec.width / 2) < std::abs(spec.y_lines[j_mid] - spec.width / 2))
      j_mid = j;
  fixed[6 * node(0, j_mid) + kU] = true;
  fixed[6 * node(0, j_mid) + kV] = true;
  fixed[6 * node(nx(), j_mid) + kV] = true;

  free_index_.assign(6 * nnodes, -1);
  int n = 0;
  for (int k = 0; k < 6 * nnodes; ++k)
    if (!fixed[k]) free_index_[k] = n++;

  // Triplets only for the non-zero entries of the element matrices (a flat
  // shell's membrane and bending do not couple, its mass is translational:
  // about half of K's and most of M's entries are exact zeros; sums of the
  // others are the same): the assembly, the peak of a large model's memory,
  // takes a third of what all 2 x 576 entries an element took.
  std::vector<Triplet> kt, mt;
  {
    const QuadCoords xy = element_coords(0, 0);
    const size_t elements = static_cast<size_t>(nx()) * ny();
    kt.reserve(elements * (ShellStiffness(xy, spec.deck).array() != 0.0).count() + spec.girders.size() * nx() * 144);
    mt.reserve(elements * (ShellConsistentMass(xy, spec.deck).array() != 0.0).count() + spec.girders.size() * nx() * 144);
  }
  Vector reaction = Vector::Zero(n);
  auto scatter = [&](const auto& ke, const auto& me, const std::vector<int>& full) {
    const int m = static_cast<int>(full.size());
    for (int a = 0; a < m; ++a) {
      const int ra = free_index_[full[a]];
      const bool vertical_support = ra < 0 && full[a] % 6 == kW;
      for (int b = 0; b < m; ++b) {
        const int cb = free_index_[full[b]];
        if (cb < 0) continue;
        if (ra >= 0) {
          if (ke(a, b) != 0.0) kt.emplace_back(ra, cb, ke(a, b));
          if (me(a, b) != 0.0) mt.emplace_back(ra, cb, me(a, b));
        } else if (vertical_support) {
          reaction(cb) += ke(a, b);  // w is upward: reaction = (K d) at the support dof
        }
      }
    }
  };

  for (int i = 0; i < nx(); ++i) {
    for (int j = 0; j < ny(); ++j) {
      const QuadCoords xy = element_coords(i, j);
      const ShellMatrix ke = ShellStiffness(xy, spec.deck);
      const ShellMatrix me = ShellConsistentMass(xy, spec.deck);
      const int nodes[4] = {node(i, j), node(i + 1, j), node(i + 1, j + 1), node(i, j + 1)};
      std::vector<int> full;
      for (int a : nodes)
        for (int f = 0; f < 6; ++f) full.push_back(6 * a + f);
      scatter(ke, me, full);
    }
  }
  for (size_t g = 0; g < spec.girders.size(); ++g) {
    const int j = girder_j_[g];
    for (int i = 0; i < nx(); ++i) {
      const double l = spec.x_lines[i + 1] - spec.x_lines[i];
      const GirderMatrix ke = GirderStiffness(l, spec.girders[g]);
      const GirderMatrix me = GirderConsistentMass(l, spec.girders[g]);
      std::vector<int> full;
      for (int a : {node(i, j), node(i + 1, j)})
        for (int f = 0; f < 6; ++f) full.push_back(6 * a + f);
      scatter(ke, me, full);
    }
  }
  stiffness_.resize(n, n);
  stiffness_.setFromTriplets(kt.begin(), kt.end());
  std::vector<Triplet>().swap(kt);
  mass_.resize(n, n);
  mass_.setFromTriplets(mt.begin(), mt.end());
  std::vector<Triplet>().swap(mt);
  // Element blocks couple fields that do not interact (membrane/bending, mass
  // of different fields): drop the exact zeros, so products in the time loop
  // touch only real entries.
  stiffness_.prune(0.0, 0.0);
  mass_.prune(0.0, 0.0);
  for (int k = 0; k < n; ++k) reaction_.add(k, reaction(k));
}

std::string SlabGirderModel::description() const {
  std::ostringstream s;
  s << "slab-on-girder, " << nx() << " x " << ny() << " shell elements, "
    << spec_.girders.size() << " eccentric girders, " << dof_count() << " dofs";
  return s.str();
}

QuadCoords SlabGirderModel::element_coords(int i, int j) const {
  QuadCoords xy;
  const auto& xs = spec_.x_lines;
  const auto& ys = spec_.y_lines;
  xy << xs[i], ys[j], xs[i + 1], ys[j], xs[i + 1], ys[j + 1], xs[i], ys[j + 1];
  return xy;
}

int SlabGirderModel::x_line_at(double x) const {
  const int i = IndexOf(spec_.x_lines, x, 1e-9 * extent_.length());
  BRVEAN_CHECK(i >= 0, "x = " + std::to_string(x) + " is not a mesh line");
  return i;
}

bool SlabGirderModel::locate(double x, double y, int* i, int* j, Eigen::Vector4d* shape) const {
  const auto& xs = spec_.x_lines;
  const auto& ys = spec_.y_lines;
  if (x < xs.front() || x > xs.back() || y < ys.front() || y > ys.back()) return false;
  *i = std::clamp(static_cast<int>(std::upper_bound(xs.begin(), xs.end(), x) - xs.begin()) - 1, 0,
                  nx() - 1);
  *j = std::clamp(static_cast<int>(std::upper_bound(ys.begin(), ys.end(), y) - ys.begin()) - 1, 0,
                  ny() - 1);
  return ShellShapeAt(element_coords(*i, *j), x, y, shape);
}

LoadSite SlabGirderModel::vertical_load(double x, double y) const {
  LoadSite site;
  int i = 0, j = 0;
  Eigen::Vector4d n;
  if (!locate(x, y, &i, &j, &n)) return site;
  site.on_bridge = true;
  site.element = i * ny() + j;
  site.element_load.assign(n.data(), n.data() + 4);
  const int nodes[4] = {node(i, j), node(i + 1, j), node(i + 1, j + 1), node(i, j + 1)};
  // Downward unit force on upward w dofs: -N_a (Eq. 16 of the seed paper).
  for (int a = 0; a < 4; ++a) site.load.add(free_dof(nodes[a], kW), -n(a));
  return site;
}

ResponseFunctional SlabGirderModel::deflection(double x, double y) const {
  ResponseFunctional r;
  r.row = vertical_load(x, y).load;  // downward deflection = -sum N_a w_a
  return r;
}

ResponseFunctional SlabGirderModel::section_moment(double x) const {
  // Free body left of the cut x_c: the elements of the column just left of it
  // exert at the cut nodes the forces K_e d_e. Their moment about the y axis
  // through the cut at deck mid-plane, (r x F)_y = r_z F_x - r_x F_z + m_y with
  // r_x = 0, is minus the sagging moment. Loads at cut nodes are vertical and
  // have no lever arm, and the net axial force of the section is zero (no
  // horizontal restraint takes load), so the reference height does not matter.
  ResponseFunctional r;
  const int ic = x_line_at(x);
  if (ic == 0 || ic == nx()) return r;
  const int i = ic - 1;
  for (int j = 0; j < ny(); ++j) {
    const ShellMatrix ke = ShellStiffness(element_coords(i, j), spec_.deck);
    const int nodes[4] = {node(i, j), node(i + 1, j), node(i + 1, j + 1), node(i, j + 1)};
    for (int a : {1, 2}) {  // local nodes on the cut
      for (int b = 0; b < 4; ++b)
        for (int f = 0; f < 6; ++f) r.row.add(free_dof(nodes[b], f), -ke(6 * a + kTy, 6 * b + f));
    }
  }
  for (size_t g = 0; g < spec_.girders.size(); ++g) {
    const GirderSection& sec = spec_.girders[g];
    const double l = spec_.x_lines[ic] - spec_.x_lines[i];
    const GirderMatrix kt = GirderCentroidStiffness(l, sec) * GirderOffsetTransform(sec.eccentricity);
    const int nodes[2] = {node(i, girder_j_[g]), node(ic, girder_j_[g])};
    for (int b = 0; b < 2; ++b) {
      for (int f = 0; f < 6; ++f) {
        // centroid end force at the cut: m_y and F_x acting at r_z = -e
        const double c = -(kt(6 + kTy, 6 * b + f) - sec.eccentricity * kt(6 + kU, 6 * b + f));
        r.row.add(free_dof(nodes[b], f), c);
      }
    }
  }
  return r;
}

ResponseFunctional SlabGirderModel::gauge_strain(double x, const std::vector<int>& girders) const {
  // Bottom-fibre strain of each girder element: centroid axial strain plus
  // bending, eps = u_,x - (e + c) theta_y,x over the deck-node dofs (the
  // bottom fibre lies e + c below the deck mid-plane). Constant per element;
  // the gauge takes the mean of the elements either side of the mesh line and
  // the mean over the listed girders (the series circuit of Table 3).
  ResponseFunctional r;
  const int ic = x_line_at(x);
  const double weight_girder = 1.0 / static_cast<double>(girders.size());
  for (int g : girders) {
    const GirderSection& sec = spec_.girders.at(g);
    std::vector<int> elements;
    if (ic > 0) elements.push_back(ic - 1);
    if (ic < nx()) elements.push_back(ic);
    const double w = weight_girder / static_cast<double>(elements.size());
    for (int i : elements) {
      const double l = spec_.x_lines[i + 1] - spec_.x_lines[i];
      const int n0 = node(i, girder_j_[g]), n1 = node(i + 1, girder_j_[g]);
      const double depth = sec.eccentricity + sec.bottom_fibre;
      r.row.add(free_dof(n1, kU), w / l);
      r.row.add(free_dof(n0, kU), -w / l);
      r.row.add(free_dof(n1, kTy), -w * depth / l);
      r.row.add(free_dof(n0, kTy), w * depth / l);
    }
  }
  return r;
}

BridgeModel::DeckField SlabGirderModel::deck_deflection(const Vector& d) const {
  DeckField field;
  for (int i = 0; i <= nx(); ++i) {
    for (int j = 0; j <= ny(); ++j) {
      field.x.push_back(spec_.x_lines[i]);
      field.y.push_back(spec_.y_lines[j]);
      const int k = free_dof(node(i, j), kW);
      field.w.push_back(k >= 0 ? -d(k) : 0.0);
    }
  }
  return field;
}

double SlabGirderModel::vertical_mass_fraction(const Vector& phi) const {
  Vector phi_w = Vector::Zero(phi.size());
  for (int n = 0; n < (nx() + 1) * (ny() + 1); ++n) {
    const int k = free_dof(n, kW);
    if (k >= 0) phi_w(k) = phi(k);
  }
  const double total = phi.dot(mass_ * phi);
  return total > 0 ? phi_w.dot(mass_ * phi_w) / total : 0.0;
}

Vector SlabGirderModel::uniform_load(double q) const {
  Vector f = Vector::Zero(dof_count());
  for (int i = 0; i < nx(); ++i) {
    for (int j = 0; j < ny(); ++j) {
      const Eigen::Vector4d fe = ShellPressureLoad(element_coords(i, j), q);
      const int nodes[4] = {node(i, j), node(i + 1, j), node(i + 1, j + 1), node(i, j + 1)};
      for (int a = 0; a < 4; ++a) {
        const int k = free_dof(nodes[a], kW);
        if (k >= 0) f(k) -= fe(a);  // downward pressure on upward w
      }
    }
  }
  return f;
}

Vector SlabGirderModel::downward_unit() const {
  Vector u = Vector::Zero(dof_count());
  for (int n = 0; n < (nx() + 1) * (ny() + 1); ++n)
    if (free_dof(n, kW) >= 0) u(free_dof(n, kW)) = -1.0;  // w is upward
  return u;
}

ResponseFunctional SlabGirderModel::support_reaction(int, double, double) const {
  throw InputError("outputs.reactions: support reactions are not yet available for slab_on_girder bridges (beam only)");
}

}  // namespace brvean
