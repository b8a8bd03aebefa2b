// Plain configuration structs for a brvean run.
//
// These mirror the YAML schema of docs/config.md one-to-one but know nothing of YAML:
// the loader in tools/config fills and validates them, the numerics read them.
// Units are SI throughout. Defaults here are the documented defaults.
#pragma once

#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace brvean {

struct DeckConfig {
  double thickness = 0.0;
  double youngs_modulus = 0.0;
  double poisson_ratio = 0.2;
  double density = 0.0;
};

// Eccentric beam stiffeners along x. Every vector has one entry per girder
// (a scalar in the YAML applies to every girder).
struct GirderConfig {
  std::vector<double> y;             // transverse position of each girder line
  // Deck mid-plane to girder centroid, downward; negative: an upstand above
  // the deck (a parapet or kerb as a beam along x).
  std::vector<double> eccentricity;
  std::vector<double> area;
  std::vector<double> inertia;          // vertical bending, about own centroid
  std::vector<double> inertia_lateral;  // lateral bending, about own vertical axis
  // Torsion: GJ = torsion_ratio * E * inertia, or G * torsion_constant.
  std::vector<double> torsion_ratio;     // empty if torsion_constant given
  std::vector<double> torsion_constant;  // empty if torsion_ratio given
  std::vector<double> youngs_modulus;
  std::vector<double> shear_modulus;  // default E/(2(1+nu_deck))
  std::vector<double> density;
  std::vector<double> bottom_fibre;  // centroid to bottom fibre (gauge position)
  size_t count() const { return y.size(); }
};

struct DampingConfig {
  double ratio = 0.02;
  std::array<int, 2> modes = {1, 2};  // 1-based mode numbers for Rayleigh damping
};

enum class BridgeType { kBeam, kSlabOnGirder };

// The structure's extent along x and its support lines: the one source of
// truth for "where is the bridge" (loads, outputs, trajectories, the road's
// run-off, identification, the profile fit). One span or several in a row
// (bridge.spans): support line k at the sum of the first k spans.
class BridgeExtent {
 public:
  BridgeExtent() = default;
  explicit BridgeExtent(double span) : supports_{0.0, span} {}
  // `overhang`: how far a skewed deck reaches beyond its support lines'
  // centre-line points along x (width/2 tan(skew); 0 for a square deck).
  // `left`, `right`: the structure beyond the first and the last support
  // line (bridge.overhangs: cantilever ends), along the centre line.
  explicit BridgeExtent(const std::vector<double>& spans, double overhang = 0.0, double left = 0.0,
                        double right = 0.0)
      : supports_{0.0}, overhang_(overhang), left_(left), right_(right) {
    for (double s : spans) supports_.push_back(supports_.back() + s);
    if (supports_.size() < 2) supports_.push_back(0.0);
  }
  // From the first to the last support line.
  double length() const { return supports_.back(); }
  // x of each support line where it crosses the deck's centre line, ascending
  // (the first at 0, the last at length()).
  const std::vector<double>& supports() const { return supports_; }
  int span_count() const { return static_cast<int>(supports_.size()) - 1; }
  double overhang() const { return overhang_; }
  // The structure's ends on the centre line: -left and length() + right.
  double start() const { return -left_; }
  double end() const { return length() + right_; }
  double left_overhang() const { return left_; }
  double right_overhang() const { return right_; }
  bool has_overhangs() const { return left_ > 0 || right_ > 0; }
  // Where some part of the deck is at this x (a load there may act on the
  // structure; one on a square deck's support line goes straight into the
  // bearing). A skewed deck reaches `overhang` beyond both ends.
  bool on_deck(double x) const { return x > start() - overhang_ && x < end() + overhang_; }
  // On the bridge, ends included (where an output may be asked for).
  bool contains(double x) const { return x >= start() - overhang_ && x <= end() + overhang_; }
  // The smallest and the largest x of the deck (where the last axle of a
  // backward / forward vehicle has left it).
  double near_end() const { return start() - overhang_; }
  double far_end() const { return end() + overhang_; }

 private:
  std::vector<double> supports_{0.0, 0.0};
  double overhang_ = 0.0, left_ = 0.0, right_ = 0.0;
};

// How consecutive spans join (bridge.continuity): continuous over the piers
// (moment and rotation carried across), or simple spans side by side, each
// on its own bearings (no moment across the joint; the road runs on).
enum class Continuity { kContinuous, kSimple };

struct BridgeConfig {
  BridgeType type = BridgeType::kSlabOnGirder;
  double span = 0.0;  // the bridge's length: one span, or the sum of `spans`
  // Lengths of consecutive spans (empty: one span of `span`); their sum is `span`.
  std::vector<double> spans;
  Continuity continuity = Continuity::kContinuous;
  // Vertical stiffness of the bearings (N/m) per support line, from x = 0
  // (empty: rigid supports; one value: every line). A beam has one bearing
  // per span end at a line: a simple-span joint's two ends each get the
  // line's value.
  std::vector<double> bearing_stiffness;
  // slab_on_girder: one value per bearing, [support line][girder] (the list
  // of lists form of bearings.stiffness; empty when bearing_stiffness is used).
  std::vector<std::vector<double>> bearing_stiffness_per_girder;
  // Rotational stiffness of the supports about their support line (N m/rad)
  // per support line (empty: free to rotate, the pinned support; one value:
  // every line; 0: that line pinned; +inf: clamped). Independent of the
  // vertical bearings: without them the line stays vertically rigid. A beam's
  // simple-span joint gives each span end the line's value; a deck has one
  // rotational spring per girder on the line.
  std::vector<double> rotational_stiffness;
  // slab_on_girder: [support line][girder], the list-of-lists form.
  std::vector<std::vector<double>> rotational_stiffness_per_girder;
  // Parts of the bridge whose bending stiffness is the rest's times a factor
  // (a stiffness loss: damage scenarios, per-segment model updating), and
  // whose mass is the rest's times mass_factor (surfacing, a parapet, lost
  // section). Where segments overlap their factors multiply. On a deck the
  // factor multiplies the girders' E, and with it their G and GJ (a loss of
  // the material's stiffness; the deck slab keeps its own); mass_factor the
  // density of the girders and of the slab (its added mass too).
  struct Segment {
    double from = 0.0, to = 0.0;  // x range, m
    double stiffness_factor = 1.0;
    double mass_factor = 1.0;
  };
  std::vector<Segment> segments;
  // slab_on_girder
  double skew = 0.0;  // degrees: support lines at this angle to the y axis
  // Transverse eccentric beams along the (skewed) mesh line through (x, width/2).
  struct Diaphragm {
    double x = 0.0;
    double eccentricity = 0.0, area = 0.0, inertia = 0.0, inertia_lateral = 0.0;
    double torsion_ratio = 0.0;     // GJ / EI, or
    double torsion_constant = 0.0;  // J (used when > 0)
    double youngs_modulus = 0.0, shear_modulus = 0.0;  // G default E/(2(1+nu_deck))
    double density = 0.0;
  };
  std::vector<Diaphragm> diaphragms;
  double width = 0.0;
  DeckConfig deck;
  GirderConfig girders;
  double added_mass = 0.0;  // kg/m^2 over the deck
  int mesh_longitudinal = 20;
  int mesh_transverse = 8;
  // beam
  double flexural_rigidity = 0.0;  // EI
  double mass_per_length = 0.0;
  double bottom_fibre = 0.0;  // neutral axis to gauge
  DampingConfig damping;
  // tan(skew) width / 2 on a skewed deck, 0 otherwise.
  double overhang() const {
    return type == BridgeType::kSlabOnGirder ? std::abs(std::tan(skew * 3.14159265358979323846 / 180.0)) * width / 2 : 0.0;
  }
  // slab_on_girder, rigid support lines (bridge.support_twist): held (false)
  // holds each node's rotation about the line's normal besides w, as a stiff
  // end diaphragm would; free (true) holds w only, so the girders' ends twist
  // freely (webs without an end diaphragm).
  bool support_twist_free = false;
  // bridge.overhangs: m of structure beyond the first / last support line.
  double overhang_left = 0.0, overhang_right = 0.0;
  BridgeExtent extent() const {
    return BridgeExtent(spans.empty() ? std::vector<double>{span} : spans, overhang(), overhang_left, overhang_right);
  }
  bool has_bearings() const { return !bearing_stiffness.empty() || !bearing_stiffness_per_girder.empty(); }
  bool has_rotational_restraint() const {
    return !rotational_stiffness.empty() || !rotational_stiffness_per_girder.empty();
  }
  // Rotational stiffness of support line k (0: pinned, +inf: clamped); on a
  // deck, under girder g.
  double rotational_at(int k, int g = 0) const {
    if (!rotational_stiffness_per_girder.empty())
      return rotational_stiffness_per_girder[static_cast<size_t>(k)][static_cast<size_t>(g)];
    if (rotational_stiffness.empty()) return 0.0;
    return rotational_stiffness.size() == 1 ? rotational_stiffness[0] : rotational_stiffness[static_cast<size_t>(k)];
  }
  // Bearing stiffness of support line k (0: rigid); on a deck, of girder g's bearing.
  double bearing_at(int k, int g = 0) const {
    if (!bearing_stiffness_per_girder.empty())
      return bearing_stiffness_per_girder[static_cast<size_t>(k)][static_cast<size_t>(g)];
    if (bearing_stiffness.empty()) return 0.0;
    return bearing_stiffness.size() == 1 ? bearing_stiffness[0] : bearing_stiffness[static_cast<size_t>(k)];
  }
};

// Vehicle models (docs/config.md, vehicles[].model). Each model has its own
// parameter struct; VehicleConfig holds one of them and the model's name (the
// registry in vehicle.h maps the name to its struct and factory).
//
// moving_force: constant axle loads.
struct MovingForceParameters {
  std::vector<double> axle_offsets;  // behind the front axle, first 0, not decreasing
  std::vector<double> axle_load;     // N, one per axle
  double track_width = 0.0;          // 0: each axle one load on the centreline
};
// sprung_mass: one body on one spring-dashpot (no unsprung mass, one contact point).
struct SprungMassParameters {
  double mass = 0.0;       // kg
  double stiffness = 0.0;  // N/m
  double damping = 0.0;    // N s/m
};
// two_axle_3d (BRVEAN, seed paper 2.1-2.3): one rigid body with bounce, pitch
// and roll on the axles' hysteretic tire-suspension units, two wheels an axle
// (docs/vehicle.md). Written for any number of axles; two_axle_3d has two.
struct RigidTruckParameters {
  std::vector<double> axle_offsets;  // behind the front axle, first 0, increasing (two_axle_3d: 0, axle_spacing)
  std::vector<double> axle_mass;     // per axle, front first: static axle load as mass (weighbridge)
  std::vector<double> unsprung_mass;
  std::vector<double> tire_stiffness;        // per axle (both tires together)
  std::vector<double> suspension_stiffness;  // per axle
  double interleaf_friction = 0.0;
  // One value per axle (rigid_truck_3d: `interleaf_friction` given as a
  // list); empty: every axle has `interleaf_friction`.
  std::vector<double> interleaf_friction_per_axle;
  double friction(size_t axle) const {
    return interleaf_friction_per_axle.empty() ? interleaf_friction : interleaf_friction_per_axle[axle];
  }
  double track_width = 0.0;
  std::optional<double> radius_of_gyration_pitch;
  std::optional<double> radius_of_gyration_roll;
  // Height of the whole vehicle's centre of gravity above the road (m): the
  // lever arm of its longitudinal inertia (pitch moment when braking or
  // accelerating). Default 1.5 m (an assumption: a loaded rigid truck).
  double cg_height = 1.5;
  // Viscous dampers per axle (both wheels together, N s/m), beside the tire
  // spring and beside the suspension spring (docs/config.md tire_damping,
  // suspension_damping); empty: none. With either, the junction between tire
  // and suspension is a massless node with its own state (hysteretic_spring.h).
  std::vector<double> tire_damping, suspension_damping;
  double tire_damper(size_t axle) const { return tire_damping.empty() ? 0.0 : tire_damping[axle]; }
  double suspension_damper(size_t axle) const {
    return suspension_damping.empty() ? 0.0 : suspension_damping[axle];
  }
  // Sprung (body) mass (kg). Unset: the axle loads minus the unsprung masses
  // (a rigid truck). A tractor's body mass is what splits its axles' loads
  // between its own body and the kingpin (tractor_semitrailer_3d).
  std::optional<double> body_mass;
};
// tractor_semitrailer_3d: two rigid bodies (tractor, semitrailer) joined at a
// kingpin; every offset is behind the tractor's front axle. The trailer's
// `axle_offsets` are its axles' (the first need not be 0), its track_width,
// radii of gyration and cg_height its own; its body_mass is derived (the
// trailer's axle loads plus the kingpin load) and may not be given.
struct TractorSemitrailerParameters {
  RigidTruckParameters tractor, trailer;
  double kingpin = 0.0;         // m behind the tractor's front axle
  double kingpin_height = 1.2;  // m above the road (an assumption: a fifth wheel's usual height)
};
using VehicleParameters =
    std::variant<RigidTruckParameters, MovingForceParameters, SprungMassParameters, TractorSemitrailerParameters>;

// Which way a vehicle travels: +x from before the first support, or -x
// from beyond the last one (docs/config.md, vehicles[].direction).
enum class Direction { kForward, kBackward };

struct VehicleConfig {
  std::string model = "two_axle_3d";  // a name of the vehicle registry (vehicle.h)
  double speed = 0.0;
  double entry_time = 0.0;
  Direction direction = Direction::kForward;
  // m/s^2 along the direction of travel from the entry time (negative:
  // braking; the vehicle stops where its speed reaches 0).
  double acceleration = 0.0;
  // Speed along the road instead of speed / acceleration (both empty: none):
  // front-axle x (m, in the order the vehicle reaches them: ascending
  // forward, descending backward) and speed (m/s) at each, piecewise linear
  // in x. Before the first knot the vehicle keeps the first knot's speed,
  // after the last the last's. Every speed > 0 but the last, which may be 0
  // (the vehicle stops there). With a profile the simulation ignores `speed`
  // and `acceleration` (the loader sets `speed` to the first knot's, the
  // estimators' starting value).
  std::vector<double> speed_profile_x, speed_profile_v;
  bool has_speed_profile() const { return !speed_profile_x.empty(); }
  // Rigid-body trucks (two_axle_3d, rigid_truck_3d, tractor_semitrailer_3d):
  // each wheel's unsprung mass its own vertical dof between the tyre (spring
  // and damper, on the road) and the suspension (leaf spring with its
  // interleaf friction, damper) below the body, so the trucks have their
  // wheel-hop modes. false: the seed paper's series unit at the body's node.
  bool axle_hop = false;
  // +1 forward, -1 backward: a wheel `offset` behind the front axle is at
  // x = front - sign() offset.
  double sign() const { return direction == Direction::kBackward ? -1.0 : 1.0; }
  std::optional<double> centreline_y;  // default: deck centre line
  VehicleParameters parameters;
  // The model's parameters, or nullptr if the vehicle is of another kind.
  template <class P> const P* get() const { return std::get_if<P>(&parameters); }
  template <class P> P* get() { return std::get_if<P>(&parameters); }
};

enum class RoughnessModel { kNone, kPsd, kIso8608, kProfile, kKnots };

// A built-in road feature (road.features), added to whatever roughness the
// road has; elevation upward, m. From x (m, along the road):
//   step: +height from x on;
//   ramp: rising linearly by height over [x, x + length], height beyond;
//   bump: a raised cosine of peak height over [x, x + length],
//         height (1 - cos(2 pi (s - x) / length)) / 2;
//   sine: amplitude sin(2 pi (s - x) / wavelength) over [x, x + length].
struct RoadFeature {
  enum class Type { kStep, kRamp, kBump, kSine };
  Type type = Type::kBump;
  double x = 0.0, length = 0.0, height = 0.0, wavelength = 0.0;  // sine: height is the amplitude
};

struct RoughnessConfig {
  RoughnessModel model = RoughnessModel::kNone;
  std::vector<RoadFeature> features;  // road.features, on top of the model
  double coefficient = 0.64e-6;  // A_r, m^3/cycle, Omega in cycles/m
  double exponent = 2.0;
  std::array<double, 2> band = {0.01, 4.0};
  int terms = 1000;
  long seed = 1;
  std::string iso_class;        // A..H
  std::optional<double> gd0;    // G_d(n0), m^3
  // ISO 8608: draw G_d(n0) log-uniformly within the class (from `seed`)
  // instead of the class's geometric mean.
  bool random_level = false;
  // Tyre patch (m): the profile the wheels feel is its moving average over
  // this contact length (0: point contact).
  double tyre_patch = 0.0;
  std::string profile_file;     // resolved relative to the config file
  // PSD convention of `coefficient` (and of ISO 8608's G_d): one-sided, the
  // ISO convention (variance = integral of S over the band; A_r = G_d(n0) n0^2,
  // so the seed's A_r = 0.64e-6 is the geometric mean of ISO class B), or
  // two-sided, which reproduces the seed paper's Eq. (18) amplitude
  // sqrt(4 S dOmega) literally (variance = 2 * integral of S).
  bool two_sided = false;
  // Model `profile`: filled by the config layer from the CSV; model `knots`:
  // given in the config (x ascending, elevation up). `knots` is read by cubic
  // Hermite interpolation with Catmull-Rom tangents (what calibration fits).
  std::vector<double> profile_x, profile_elevation;
};

struct RoadConfig {
  double approach = 20.0;
  RoughnessConfig roughness;
};

enum class SolverMethod { kFull, kModal };

struct AnalysisConfig {
  double time_step = 0.001;
  double newmark_beta = 0.25;
  double newmark_gamma = 0.5;
  double coupling_tolerance = 1.0e-3;
  int coupling_max_iterations = 100;
  SolverMethod method = SolverMethod::kFull;
  int modes = 30;
  // Modal method: add the quasi-static response of the truncated modes (mode
  // acceleration method), so moments converge with few modes.
  bool static_correction = true;
  double free_vibration = 1.0;
};

struct SectionOutput {
  std::string name;
  double x = 0.0;
};
struct DeflectionOutput {
  std::string name;
  double x = 0.0;
  double y = 0.0;  // ignored on a beam
};
struct GaugeOutput {
  std::string name;
  double x = 0.0;
  std::vector<int> girders;  // 0-based girder indices; the gauge is their mean
};

// Vertical acceleration (m/s^2, downward positive) at a deck point.
struct AccelerationOutput {
  std::string name;
  double x = 0.0;
  double y = 0.0;  // ignored on a beam
};
// Total vertical reaction (N, upward positive) of support line `support`
// (0 = the line at x = 0), with the inertia and damping forces of the
// supported dofs: the dynamic reaction a load cell under the bearings reads.
struct ReactionOutput {
  std::string name;
  int support = 0;
};

// Total cross-section shear force (N) at x (a mesh line): the resultant of
// the upward forces on the part left of x (its support reactions minus its
// loads), so positive just right of the first support under downward loads.
struct ShearOutput {
  std::string name;
  double x = 0.0;
};
// Bending rotation (rad) at (x, y): the slope of the downward deflection
// along x (positive where the deflection grows with x).
struct RotationOutput {
  std::string name;
  double x = 0.0;
  double y = 0.0;  // ignored on a beam
};

struct OutputsConfig {
  std::vector<SectionOutput> sections;
  std::vector<DeflectionOutput> deflections;
  std::vector<GaugeOutput> gauges;
  std::vector<AccelerationOutput> accelerations;
  std::vector<ReactionOutput> reactions;
  std::vector<ShearOutput> shears;
  std::vector<RotationOutput> rotations;
  // Max and min over the run of the moment, shear and deflection at every
  // mesh line (SimulationResult::envelopes).
  bool envelopes = false;
  bool empty() const {
    return sections.empty() && deflections.empty() && gauges.empty() && accelerations.empty() && reactions.empty() &&
           shears.empty() && rotations.empty() && !envelopes;
  }
};

struct Config {
  std::string title;
  std::string source_file;  // path of the YAML it came from, for messages
  BridgeConfig bridge;
  std::vector<VehicleConfig> vehicles;
  RoadConfig road;
  AnalysisConfig analysis;
  OutputsConfig outputs;
};

}  // namespace brvean
