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

// A beam element along the plan direction (c, s) from one deck node to the
// next: the x-directed girder matrices turned by the angle, per node the
// local dofs u' = c u + s v, v' = -s u + c v, w' = w, theta_x' = c theta_x +
// s theta_y, theta_y' = -s theta_x + c theta_y, theta_z' = theta_z
// (K = T^T K' T). The rigid link to the centroid is in the local frame, so
// the centroid lies e below the deck along the element as for a girder.
GirderMatrix TurnedGirder(const GirderMatrix& local, double c, double s) {
  GirderMatrix t = GirderMatrix::Zero();
  for (int a = 0; a < 2; ++a) {
    const int o = 6 * a;
    t(o + kU, o + kU) = c, t(o + kU, o + kV) = s;
    t(o + kV, o + kU) = -s, t(o + kV, o + kV) = c;
    t(o + kW, o + kW) = 1;
    t(o + kTx, o + kTx) = c, t(o + kTx, o + kTy) = s;
    t(o + kTy, o + kTx) = -s, t(o + kTy, o + kTy) = c;
    t(o + kTz, o + kTz) = 1;
  }
  return t.transpose() * local * t;
}
}  // namespace

SlabGirderModel::SlabGirderModel(const SlabGirderSpec& spec) : spec_(spec) {
  if (spec_.supports.empty()) spec_.supports = {0.0, spec.span};
  BRVEAN_CHECK(std::abs(spec.skew) < 1.4, "skew out of range");
  tan_skew_ = std::tan(spec.skew);
  {
    std::vector<double> spans;
    for (size_t k = 1; k < spec_.supports.size(); ++k) spans.push_back(spec_.supports[k] - spec_.supports[k - 1]);
    extent_ = BridgeExtent(spans, std::abs(tan_skew_) * spec.width / 2, spec.overhang_left, spec.overhang_right);
  }
  const double tol_y = 1e-9 * spec.width;
  for (double yg : spec.girder_y) {
    const int j = IndexOf(spec.y_lines, yg, tol_y);
    BRVEAN_CHECK(j >= 0, "girder line is not a mesh line");
    girder_j_.push_back(j);
  }
  // Columns of nodes: the mesh lines, a simple-span joint twice (the left
  // span's end, then the right span's start); element strips between
  // columns of different X.
  const int lines = static_cast<int>(spec_.supports.size());
  const double tol_x = 1e-9 * extent_.length();
  for (double x : spec.x_lines) {
    const int line = IndexOf(spec_.supports, x, tol_x);
    const bool joint = line > 0 && line + 1 < lines && !spec.continuous;
    for (int copy = 0; copy < (joint ? 2 : 1); ++copy) {
      column_x_.push_back(x);
      column_support_.push_back(line);
    }
  }
  for (int c = 0; c + 1 < columns(); ++c)
    if (column_x_[c + 1] > column_x_[c]) strip_column_.push_back(c);
  BRVEAN_CHECK(nx() >= 1 && ny() >= 1, "deck needs at least one element");
  const int nnodes = columns() * (ny() + 1);
  const std::vector<bool> fixed = Constraints();
  free_index_.assign(6 * nnodes, -1);
  int n = 0;
  for (int k = 0; k < 6 * nnodes; ++k)
    if (!fixed[k]) free_index_[k] = n++;

  Assemble(n);
}

std::vector<bool> SlabGirderModel::Constraints() {
  const SlabGirderSpec& spec = spec_;
  const int nnodes = columns() * (ny() + 1);
  const bool bearings = !spec.bearing_stiffness.empty();

  // Constraints (see header).
  rotated_.assign(nnodes, false);
  std::vector<bool> fixed(6 * nnodes, false);
  for (int c = 0; c < columns(); ++c) {
    if (column_support_[c] < 0 || bearings) continue;
    for (int j = 0; j <= ny(); ++j) {
      const int n = node(c, j);
      fixed[6 * n + kW] = true;
      if (!spec.hard_supports) continue;
      rotated_[n] = tan_skew_ != 0.0;
      fixed[6 * n + kTx] = true;  // theta_x, or theta_n on a rotated node
    }
  }
  if (spec.support_long_edges) {
    for (int c = 0; c < columns(); ++c) {
      for (int j : {0, ny()}) {
        const int n = node(c, j);
        fixed[6 * n + kW] = true;
        if (!spec.hard_supports) continue;
        fixed[6 * n + kTy] = true;  // theta_y, or (with theta_n fixed) theta_s on a rotated corner
      }
    }
  }
  // Clamped girder supports hold theta_s, the rotation about the support line:
  // on a skewed deck the node's rotations turn into the (normal, tangent)
  // basis (a change of basis only, where theta_n stays free).
  for (int c = 0; c < columns(); ++c)
    for (size_t g = 0; g < girder_j_.size(); ++g)
      if (std::isinf(girder_rotational(c, g))) {
        const int n = node(c, girder_j_[g]);
        rotated_[n] = tan_skew_ != 0.0;
        fixed[6 * n + kTy] = true;
      }
  int j_mid = 0;
  for (int j = 0; j <= ny(); ++j)
    if (std::abs(spec.y_lines[j] - spec.width / 2) < std::abs(spec.y_lines[j_mid] - spec.width / 2)) j_mid = j;
  // In-plane: u at each structure's first support line (a fixed bearing; a
  // simple-span joint's second column starts a structure), v on every
  // support line (guided bearings), both at the node nearest the centre line.
  bool supported = false;
  for (int c = 0; c < columns(); ++c) {
    if (column_support_[c] < 0) continue;
    const bool first = !supported || column_x_[c] == column_x_[c - 1];
    supported = true;
    if (first) fixed[6 * node(c, j_mid) + kU] = true;
    fixed[6 * node(c, j_mid) + kV] = true;
  }

  return fixed;
}

void SlabGirderModel::Assemble(int n) {
  const SlabGirderSpec& spec = spec_;
  const bool bearings = !spec.bearing_stiffness.empty();
  // Triplets only for the non-zero entries of the element matrices (a flat
  // shell's membrane and bending do not couple, its mass is translational:
  // about half of K's and most of M's entries are exact zeros; sums of the
  // others are the same): the assembly, the peak of a large model's memory,
  // takes a third of what all 2 x 576 entries an element took.
  std::vector<Triplet> kt, mt;
  {
    const QuadCoords xy = element_coords(0, 0);
    const size_t elements = static_cast<size_t>(nx()) * ny();
    const size_t beams = (spec.girders.size() + spec.diaphragms.size() * 2) * (nx() + ny());
    kt.reserve(elements * (ShellStiffness(xy, spec.deck).array() != 0.0).count() + beams * 144);
    mt.reserve(elements * (ShellConsistentMass(xy, spec.deck).array() != 0.0).count() + beams * 144);
  }
  Vector reaction = Vector::Zero(n);
  for_each_element([&](int, int, const auto& ke, const auto& me, const std::vector<int>& nodes) {
    const int m = static_cast<int>(nodes.size()) * 6;
    int pd[24][2];
    double pf[24][2];
    int pn[24];
    for (int a = 0; a < m; ++a) pn[a] = model_terms(nodes[a / 6], a % 6, pd[a], pf[a]);
    for (int a = 0; a < m; ++a) {
      for (int b = 0; b < m; ++b) {
        if (ke(a, b) == 0.0 && me(a, b) == 0.0) continue;
        for (int p = 0; p < pn[a]; ++p) {
          const int ra = free_index_[pd[a][p]];
          const bool vertical_support = ra < 0 && pd[a][p] % 6 == kW;
          for (int q = 0; q < pn[b]; ++q) {
            const int cb = free_index_[pd[b][q]];
            if (cb < 0) continue;
            const double f = pf[a][p] * pf[b][q];
            if (ra >= 0) {
              if (ke(a, b) != 0.0) kt.emplace_back(ra, cb, f == 1.0 ? ke(a, b) : f * ke(a, b));
              if (me(a, b) != 0.0) mt.emplace_back(ra, cb, f == 1.0 ? me(a, b) : f * me(a, b));
            } else if (vertical_support) {
              reaction(cb) += f * ke(a, b);  // w is upward: reaction = (K d) at the support dof
            }
          }
        }
      }
    }
  });
  // Bearings: a spring under each girder on each support line, its force -k w upward.
  if (bearings) {
    for (int c = 0; c < columns(); ++c) {
      if (column_support_[c] < 0) continue;
      for (size_t g = 0; g < girder_j_.size(); ++g) {
        const int k = free_w(node(c, girder_j_[g]));
        const double kb = spec.bearing_stiffness[column_support_[c]][g];
        kt.emplace_back(k, k, kb);
        reaction(k) -= kb;
      }
    }
  }
  // Rotational springs under the girders: a moment k theta_s about the
  // support line (partial fixity of the bearing).
  for (int c = 0; c < columns(); ++c)
    for (size_t g = 0; g < girder_j_.size(); ++g)
      if (const double k = girder_rotational(c, g); k > 0 && std::isfinite(k)) {
        int dof[2];
        double factor[2];
        const int terms = support_line_rotation(node(c, girder_j_[g]), dof, factor);
        for (int a = 0; a < terms; ++a)
          for (int b = 0; b < terms; ++b)
            if (free_index_[dof[a]] >= 0 && free_index_[dof[b]] >= 0)
              kt.emplace_back(free_index_[dof[a]], free_index_[dof[b]], k * factor[a] * factor[b]);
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

template <class Fn>
void SlabGirderModel::for_each_element(Fn&& fn) const {
  for (int s = 0; s < nx(); ++s) {
    for (int j = 0; j < ny(); ++j) {
      const QuadCoords xy = element_coords(s, j);
      const ShellMatrix ke = ShellStiffness(xy, spec_.deck);
      const ShellMatrix me = ShellConsistentMass(xy, slab_element_section(s, j));
      int nodes[4];
      element_nodes(s, j, nodes);
      fn(0, s * ny() + j, ke, me, std::vector<int>(nodes, nodes + 4));
    }
  }
  for (size_t g = 0; g < spec_.girders.size(); ++g) {
    const int j = girder_j_[g];
    for (int s = 0; s < nx(); ++s) {
      const int c = strip_column_[s];
      const double l = column_x_[c + 1] - column_x_[c];
      const GirderSection sec = girder_element_section(static_cast<int>(g), s);
      fn(1, static_cast<int>(g), GirderStiffness(l, sec), GirderConsistentMass(l, sec),
         std::vector<int>{node(c, j), node(c + 1, j)});
    }
  }
  // Diaphragms along the skewed line: direction (tan, 1) / sqrt(1 + tan^2).
  const double cosine = 1.0 / std::sqrt(1.0 + tan_skew_ * tan_skew_);
  for (size_t k = 0; k < spec_.diaphragms.size(); ++k) {
    const auto& d = spec_.diaphragms[k];
    for (int c = 0; c < columns(); ++c) {
      if (std::abs(column_x_[c] - d.x) > 1e-9 * extent_.length()) continue;
      for (int j = 0; j < ny(); ++j) {
        const double l = (spec_.y_lines[j + 1] - spec_.y_lines[j]) / cosine;
        fn(2, static_cast<int>(k), TurnedGirder(GirderStiffness(l, d.section), tan_skew_ * cosine, cosine),
           TurnedGirder(GirderConsistentMass(l, d.section), tan_skew_ * cosine, cosine),
           std::vector<int>{node(c, j), node(c, j + 1)});
      }
    }
  }
}

int SlabGirderModel::model_terms(int node_id, int field, int dof[2], double factor[2]) const {
  if (!rotated_[node_id] || (field != kTx && field != kTy)) {
    dof[0] = 6 * node_id + field;
    factor[0] = 1.0;
    return 1;
  }
  // theta = theta_n n + theta_s s, n = (cos, -sin), s = (sin, cos) of the skew:
  // theta_n (model dof 3) is w's derivative along the support line.
  const double cosine = 1.0 / std::sqrt(1.0 + tan_skew_ * tan_skew_), sine = tan_skew_ * cosine;
  dof[0] = 6 * node_id + kTx;
  dof[1] = 6 * node_id + kTy;
  factor[0] = field == kTx ? cosine : -sine;
  factor[1] = field == kTx ? sine : cosine;
  return 2;
}

int SlabGirderModel::support_line_rotation(int node_id, int dof[2], double factor[2]) const {
  if (rotated_[node_id] || tan_skew_ == 0.0) {
    dof[0] = 6 * node_id + kTy;
    factor[0] = 1.0;
    return 1;
  }
  const double cosine = 1.0 / std::sqrt(1.0 + tan_skew_ * tan_skew_), sine = tan_skew_ * cosine;
  dof[0] = 6 * node_id + kTx;
  dof[1] = 6 * node_id + kTy;
  factor[0] = sine;
  factor[1] = cosine;
  return 2;
}

void SlabGirderModel::add_field(SparseRow* row, int node_id, int field, double c) const {
  int dof[2];
  double factor[2];
  const int terms = model_terms(node_id, field, dof, factor);
  for (int t = 0; t < terms; ++t) row->add(free_index_[dof[t]], factor[t] == 1.0 ? c : c * factor[t]);
}

GirderSection SlabGirderModel::girder_element_section(int g, int s) const {
  GirderSection sec = spec_.girders[g];
  if (spec_.segments.empty()) return sec;
  const int c = strip_column_[s];
  const double mid = 0.5 * (node_x(c, girder_j_[g]) + node_x(c + 1, girder_j_[g]));
  for (const auto& seg : spec_.segments)
    if (mid > seg.from && mid < seg.to) {  // the material's stiffness: E, and with it G and GJ
      sec.youngs_modulus *= seg.stiffness_factor;
      sec.shear_modulus *= seg.stiffness_factor;
      sec.torsional_rigidity *= seg.stiffness_factor;
      sec.density *= seg.mass_factor;
    }
  return sec;
}

ShellSection SlabGirderModel::slab_element_section(int s, int j) const {
  ShellSection sec = spec_.deck;
  if (spec_.segments.empty()) return sec;
  const int c = strip_column_[s];
  const double mid = 0.25 * (node_x(c, j) + node_x(c + 1, j) + node_x(c, j + 1) + node_x(c + 1, j + 1));
  for (const auto& seg : spec_.segments)
    if (mid > seg.from && mid < seg.to) {  // the slab's mass (its stiffness stays)
      sec.density *= seg.mass_factor;
      sec.added_mass *= seg.mass_factor;
    }
  return sec;
}

std::string SlabGirderModel::description() const {
  std::ostringstream s;
  s << "slab-on-girder, ";
  if (extent_.span_count() > 1) s << extent_.span_count() << (spec_.continuous ? " continuous" : " simple") << " spans, ";
  if (tan_skew_ != 0.0) s << "skew " << spec_.skew * 180.0 / 3.14159265358979323846 << " deg, ";
  s << nx() << " x " << ny() << " shell elements, " << spec_.girders.size() << " eccentric girders, ";
  if (!spec_.diaphragms.empty()) s << spec_.diaphragms.size() << " diaphragms, ";
  s << dof_count() << " dofs";
  return s.str();
}

void SlabGirderModel::element_nodes(int s, int j, int nodes[4]) const {
  const int c = strip_column_[s];
  nodes[0] = node(c, j), nodes[1] = node(c + 1, j), nodes[2] = node(c + 1, j + 1), nodes[3] = node(c, j + 1);
}

QuadCoords SlabGirderModel::element_coords(int s, int j) const {
  QuadCoords xy;
  const int c = strip_column_[s];
  const auto& ys = spec_.y_lines;
  xy << node_x(c, j), ys[j], node_x(c + 1, j), ys[j], node_x(c + 1, j + 1), ys[j + 1], node_x(c, j + 1), ys[j + 1];
  return xy;
}

int SlabGirderModel::column_at(double x) const {
  const int c = IndexOf(column_x_, x, 1e-9 * extent_.length());
  if (c < 0) throw InputError("x = " + std::to_string(x) + " is not a mesh line of the deck");
  return c;
}

bool SlabGirderModel::locate(double x, double y, int* s, int* j, Eigen::Vector4d* shape) const {
  const auto& ys = spec_.y_lines;
  if (!(y >= ys.front() && y <= ys.back())) return false;
  const double xc = x - (y - spec_.width / 2) * tan_skew_;  // centre-line X of the point's skew line
  if (!(xc >= column_x_.front() && xc <= column_x_.back())) return false;
  *j = std::clamp(static_cast<int>(std::upper_bound(ys.begin(), ys.end(), y) - ys.begin()) - 1, 0, ny() - 1);
  int lo = 0, hi = nx() - 1;  // last strip whose left X <= xc
  while (lo < hi) {
    const int mid = (lo + hi + 1) / 2;
    if (column_x_[strip_column_[mid]] <= xc) lo = mid;
    else hi = mid - 1;
  }
  *s = lo;
  return ShellShapeAt(element_coords(*s, *j), x, y, shape);
}

LoadSite SlabGirderModel::vertical_load(double x, double y) const {
  LoadSite site;
  int s = 0, j = 0;
  Eigen::Vector4d n;
  if (!locate(x, y, &s, &j, &n)) return site;
  site.on_bridge = true;
  site.element = s * ny() + j;
  site.element_load.assign(n.data(), n.data() + 4);
  int nodes[4];
  element_nodes(s, j, nodes);
  // Downward unit force on upward w dofs: -N_a (Eq. 16 of the seed paper).
  site.load.index.reserve(4);
  site.load.value.reserve(4);
  for (int a = 0; a < 4; ++a) site.load.add(free_w(nodes[a]), -n(a));
  return site;
}

ResponseFunctional SlabGirderModel::deflection(double x, double y) const {
  ResponseFunctional r;
  r.row = vertical_load(x, y).load;  // downward deflection = -sum N_a w_a
  return r;
}

ResponseFunctional SlabGirderModel::section_moment(double x) const {
  // Free body left of the cut (the mesh line through (x, width/2), skewed
  // with the supports): the elements of the strip just left of it exert at
  // the cut nodes the forces K_e d_e. Their moment about the y axis through
  // (x, width/2) at deck mid-plane, (r x F)_y = r_z F_x - r_x F_z + m_y with
  // r_x = node x - x (0 on a square deck), is minus the sagging moment. Loads
  // at cut nodes are vertical and act at the cut's nodes (their r_x times
  // the load is the cut's own share: on a square deck none). The net axial
  // force of the section is zero (no horizontal restraint takes load), so
  // the reference height does not matter. Over a pier of continuous spans
  // it is the hogging moment; at an end or a simple-span joint zero.
  ResponseFunctional r;
  const int c = column_at(x);
  const bool joint = c + 1 < columns() && column_x_[c + 1] == column_x_[c];
  bool restrained = false;
  for (size_t g = 0; g < girder_j_.size(); ++g) restrained = restrained || girder_rotational(c, g) != 0.0;
  if (c == 0 && restrained) {
    // The first end: only the rotational springs carry moment there. Each
    // girder's spring moment k theta_s about the support line has the
    // component k theta_s cos(skew) about y; theta_s is the downward
    // deflection's slope, so the sagging moment is -k theta_s cos(skew) (the
    // restraint hogs). A clamped end has no spring to read.
    const double cosine = 1.0 / std::sqrt(1.0 + tan_skew_ * tan_skew_);
    for (size_t g = 0; g < girder_j_.size(); ++g) {
      const double k = girder_rotational(c, g);
      if (std::isinf(k))
        throw InputError("section moment at x = " + std::to_string(x) +
                         ": a clamped deck end's moment is not available; ask for a section just inside the span");
      int dof[2];
      double factor[2];
      const int terms = support_line_rotation(node(c, girder_j_[g]), dof, factor);
      for (int t = 0; t < terms; ++t) r.row.add(free_index_[dof[t]], -k * cosine * factor[t]);
    }
    return r;
  }
  if (c == 0 || ((c + 1 == columns() || joint) && !restrained)) return r;
  int s = 0;
  while (strip_column_[s] + 1 != c) ++s;
  const bool skewed = tan_skew_ != 0.0;
  for (int j = 0; j < ny(); ++j) {
    const ShellMatrix ke = ShellStiffness(element_coords(s, j), spec_.deck);
    int nodes[4];
    element_nodes(s, j, nodes);
    for (int a : {1, 2}) {  // local nodes on the cut
      const double rx = node_x(c, a == 1 ? j : j + 1) - x;
      for (int b = 0; b < 4; ++b)
        for (int f = 0; f < 6; ++f)
          add_field(&r.row, nodes[b], f,
                    skewed ? -ke(6 * a + kTy, 6 * b + f) + rx * ke(6 * a + kW, 6 * b + f) : -ke(6 * a + kTy, 6 * b + f));
    }
  }
  const int cl = strip_column_[s];
  const double l = column_x_[c] - column_x_[cl];
  for (size_t g = 0; g < spec_.girders.size(); ++g) {
    const GirderSection sec = girder_element_section(static_cast<int>(g), s);
    const GirderMatrix kt = GirderCentroidStiffness(l, sec) * GirderOffsetTransform(sec.eccentricity);
    const int nodes[2] = {node(cl, girder_j_[g]), node(c, girder_j_[g])};
    const double rx = node_x(c, girder_j_[g]) - x;
    for (int b = 0; b < 2; ++b) {
      for (int f = 0; f < 6; ++f) {
        // centroid end force at the cut: m_y and F_x acting at r_z = -e, F_z at r_x
        double m = kt(6 + kTy, 6 * b + f) - sec.eccentricity * kt(6 + kU, 6 * b + f);
        if (skewed) m -= rx * kt(6 + kW, 6 * b + f);
        add_field(&r.row, nodes[b], f, -m);
      }
    }
  }
  return r;
}

ResponseFunctional SlabGirderModel::section_shear(double x) const {
  // Free body left of the cut, as the section moment: the elements of the
  // strip left of it carry at the cut's nodes p = K_e d_e - f_e (w upward,
  // f_e = -N P for a downward load P), what the right part exerts on them.
  // The shear (the left part's upward resultant, i.e. the right part
  // pushing it down) is V = -sum p_w = -sum (K_e d_e)_w - sum N P. At the
  // first line there is no left strip: the first strip's left nodes carry
  // p = -(the force on the left part), V = +sum (K_e d_e)_w + sum N P. The
  // girders carry their vertical end forces (the offset to the centroid
  // moves no vertical force); a diaphragm on the cut line is
  // self-equilibrated (its vertical end forces sum to its load, 0).
  ResponseFunctional r;
  const int c = column_at(x);
  int s = 0;
  if (c > 0)
    while (strip_column_[s] + 1 != c) ++s;
  const double sign = c == 0 ? 1.0 : -1.0;
  const int on_cut[2] = {c == 0 ? 0 : 1, c == 0 ? 3 : 2};  // shell local nodes on the cut line
  for (int j = 0; j < ny(); ++j) {
    const ShellMatrix ke = ShellStiffness(element_coords(s, j), spec_.deck);
    int nodes[4];
    element_nodes(s, j, nodes);
    for (int a : on_cut) {
      for (int b = 0; b < 4; ++b)
        for (int f = 0; f < 6; ++f) add_field(&r.row, nodes[b], f, sign * ke(6 * a + kW, 6 * b + f));
      r.cuts.push_back({s * ny() + j, a, sign});
    }
  }
  const int cl = strip_column_[s];
  const double l = column_x_[cl + 1] - column_x_[cl];
  const int g_cut = c == 0 ? 0 : 1;  // the girder element's local node on the cut
  for (size_t g = 0; g < spec_.girders.size(); ++g) {
    const GirderSection sec = girder_element_section(static_cast<int>(g), s);
    const GirderMatrix kt = GirderCentroidStiffness(l, sec) * GirderOffsetTransform(sec.eccentricity);
    const int nodes[2] = {node(cl, girder_j_[g]), node(cl + 1, girder_j_[g])};
    for (int b = 0; b < 2; ++b)
      for (int f = 0; f < 6; ++f) add_field(&r.row, nodes[b], f, sign * kt(6 * g_cut + kW, 6 * b + f));
  }
  return r;
}

ResponseFunctional SlabGirderModel::rotation(double x, double y) const {
  // Mindlin kinematics u(z) = u + z theta_y with z upward: theta_y is the
  // section's rotation, d w_down / d x up to the transverse shear strain,
  // interpolated with the element's shape functions.
  ResponseFunctional r;
  int s = 0, j = 0;
  Eigen::Vector4d n;
  if (!locate(x, y, &s, &j, &n))
    throw InputError("rotation at (" + std::to_string(x) + ", " + std::to_string(y) + ") is off the deck");
  int nodes[4];
  element_nodes(s, j, nodes);
  for (int a = 0; a < 4; ++a) add_field(&r.row, nodes[a], kTy, n(a));
  return r;
}

std::vector<BridgeModel::MeshLine> SlabGirderModel::mesh_lines() const {
  std::vector<MeshLine> lines;
  for (int c = 0; c < columns(); ++c) {
    if (!lines.empty() && column_x_[c] <= lines.back().x) continue;  // a simple-span joint's second column
    MeshLine line;
    line.x = column_x_[c];
    for (int j = 0; j <= ny(); ++j) {
      line.node_x.push_back(node_x(c, j));
      line.y.push_back(spec_.y_lines[j]);
    }
    lines.push_back(line);
  }
  return lines;
}

ResponseFunctional SlabGirderModel::gauge_strain(double x, const std::vector<int>& girders) const {
  // Bottom-fibre strain of each girder element: centroid axial strain plus
  // bending, eps = u_,x - (e + c) theta_y,x over the deck-node dofs (the
  // bottom fibre lies e + c below the deck mid-plane). Constant per element.
  // On a square deck the gauge line is a mesh line: the mean of the elements
  // either side (the series circuit of Table 3 takes the mean over the listed
  // girders). On a skewed deck the gauge at (x, y_g) is generally inside a
  // girder element: the strain interpolated linearly between the centres of
  // the element and its neighbour (at a node, the mean of the two).
  ResponseFunctional r;
  const double weight_girder = 1.0 / static_cast<double>(girders.size());
  auto add_element = [&](const GirderSection& sec, int g, int s, double w) {
    const int c = strip_column_[s];
    const double l = column_x_[c + 1] - column_x_[c];
    const int n0 = node(c, girder_j_[g]), n1 = node(c + 1, girder_j_[g]);
    const double depth = sec.eccentricity + sec.bottom_fibre;
    add_field(&r.row, n1, kU, w / l);
    add_field(&r.row, n0, kU, -w / l);
    add_field(&r.row, n1, kTy, -w * depth / l);
    add_field(&r.row, n0, kTy, w * depth / l);
  };
  for (int g : girders) {
    const GirderSection& sec = spec_.girders.at(g);
    if (tan_skew_ == 0.0) {
      const int c = column_at(x);
      std::vector<int> strips;  // the strip ending at the line, the one starting at it
      for (int s = 0; s < nx(); ++s)
        if (strip_column_[s] + 1 == c || column_x_[strip_column_[s]] == column_x_[c]) strips.push_back(s);
      for (int s : strips) add_element(sec, g, s, weight_girder / static_cast<double>(strips.size()));
      continue;
    }
    const double xc = x - (spec_.y_lines[girder_j_[g]] - spec_.width / 2) * tan_skew_;
    if (!(xc >= column_x_.front() && xc <= column_x_.back()))
      throw InputError("gauge at x = " + std::to_string(x) + " is off the skewed deck on girder " + std::to_string(g + 1));
    std::vector<double> centre(nx());
    for (int s = 0; s < nx(); ++s) centre[s] = 0.5 * (column_x_[strip_column_[s]] + column_x_[strip_column_[s] + 1]);
    const int hi = static_cast<int>(std::upper_bound(centre.begin(), centre.end(), xc) - centre.begin());
    if (hi == 0 || hi == nx()) {
      add_element(sec, g, hi == 0 ? 0 : nx() - 1, weight_girder);
      continue;
    }
    const double t = (xc - centre[hi - 1]) / (centre[hi] - centre[hi - 1]);
    add_element(sec, g, hi - 1, weight_girder * (1 - t));
    add_element(sec, g, hi, weight_girder * t);
  }
  return r;
}

ResponseFunctional SlabGirderModel::support_reaction(int k, double alpha, double beta) const {
  const int lines = static_cast<int>(spec_.supports.size());
  if (k < 0 || k >= lines)
    throw InputError("reaction: support " + std::to_string(k) + " does not exist (the bridge has " +
                     std::to_string(lines) + " support lines, 0 .. " + std::to_string(lines - 1) + ")");
  ResponseFunctional r;
  std::vector<bool> on_line(static_cast<size_t>(columns()) * (ny() + 1), false);
  for (int c = 0; c < columns(); ++c) {
    if (column_support_[c] != k) continue;
    if (!spec_.bearing_stiffness.empty()) {  // the bearings' spring forces, -k w upward
      for (size_t g = 0; g < girder_j_.size(); ++g)
        r.row.add(free_w(node(c, girder_j_[g])), -spec_.bearing_stiffness[k][g]);
      continue;
    }
    for (int j = 0; j <= ny(); ++j) on_line[node(c, j)] = true;
  }
  if (!spec_.bearing_stiffness.empty()) return r;
  // Rigid: each supported w's equation of the unconstrained system, w upward:
  // R = (K d + C v + M a)_s - f_s with C = alpha M + beta K, over the elements
  // that meet at the node; f_s, the loads' share through the shape functions
  // (upward -N_s P for a downward P), enters through the cuts.
  for_each_element([&](int kind, int index, const auto& ke, const auto& me, const std::vector<int>& nodes) {
    for (size_t a = 0; a < nodes.size(); ++a) {
      if (!on_line[nodes[a]]) continue;
      const int row = 6 * static_cast<int>(a) + kW;
      for (size_t b = 0; b < nodes.size(); ++b) {
        for (int f = 0; f < 6; ++f) {
          const int col = 6 * static_cast<int>(b) + f;
          add_field(&r.row, nodes[b], f, ke(row, col));
          add_field(&r.row_velocity, nodes[b], f, alpha * me(row, col) + beta * ke(row, col));
          add_field(&r.row_acceleration, nodes[b], f, me(row, col));
        }
      }
      if (kind == 0) r.cuts.push_back({index, static_cast<int>(a), 1.0});
    }
  });
  return r;
}

BridgeModel::DeckField SlabGirderModel::deck_deflection(const Vector& d) const {
  DeckField field;
  for (int c = 0; c < columns(); ++c) {
    for (int j = 0; j <= ny(); ++j) {
      field.x.push_back(node_x(c, j));
      field.y.push_back(spec_.y_lines[j]);
      const int k = free_w(node(c, j));
      field.w.push_back(k >= 0 ? -d(k) : 0.0);
    }
  }
  return field;
}

double SlabGirderModel::vertical_mass_fraction(const Vector& phi) const {
  Vector phi_w = Vector::Zero(phi.size());
  for (int n = 0; n < columns() * (ny() + 1); ++n) {
    const int k = free_w(n);
    if (k >= 0) phi_w(k) = phi(k);
  }
  const double total = phi.dot(mass_ * phi);
  return total > 0 ? phi_w.dot(mass_ * phi_w) / total : 0.0;
}

Vector SlabGirderModel::uniform_load(double q) const {
  Vector f = Vector::Zero(dof_count());
  for (int s = 0; s < nx(); ++s) {
    for (int j = 0; j < ny(); ++j) {
      const Eigen::Vector4d fe = ShellPressureLoad(element_coords(s, j), q);
      int nodes[4];
      element_nodes(s, j, nodes);
      for (int a = 0; a < 4; ++a) {
        const int k = free_w(nodes[a]);
        if (k >= 0) f(k) -= fe(a);  // downward pressure on upward w
      }
    }
  }
  return f;
}

Vector SlabGirderModel::downward_unit() const {
  Vector u = Vector::Zero(dof_count());
  for (int n = 0; n < columns() * (ny() + 1); ++n)
    if (free_w(n) >= 0) u(free_w(n)) = -1.0;  // w is upward
  return u;
}

}  // namespace brvean
