// The pieces of identification, internal to inverse/:
//   - the records' channels as the bridge model's response functionals, and
//     the static response of a channel to a unit axle load (Moses' weighing,
//     influence-line calibration, kinematics and the time-domain method);
//   - the moving-force operator: the records as a linear map of the axle
//     force samples, built on the forward model's modal dynamics
//     (impulse_response.h), and the record resampled to the identification
//     rate;
//   - the priors on the force histories behind one interface, working from
//     the normal equations of the weighted problem (smooth_prior.cpp,
//     spectral_prior.cpp, vehicle_prior.cpp);
//   - Moses' static fit shared by identify and its gross-weight check.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "brvean/force_identification.h"
#include "brvean/interaction_solver.h"
#include "brvean/trajectory.h"

namespace brvean::identification {

// The compiled outputs behind the record's channels.
// The channels' functionals; `static_response`: refuse channels without one (accelerations).
std::vector<const ResponseFunctional*> ChannelFunctionals(const PreparedBridge& prepared, const MeasuredRecord& record,
                                                          bool static_response);

// Static responses of the record's channels to a unit axle load, from the
// model by reciprocity (one solve per channel).
class StaticAxleResponse {
 public:
  StaticAxleResponse(const PreparedBridge& prepared, const MeasuredRecord& record);
  int channels() const { return static_cast<int>(rows_.size()); }
  // out(c) += response of channel c to a unit load of `axle` at x.
  void add(const AxleLine& axle, double x, Eigen::Ref<Vector> out) const;

 private:
  const BridgeModel& model_;
  std::vector<const ResponseFunctional*> rows_;
  Matrix kinv_rows_;
};

// 1 / ChannelNoise (record.h): the channel weights of Moses' fit and the
// kinematics estimate, as of calibration and the time-domain method.
Vector ChannelWeights(const MeasuredRecord& record);

// Moses' fit with the influence lines of `table`, or of the bridge `prepared`
// (exactly one of them given).
IdentificationResult StaticWeights(const Config& config, const MeasuredRecord& record,
                                   const InfluenceLineTable* table, const PreparedBridge* prepared);

// The record as block means at the identification rate.
struct ResampledRecord {
  std::vector<double> time;
  Matrix values;  // time x channels
  int block = 1;  // record samples a mean
  double dt = 0.0;
};
ResampledRecord Resample(const MeasuredRecord& record, double rate_hz);

// The run's axle force column `col` averaged over its samples in [lo, hi),
// as the resampling averages the record (scores and bounds against a known
// run); NaN if none. *from: where to start looking, advanced to the first
// sample at or after lo (blocks in increasing time).
double TruthBlockMean(const SimulationResult& truth, int col, double lo, double hi, size_t* from);

// An axle of the run and the identification samples while it is on the
// bridge: its unknowns are columns [column, column + last - first].
struct AxleWindow : AxleLine {
  int vehicle = 0;
  Trajectory trajectory{0.0, 0.0, 0.0};
  int first = -1, last = -1;
  int column = 0;
  int length() const { return last - first + 1; }
};
// InputError for an axle never on the bridge during the record.
std::vector<AxleWindow> AxleWindows(const Config& config, const std::vector<double>& time, int* unknowns);

// The moving-force operator A, in state-space form. A's rows are
// step-major, channel-minor over the resampled record (`steps` steps of
// `channels` channels); its columns the axles' force samples (piecewise
// linear between samples, moving with the axle inside a step on fine
// sub-steps of at most 1 ms and T1/100), through the retained modes plus the
// quasi-static response of the truncated ones. Column i, the sample of step
// j = sample[i], is zero before step j (its load has not begun); in step j
// its rows are near.col(i) (its impulses up to that instant, and the
// truncated modes' static response); from step j + 1 on its load is over,
// and they are the free vibration of the modal states it has left:
//   A(step k, i) = output S^(k - j - 1) state.col(i),   k > j,
// S = step, each mode's fine Newmark step to the power of the sub-steps (3
// x 3 per mode: q, q', q''). Storage O(columns x modes) where the dense A is
// O(columns x steps x channels).
struct MovingForceOperator {
  int steps = 0, channels = 0;
  std::vector<int> sample;  // each column's step
  Matrix near;              // channels x columns
  Matrix state;             // 3 modes x columns: the states at sample + 1
  Matrix output;            // channels x 3 modes: the channels on the modal states
  Matrix step;              // 3 x 3 modes: S, mode m in columns 3m .. 3m + 2
  int columns() const { return static_cast<int>(sample.size()); }
  Matrix dense() const;                 // A itself
  Vector apply(const Vector& f) const;  // A f (O(steps x modes))
};
MovingForceOperator BuildMovingForceOperator(const PreparedBridge& prepared, const Config& config,
                                             const std::vector<const ResponseFunctional*>& rows,
                                             const std::vector<AxleWindow>& axles, const std::vector<double>& time,
                                             double dt, int unknowns);

// A^T W^2 A and b = A^T W^2 y from A's state-space form, W = diag of 1 /
// sigma_c per row of channel c (`weight`: each channel's 1 / sigma), y the
// record (steps x channels): O(columns^2 x modes) where the dense product
// is O(columns^2 x steps x channels) (moving_force_gram.cpp). On `threads`
// threads, the same bits for every count.
Matrix MovingForceGram(const MovingForceOperator& a, const Vector& weight, const Matrix& values, Vector* rhs,
                       int threads);

// One axle's unknowns: its first column, how many samples, and its prior
// scale s_i (its static weight relative to the mean); its vehicle, the time
// of its first sample (s), and how long after its vehicle's first axle it
// meets a point of the road (s): the vehicle prior's rigid-body delays.
struct AxleBlock {
  int column = 0, length = 0;
  double scale = 1.0;
  int vehicle = 0;
  double start = 0.0, delay = 0.0;
};

// What every prior works from: the normal equations of the weighted problem.
struct NormalEquations {
  Matrix normal;  // A^T W^2 A
  Vector rhs;     // A^T W^2 y
  double wy2 = 0.0;  // ||W y||^2
  int equations = 0;
  std::vector<AxleBlock> blocks;
  double dt = 0.0;           // identification step
  double weight_mean = 0.0;  // mean static axle weight (N), the prior's amplitude scale
};

// The square root of a positive semi-definite matrix (eigenvalues clipped
// at 0), from the lower triangle (symmetrise first where it may not be
// exactly symmetric). RunError naming `who` if the decomposition fails.
Matrix SymmetricRoot(const Matrix& cov, const std::string& who);

// A prior on the axle force histories (force_identification.h, ForcePrior).
class Prior {
 public:
  virtual ~Prior() = default;
  virtual ForcePrior kind() const = 0;
  // The force samples under this prior; fills its part of `res` (weight or
  // lines, residual and solution norms, evidence, criterion).
  virtual Vector solve(const NormalEquations& ne, IdentificationResult* res) const = 0;
  // Its log evidence with the hyperparameters integrated out (NaN if none):
  // what `prior: auto` compares.
  virtual double criterion(const IdentificationResult& res) const = 0;
  // Copies its evidence fields from one result to another (auto reports
  // every prior's).
  virtual void copy_evidence(const IdentificationResult& from, IdentificationResult* to) const = 0;
};
std::unique_ptr<Prior> MakeSmoothPrior(const IdentificationSpec& spec);
// Appends a warning to the result's ("; " between warnings).
void AddWarning(IdentificationResult* res, const std::string& what);
// A number in 3 significant digits for messages.
std::string ShortNumber(double v);
// A positive definite block-diagonal B: block k covers the rows and columns
// start[k] .. start[k] + block[k].rows() - 1, the blocks in order and
// together all of them (the smooth prior's penalty: one block per axle,
// dense because of the mean reversion).
struct BlockDiagonal {
  std::vector<int> start;
  std::vector<Matrix> block;
  Matrix dense() const;
};
// The generalised eigenvalues of N v = lam B v (ascending) and c = V^T rhs
// for the B-orthonormal eigenvectors V, without forming V (smooth_prior.cpp).
void GeneralisedSpectrum(const Matrix& normal, const BlockDiagonal& b, const Vector& rhs, Vector* lam, Vector* c);
// The inverse of the lower triangle of `l` (its upper part ignored), by
// blocks at matrix-product speed (spectral_prior.cpp; the spectral and
// vehicle priors' inverses from their Cholesky factors).
Matrix LowerInverse(const Matrix& l);
std::unique_ptr<Prior> MakeSpectralPrior(double max_frequency);
std::unique_ptr<Prior> MakeVehiclePrior();
// The known-vehicle prior (known_vehicle_prior.cpp): the joint covariance
// of the axles' forces (unknowns x unknowns, each axle's mean free) from the
// config's vehicle simulated on `roads` other roads of its roughness (InputError
// for a vehicle without dynamics or a road without a random roughness), and
// the prior on it.
// The runs' axle force column of `ax` ("axle:<v>:<n>"; InternalError if
// none), and the axles' joint force covariance over the identification grid
// `time` (step dt): each run's block means (TruthBlockMean) over the samples
// every axle of it covers from the first, their means removed, the biased
// auto- and cross-covariances c_ab(tau) = sum_k g_a(k + tau) g_b(k) / K
// averaged over the runs, at each pair of unknowns' lag, plus a wide mean
// per axle (10 x its largest force) on its block (known_vehicle_prior.cpp;
// the joint bound's prior too, identification_bound.cpp).
int RunAxleColumn(const SimulationResult& run, const AxleWindow& ax);
Matrix JointForceCovariance(const std::vector<const SimulationResult*>& runs, const std::vector<AxleWindow>& axles,
                            const std::vector<double>& time, double dt, int unknowns);
// The InputErrors alone (roads 1 - 64; classes A - H, each once, an ISO 8608
// road; a random road; a vehicle with dynamics); `who` the messages' subject.
void CheckKnownVehicle(const Config& config, int roads, const std::vector<std::string>& classes = {},
                       const std::string& who = "the known-vehicle prior");
// The known-vehicle prior's candidates: one per class of `classes` (the
// config's road.roughness at that ISO 8608 class), or the config's road
// alone when it is empty; each with its roads' covariance. `classes` as
// CheckKnownVehicle accepts them (IdentifyForces checks first).
std::vector<std::unique_ptr<Prior>> KnownVehiclePriors(const Config& config, const PreparedBridge& prepared,
                                                       const std::vector<AxleWindow>& axles,
                                                       const std::vector<double>& time, double dt, int unknowns,
                                                       int roads, const std::vector<std::string>& classes);
Matrix KnownVehicleCovariance(const Config& config, const PreparedBridge& prepared, const std::vector<AxleWindow>& axles,
                              const std::vector<double>& time, double dt, int unknowns, int roads);
std::unique_ptr<Prior> MakeKnownVehiclePrior(Matrix covariance, int roads, std::string road_class = "");

// The vehicle prior's log evidence at the given amplitude (of the dynamic
// part, relative to the mean static weight), quarter car, road coherence
// and pitch ratio of a vehicle's rigid body and its axles' dynamic scales
// (per block; each vehicle's first axle's taken as 1; empty: all 1), the
// noise scale maximised: -inf where the car is infeasible or a
// factorisation fails.
// With `mean` and `beta`: the posterior mean of the forces and the noise
// precision scale. (vehicle_prior.cpp; here for the tests' independent
// check of the formula.)
double VehicleLogEvidence(const NormalEquations& ne, double amplitude, const QuarterCarSpectrum& car,
                          double coherence, double pitch_ratio, const std::vector<double>& axle_scales, Vector* mean,
                          double* beta);
// The same and its gradient in the coordinates the hyperparameters are
// searched in: the logs of the amplitude, the car's body and hop
// frequencies, damping and mass ratio, the coherence itself, the log of the
// pitch ratio, the logs of the axle scales of every block after the first
// of its vehicle, in that order (the coherence, pitch and scales only where
// a vehicle has two axles or more).
double VehicleLogEvidenceGradient(const NormalEquations& ne, double amplitude, const QuarterCarSpectrum& car,
                                  double coherence, double pitch_ratio, const std::vector<double>& axle_scales,
                                  Vector* grad);

}  // namespace brvean::identification
