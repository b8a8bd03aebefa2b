// Bridge weigh-in-motion on continuous records: vehicles found in
// the strain (or moment) signal itself, with no axle detectors on the road,
// their speeds, axle counts and spacings, and their static axle weights.
//
// Axles (free-of-axle-detector B-WIM, after the near-support shear/strain
// sensors of Kalhori et al. 2017, Meas. Sci. Technol. 28:025102, and the FAD
// principle of the WAVE project, Znidaric et al. 1999-2001): a section at a
// small distance a from a support has an influence line that rises (or
// falls) steeply over the short length between the support and the section.
// Its time derivative is, per axle, a box of height ~ P v lasting a/v — one
// box per axle, clear of its neighbours when a is shorter than the axle
// spacings (tandems 1.3 m: a <= 0.6 m). The detector is the derivative
// (Gaussian-smoothed, scale `smoothing`) of the entry channel near x = 0 and,
// negated, of the exit channel near the far support; an axle is an interval
// where it exceeds `threshold` robust standard deviations (MAD) of the
// detector, its time the interval's centroid (the middle of the box). The
// speed is the distance between the two boxes' middles over the time between
// them; an axle's entry and exit are paired so that every axle of a vehicle
// has the same lag (constant speed across the span), axles more than
// `max_axle_spacing` apart start a new vehicle.
//
// Two directions (meeting traffic, `both_directions`): a vehicle of the
// opposite lane enters at the far support and leaves at x = 0, so its
// axles are the same detectors' events of the other sign — a rise of the
// exit channel, a fall of the entry channel — paired by the same rules in
// the mirrored frame x' = span - x; it is weighed on the opposite lane's
// influence lines (a beam's are the lane's own).
//
// Weights (Moses 1979): every vehicle whose time on the span overlaps
// another's is weighed with it (multiple presence, flagged) by least squares
// over the window of their crossing: y_c(t) = sum_i W_i IL_c(x_i(t)) + a_c +
// b_c t per channel, a_c + b_c t the zero's slow drift (temperature), each
// channel weighted by its noise (from the record). Influence lines per N of
// load along the lane (the model's or calibrated ones).
#pragma once

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "brvean/errors.h"
#include "brvean/force_identification.h"
#include "brvean/linear_algebra.h"

namespace brvean {

struct WimSettings {
  std::vector<std::string> channels;  // the record's channels (all weigh)
  int entry_channel = 0;              // index in channels: the detector at x = 0 (a reaction, or a section near it)
  int exit_channel = 0;               // the detector at the far support
  // Where an axle is when the detector's event is at its centroid (the
  // middle of the steep part of its influence line: 0 for the first
  // support's reaction, a/2 for a section a from it; L, (x_b + L)/2 at the
  // far end), and the event's area per N of axle load (the rise of the
  // influence line there). Derived from the influence lines by the loader
  // (DetectorGeometry).
  double entry_x = 0.0, exit_x = 0.0;
  double entry_gain = 1.0, exit_gain = 1.0;
  double span = 0.0;                  // lane length on the bridge, m
  double smoothing = 0.004;           // s, Gaussian scale of the detector's derivative
  double threshold = 8.0;             // robust standard deviations of the detector
  double min_speed = 5.0, max_speed = 40.0;  // m/s
  double max_axle_spacing = 10.0;     // m: a larger gap starts a new vehicle
  double min_axle_spacing = 0.8;      // m: no two axles closer (tyres): pairings that imply it are wrong
  double block = 60.0;                // s processed at a time (the stream's window)
  bool both_directions = false;       // also vehicles travelling -x (entering at the far support)
  // The opposite lane's event positions and gains on the entry and exit
  // channels (x from the first support), where its influence lines differ
  // from the lane's (a deck); NaN: the lane's.
  double opposite_entry_x = NAN, opposite_exit_x = NAN, opposite_entry_gain = NAN, opposite_exit_gain = NAN;
  // Notches (Hz, zero-phase biquads of quality `notch_q`: bandwidth f / Q)
  // applied to the two detector channels before the derivative: the
  // bridge's own modes ring in the support reactions after every axle step
  // and their derivative makes trains of false events that hide light axles
  // (the 20 m beam's second mode, 20.4 Hz: every ~49 ms at half the
  // threshold). The loader's `auto` takes the model's modes (docs/wim.md).
  std::vector<double> notch_hz;
  double notch_q = 20.0;
  bool notch_from_model = false;  // notch_hz are the model's modes: those above 0.4 x the sampling rate are left out
};

// The checks of a settings struct (InputError naming the field).
void ValidateWimSettings(const WimSettings& s);

// The detectors' event positions and gains (WimSettings) from the influence
// lines of the entry and exit channels: the centroid of the line's rise
// within `reach` m of the first support (its fall towards the last), and the
// size of that rise or fall.
void DetectorGeometry(const InfluenceLineTable& lines, double reach, WimSettings* s);

struct WimVehicle {
  double time = 0.0;                  // s, front axle at x = 0 (a backward vehicle's: as it leaves)
  int direction = 1;                  // +1: travels +x (enters at x = 0); -1: enters at the far support
  double speed = 0.0;                 // m/s
  std::vector<double> spacing;        // m, between consecutive axles
  std::vector<double> weights;        // N, static axle weights
  double gross = 0.0;                 // N
  int presence = 1;                   // vehicles weighed together (multiple presence > 1)
  double fit_rms_percent = 0.0;       // residual of the weighing window, % of the signal RMS
  double lag_spread = 0.0;            // s, spread of the axles' entry-to-exit lags (speed consistency)
  std::vector<double> event_loads;    // N per axle: the detectors' view (mean of its two events' area / gain)
  // Per axle: found at half the threshold (RecoverLeadingAxles) or seen on
  // one side only (PairAxles' stand-ins); the weighing keeps such an axle
  // only if it carries a load (WimStream).
  std::vector<bool> tentative;
  long block = 0;                     // the stream block that found it (WimStream::set_blocks ids)
};

// The time of axle centres found by the detector on one channel.
struct DetectedAxle {
  double time = 0.0;   // s, centroid of the box
  double area = 0.0;   // integral of the detector over the box (~ P a)
  // An event of the other sign on the same channel close by (the other
  // lane's axle over the same support): the two partly cancel, so the area
  // is not this axle's and the load check between entry and exit is waived.
  bool overlapped = false;
};

// Marks the boxes of `a` and `b` (the two signs of one channel's detector)
// closer than `window` s to one of the other list as overlapped.
void MarkOverlaps(std::vector<DetectedAxle>* a, std::vector<DetectedAxle>* b, double window);

// When the vehicle's front axle enters the span and its last axle leaves it
// (either direction).
double EntryTime(const WimVehicle& v, double span);
double LeaveTime(const WimVehicle& v, double span);

// InputError unless every notch is below the Nyquist frequency of step dt.
void CheckNotchesBelowNyquist(const std::vector<double>& hz, double dt);
// `y` through notches at `hz` (quality q), forward and backward (zero phase;
// the ends padded by odd reflection).
Vector NotchFiltered(const Vector& y, double dt, const std::vector<double>& hz, double q);

// Gaussian-smoothed time derivative of `y` (uniform step dt).
Vector SmoothedDerivative(const Vector& y, double dt, double sigma);
// Axle boxes of a detector signal: intervals above `threshold` robust std
// devs (MAD about the median), centroids and areas.
std::vector<DetectedAxle> DetectAxleBoxes(const Vector& detector, double t0, double dt, double threshold,
                                          double* noise = nullptr);

// Vehicles from the entry and exit boxes: paired axle by axle with a common
// lag, speed and spacings; weights left empty. Single box pairs are
// returned too (one-axle "vehicles": a two-axle truck whose light axle was
// missed, or noise); WimStream keeps vehicles of two or more axles only.
// `misfit` (optional) scores a candidate vehicle against the record (lower
// is better: WimStream weighs it alone and returns its residual); it
// decides between candidate pairings of equal length.
// `stand_ins` (two directions): the other lane's events of the other sign
// on the entry and exit channels, in time order. Where an axle's event on
// one side is missing — cancelled by the other lane's axle over the same
// support — and such an event sits where it should be, the axle is taken
// with it (`tentative`, its load from the side that saw it). Runs are ranked
// by their axles seen on both sides, then by misfit, then by length, so a
// stand-in never makes a run win by length alone.
struct StandIns {
  const std::vector<DetectedAxle>* entry = nullptr;
  const std::vector<DetectedAxle>* exit = nullptr;
};
std::vector<WimVehicle> PairAxles(const std::vector<DetectedAxle>& entry, const std::vector<DetectedAxle>& exit,
                                  const WimSettings& s,
                                  const std::function<double(const WimVehicle&)>& misfit = nullptr,
                                  const StandIns* stand_ins = nullptr);

// A steer axle too light for the detector's threshold (an empty truck's):
// for each vehicle, the nearest pair of weaker boxes (found with a lower
// threshold) ahead of its front axle at its lag becomes its first axle
// (`tentative`); the weighing keeps it only if it carries a load (see
// WimStream).
void RecoverLeadingAxles(const std::vector<DetectedAxle>& entry, const std::vector<DetectedAxle>& exit,
                         const WimSettings& s, std::vector<WimVehicle>* vehicles);

// The settings seen from the far support (x' = span - x): the detectors'
// roles, positions and gains swapped (the opposite lane's, if given), for
// pairing the opposite lane's axles.
WimSettings MirroredSettings(const WimSettings& s);

// Weighs `vehicles` (in place: weights, gross, presence, fit) on the samples
// `y` (rows from time t0, step dt; columns the settings' channels) with the
// influence lines `lines` (one column per channel, per N) and, for vehicles
// of direction -1, `opposite` (the opposite lane's, same x and channels;
// nullptr: `lines`).
void WeighVehicles(const Matrix& y, double t0, double dt, const InfluenceLineTable& lines, const WimSettings& s,
                   std::vector<WimVehicle>* vehicles, const InfluenceLineTable* opposite = nullptr);

// A stream processor: feed samples block by block (any sizes, in time
// order); vehicles come out, in time order, once everything they need has
// been seen. Memory: about block + margin seconds of samples.
class WimStream {
 public:
  // `opposite`: the opposite lane's influence lines (both_directions; empty:
  // `lines`, as for a beam).
  WimStream(WimSettings settings, InfluenceLineTable lines, double dt, InfluenceLineTable opposite = {});
  // Appends samples (rows: times t0 + k dt, continuing the stream).
  void feed(double t0, const Matrix& y);
  // No more samples: processes what is left.
  void finish();
  // Vehicles found since the last call, in time order.
  std::vector<WimVehicle> take();
  double seconds_processed() const { return processed_; }
  // Blocks are numbered from `base`; only those `keep` accepts are analysed
  // (a rank of an MPI run takes every N-th); the others are read past.
  void set_blocks(long base, std::function<bool(long)> keep);
  // Blocks passed so far (analysed or not).
  long blocks() const { return static_cast<long>(block_); }
  // The detectors' noise per analysed block: each detector signal's robust
  // std dev (DetectAxleBoxes' MAD scale), in the detector's units (channel
  // units / s); and its median over the blocks (NaN before any block).
  struct BlockNoise {
    long block = 0;
    double entry = 0, exit = 0;
  };
  const std::vector<BlockNoise>& detector_noise() const { return noise_; }
  double entry_detector_noise() const;
  double exit_detector_noise() const;

 private:
  void process(bool final);
  std::vector<WimVehicle> analyse(Eigen::Index w0, Eigen::Index w1, double* entry_noise, double* exit_noise) const;
  WimSettings s_;
  InfluenceLineTable lines_, opposite_;
  double dt_;
  Eigen::Index block_rows_ = 0, margin_rows_ = 0;
  double time0_ = 0.0;             // time of the stream's first sample
  bool started_ = false;
  Matrix buffer_;                  // rows x channels
  Eigen::Index rows_ = 0;          // rows held
  Eigen::Index buffer_index_ = 0;  // stream index of the buffer's first row
  Eigen::Index block_ = 0;         // the next block to process
  long block_base_ = 0;
  std::function<bool(long)> keep_;
  double processed_ = 0.0;
  std::vector<WimVehicle> out_;
  std::vector<BlockNoise> noise_;
};

// The lightest axle a detector finds (N) at `speed`: `threshold` x the
// detector's noise (entry_detector_noise, ...) over the detector's peak for
// a unit axle load crossing at that speed (its influence line of `lines`
// sampled at dt, through the stream's notches and smoothed derivative;
// the entry detector's rise, the exit's fall). The noise-based limit of
// detection; the weighing needs the axle found at both detectors.
double WimSmallestAxle(const WimSettings& s, const InfluenceLineTable& lines, double dt, bool entry,
                       double detector_noise, double speed);

// COST 323 (European specification on WIM of road vehicles, 1999/2002)
// tolerances delta (%) of the classes A(5), B+(7), B(10), C(15), D+(20),
// D(25) per criterion; a criterion meets a class when the estimated share
// of results within +-delta reaches the confidence pi0.
struct AccuracyCriterion {
  std::string name;         // gross_weight, group_of_axles, single_axle, axle_of_group, speed, axle_spacing
  int count = 0;
  double mean = 0.0, std_dev = 0.0;  // of the relative errors, %
  double share_within[6] = {0, 0, 0, 0, 0, 0};  // estimated share within each class's delta
  std::string accuracy_class;        // best class met ("E" when none)
};
// Student's t distribution function (nu degrees of freedom).
double StudentCdf(double t, double nu);
// Classes' names and tolerances per criterion (rows as AccuracyCriterion names).
const std::vector<std::string>& Cost323Classes();
const std::vector<double>& Cost323Tolerances(const std::string& criterion);
// The criterion's statistics and class for relative errors (%), with the
// Student-t prediction of the share within +-delta from n results (mean m,
// std s): F((delta - m)/(s sqrt(1 + 1/n))) - F((-delta - m)/(s sqrt(1 + 1/n))).
AccuracyCriterion Cost323Criterion(const std::string& name, const std::vector<double>& errors_percent, double pi0);

// Results against a reference list of weighed vehicles (the same struct:
// time, direction, speed, spacings, static axle weights). Each reference
// vehicle is matched to the nearest result of its direction within
// `tolerance` s of its time (one to one, nearest pairs first).
struct WimAccuracy {
  int reference = 0, detected = 0, matched = 0, axles_right = 0;
  int flagged = 0;  // detected vehicles whose vehicles.csv flag is not empty (counted, not left out)
  double detection_rate = 0, false_rate = 0, axle_count_rate = 0;
  double spacing_max_error = 0;  // m, over the matched vehicles with the right axle count
  double spacing_within_10cm = 0;  // share of spacings within 0.1 m
  std::vector<AccuracyCriterion> criteria;  // gross_weight, group_of_axles, single_axle, axle_of_group, speed, axle_spacing
  std::string weight_class;                 // the worst of the four weight criteria
  struct Group {
    std::string name;  // "axles=5", "presence=1", "presence>1", "direction=backward" (if any)
    int reference = 0, matched = 0;
    AccuracyCriterion gross;
  };
  std::vector<Group> groups;
};
// The vehicle's class (vehicles.csv `class`): "light" under 3.5 t gross;
// otherwise its axle groups front to back, each as its number of axles,
// joined by '-' (axles less than `group_spacing` apart form a group: EU
// Directive 96/53/EC's tandem, 2.0 m): a two-axle rigid truck "1-1", a
// three-axle rigid "1-2", a 3S2 "1-2-2", a 3S3 "1-2-3".
std::string WimVehicleClass(const WimVehicle& v, double group_spacing = 2.0);
// Why a result is not a valid weighing (vehicles.csv `flag`; empty: valid),
// the reasons joined by "; ": more axles than vehicles.csv holds
// (kWimMaxAxles: vehicles merged), a speed outside wim.speed_range, a fit
// residual above kWimFlagFitPercent of the signal (ASSUMPTION: 30%, between
// the shipped 20 m example's fits, up to 24% for light two-axle vehicles
// with their gross within 4.2%, and the 76-84% of vehicles paired across a
// platoon; there the one above it, 37%, is 9.4% off), a negative axle weight.
constexpr int kWimMaxAxles = 13;
constexpr double kWimFlagFitPercent = 30.0;
std::string WimQualityFlag(const WimVehicle& v, const WimSettings& settings);

// Axles less than `group_spacing` apart form a group (tandem, tridem; EU
// Directive 96/53/EC: 2.0 m).
WimAccuracy CompareWithReference(const std::vector<WimVehicle>& results, const std::vector<WimVehicle>& reference,
                                 double pi0, double tolerance = 0.3, double group_spacing = 2.0);

}  // namespace brvean
