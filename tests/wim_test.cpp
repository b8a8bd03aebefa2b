// Bridge WIM pieces against results computed here independently:
// Student's t quantiles from tables, COST 323 classes from the normal limit,
// detector geometry from closed-form influence lines, axle pairing on boxes
// placed by hand, and the stream on a record made from closed-form static
// influence lines (a moving-load record the weighing must invert exactly
// but for its noise).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "brvean/wim.h"

namespace brvean {
namespace {

// Simply supported span L: reaction at x = 0, at x = L and the moment at
// section a under a unit load at x (0 off the span).
double R0(double x, double L) { return x >= 0 && x <= L ? 1 - x / L : 0; }
double R1(double x, double L) { return x >= 0 && x <= L ? x / L : 0; }
double M(double x, double a, double L) { return x < 0 || x > L ? 0 : x <= a ? x * (L - a) / L : a * (L - x) / L; }

InfluenceLineTable Lines(double L) {
  InfluenceLineTable t;
  t.channels = {"r0", "q1", "mid", "q3", "r1"};
  for (int k = 0; k <= 400; ++k) t.x.push_back(L * k / 400);
  t.values.resize(401, 5);
  for (int k = 0; k <= 400; ++k) {
    const double x = t.x[k];
    t.values.row(k) << R0(x, L), M(x, L / 4, L), M(x, L / 2, L), M(x, 3 * L / 4, L), R1(x, L);
  }
  return t;
}

WimSettings Settings(double L) {
  WimSettings s;
  s.channels = {"r0", "q1", "mid", "q3", "r1"};
  s.entry_channel = 0;
  s.exit_channel = 4;
  s.span = L;
  s.entry_x = 0;
  s.exit_x = L;
  return s;
}

TEST(Wim, NotchRemovesItsFrequencyAndPassesTheRest) {
  // A notch of quality Q at f0 has |H(f)|^2 = (1 - r^2)^2 / ((1 - r^2)^2 +
  // (r / Q)^2), r = f / f0 (the analog prototype; the bilinear transform
  // moves it by tan(pi f dt) / (pi f dt) - 1 < 1% here); forward and
  // backward the amplitude gain is |H|^2, with no phase shift. Sines at
  // 512 Hz, measured away from the ends: at f0 gone, at 2 f0 ~0.965, DC 1.
  const double dt = 1.0 / 512, f0 = 20.0, q = 5.0;
  const int n = 8192;
  auto through = [&](double f, double phase) {
    Vector y(n);
    for (int k = 0; k < n; ++k) y(k) = 3.0 + std::sin(2 * M_PI * f * k * dt + phase);
    return NotchFiltered(y, dt, {f0}, q);
  };
  auto amplitude = [&](const Vector& y, double f) {
    // Least-squares sine and cosine at f over the middle half, and the mean.
    double sc = 0, cc = 0, ss = 0, ys = 0, yc = 0;
    for (int k = n / 4; k < 3 * n / 4; ++k) {
      const double s1 = std::sin(2 * M_PI * f * k * dt), c1 = std::cos(2 * M_PI * f * k * dt);
      ss += s1 * s1, cc += c1 * c1, sc += s1 * c1, ys += (y(k) - 3.0) * s1, yc += (y(k) - 3.0) * c1;
    }
    const double det = ss * cc - sc * sc, a = (ys * cc - yc * sc) / det, b = (yc * ss - ys * sc) / det;
    return std::hypot(a, b);
  };
  EXPECT_LT(amplitude(through(f0, 0.3), f0), 0.01);
  const double r = 2.0, h2 = std::pow(1 - r * r, 2) / (std::pow(1 - r * r, 2) + std::pow(r / q, 2));
  EXPECT_NEAR(amplitude(through(2 * f0, 0.3), 2 * f0), h2, 0.01);
  const double r2 = 0.25, h2b = std::pow(1 - r2 * r2, 2) / (std::pow(1 - r2 * r2, 2) + std::pow(r2 / q, 2));
  EXPECT_NEAR(amplitude(through(0.25 * f0, 0.3), 0.25 * f0), h2b, 0.01);
  // No phase shift (zero phase): the 2 f0 sine keeps its zero crossings.
  const Vector y = through(2 * f0, 0.0);
  EXPECT_NEAR(y(n / 2) - 3.0, h2 * std::sin(2 * M_PI * 2 * f0 * (n / 2) * dt), 0.01);
  // A constant passes untouched, ends included.
  const Vector c = NotchFiltered(Vector::Constant(500, 7.0), dt, {f0}, q);
  EXPECT_NEAR((c.array() - 7.0).abs().maxCoeff(), 0.0, 1e-9);
}

TEST(Wim, StudentCdfMatchesTables) {
  // Two-sided 95% points t_{0.975}: 12.706 (1), 2.228139 (10), 2.042272 (30);
  // one-sided 95%: 2.353363 (3). Normal limit: 1.959964 -> 0.975.
  EXPECT_NEAR(StudentCdf(12.7062, 1), 0.975, 1e-5);
  EXPECT_NEAR(StudentCdf(2.228139, 10), 0.975, 1e-6);
  EXPECT_NEAR(StudentCdf(2.042272, 30), 0.975, 1e-6);
  EXPECT_NEAR(StudentCdf(2.353363, 3), 0.95, 1e-6);
  EXPECT_NEAR(StudentCdf(-2.353363, 3), 0.05, 1e-6);
  EXPECT_NEAR(StudentCdf(1.959964, 1e7), 0.975, 1e-6);
  EXPECT_DOUBLE_EQ(StudentCdf(0.0, 5), 0.5);
}

TEST(Wim, Cost323ClassFromTheNormalLimit) {
  // 400 errors of mean 0 and std 6% (a symmetric sample): the share within
  // delta tends to 2 Phi(delta / 6) - 1: 0.904 at 10% (B fails), 0.9876 at
  // 15% -> class C(15) for gross weight at pi0 = 0.95.
  std::vector<double> e;
  for (int k = 0; k < 200; ++k) {
    const double z = std::sqrt(2.0) * std::erfc(2.0 * (k + 0.5) / 400.0) ;  // any spread; rescaled below
    e.push_back(z);
    e.push_back(-z);
  }
  double s2 = 0;
  for (double v : e) s2 += v * v / (e.size() - 1);
  for (double& v : e) v *= 6.0 / std::sqrt(s2);
  const AccuracyCriterion c = Cost323Criterion("gross_weight", e, 0.95);
  EXPECT_NEAR(c.std_dev, 6.0, 1e-9);
  EXPECT_NEAR(c.mean, 0.0, 1e-9);
  EXPECT_NEAR(c.share_within[2], std::erf(10.0 / 6.0 / std::sqrt(2.0)), 2e-3);
  EXPECT_NEAR(c.share_within[3], std::erf(15.0 / 6.0 / std::sqrt(2.0)), 2e-3);
  EXPECT_EQ(c.accuracy_class, "C(15)");
  // Single axles have wider tolerances (20% at C): 6% std passes B(15) there.
  EXPECT_EQ(Cost323Criterion("single_axle", e, 0.95).accuracy_class, "B(10)");
  EXPECT_EQ(Cost323Criterion("gross_weight", {1.0}, 0.95).accuracy_class, "-");
}

TEST(Wim, DetectorGeometryOfReactionsAndNearSupportSections) {
  // Reactions: the line jumps by 1 at the support (event at the support,
  // gain 1). A section a = 0.5 m from the support: the line rises to
  // a (L - a) / L over [0, a] (event at a / 2).
  const double L = 20;
  WimSettings s = Settings(L);
  DetectorGeometry(Lines(L), 2.0, &s);
  EXPECT_NEAR(s.entry_x, 0.0, 1e-12);
  EXPECT_NEAR(s.exit_x, L, 1e-12);
  EXPECT_NEAR(s.entry_gain, 1.0, 1e-12);
  EXPECT_NEAR(s.exit_gain, 1.0, 1e-12);
  InfluenceLineTable t = Lines(L);
  for (int k = 0; k <= 400; ++k) t.values(k, 0) = M(t.x[k], 0.5, L), t.values(k, 4) = M(t.x[k], L - 0.5, L);
  DetectorGeometry(t, 2.0, &s);
  EXPECT_NEAR(s.entry_x, 0.25, 1e-9);
  EXPECT_NEAR(s.exit_x, L - 0.25, 1e-9);
  EXPECT_NEAR(s.entry_gain, 0.5 * 19.5 / 20, 1e-12);
}

TEST(Wim, CloseAxlesSharingAnIntervalAreSplitAtTheValley) {
  // Two events 45 ms apart (a tandem at ~29 m/s), Gaussian of 12 ms each,
  // heights 1 and 0.8: between them the signal falls to ~0.31, above the
  // lower threshold (4 x the 0.01 noise), so one interval holds both; the
  // valley is under half the smaller peak (0.4), so it is cut there. Each
  // part's centroid is near its own peak (pulled < 3 ms towards the other by
  // the cut tails) and the areas keep their ratio 1 : 0.8 to ~10%.
  const double dt = 1.0 / 1024, sigma = 0.012;
  const int n = 2048;
  Vector d(n);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal;
  for (int k = 0; k < n; ++k) {
    const double t = k * dt;
    d(k) = std::exp(-0.5 * std::pow((t - 1.0) / sigma, 2)) + 0.8 * std::exp(-0.5 * std::pow((t - 1.045) / sigma, 2)) +
           0.01 * normal(rng);
  }
  const std::vector<DetectedAxle> boxes = DetectAxleBoxes(d, 0.0, dt, 8.0);
  ASSERT_EQ(boxes.size(), 2u);
  EXPECT_NEAR(boxes[0].time, 1.0, 0.003);
  EXPECT_NEAR(boxes[1].time, 1.045, 0.003);
  EXPECT_NEAR(boxes[1].area / boxes[0].area, 0.8, 0.08);
}

// Boxes of axles at offsets behind a front reaching x = 0 at t0, speed v.
void AddBoxes(double t0, double v, const std::vector<double>& offsets, const std::vector<double>& loads,
              const WimSettings& s, std::vector<DetectedAxle>* in, std::vector<DetectedAxle>* out) {
  for (size_t k = 0; k < offsets.size(); ++k) {
    in->push_back({t0 + (offsets[k] + s.entry_x) / v, loads[k]});
    out->push_back({t0 + (offsets[k] + s.exit_x) / v, loads[k]});
  }
}

TEST(Wim, PairingRecoversSpeedsAndSpacingsUnderMultiplePresence) {
  // A 5-axle truck (21 m/s) followed 1.6 s later by a 3-axle one (24 m/s):
  // both on the 20 m span together; a stray box among the exits.
  const double L = 20;
  const WimSettings s = Settings(L);
  std::vector<DetectedAxle> in, out;
  AddBoxes(10.0, 21.0, {0, 3.6, 4.9, 11.6, 12.9}, {55e3, 85e3, 85e3, 80e3, 80e3}, s, &in, &out);
  AddBoxes(11.6, 24.0, {0, 4.2, 5.55}, {60e3, 90e3, 90e3}, s, &in, &out);
  out.push_back({11.05, 20e3});
  auto by_time = [](const DetectedAxle& a, const DetectedAxle& b) { return a.time < b.time; };
  std::sort(in.begin(), in.end(), by_time);
  std::sort(out.begin(), out.end(), by_time);
  const std::vector<WimVehicle> v = PairAxles(in, out, s);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_NEAR(v[0].time, 10.0, 1e-9);
  EXPECT_NEAR(v[0].speed, 21.0, 1e-9);
  ASSERT_EQ(v[0].spacing.size(), 4u);
  EXPECT_NEAR(v[0].spacing[2], 6.7, 1e-9);
  EXPECT_NEAR(v[1].speed, 24.0, 1e-9);
  ASSERT_EQ(v[1].spacing.size(), 2u);
  EXPECT_NEAR(v[1].spacing[1], 1.35, 1e-9);
}

// A truck of static axle loads: its front axle at x = 0 at t0 (direction
// -1: as it leaves, having entered at the far support).
struct Truck {
  double t0, v;
  int direction;
  std::vector<double> offsets, loads;
};

// The record of `trucks` through the closed-form lines: n samples at dt,
// columns r0, q1, mid, q3, r1; white noise of `noise` x each channel's RMS
// over a tenth of the record and a drift of `drift` x that RMS.
Matrix StaticRecord(const std::vector<Truck>& trucks, double L, double dt, int n, double noise, double drift,
                    unsigned seed) {
  Matrix y = Matrix::Zero(n, 5);
  for (int k = 0; k < n; ++k)
    for (const Truck& tr : trucks)
      for (size_t a = 0; a < tr.offsets.size(); ++a) {
        // A backward axle `o` behind its front is at x = v (t0 - t) + o.
        const double t = k * dt;
        const double x = tr.direction > 0 ? tr.v * (t - tr.t0) - tr.offsets[a] : tr.v * (tr.t0 - t) + tr.offsets[a];
        y.row(k) += tr.loads[a] * Eigen::RowVectorXd((Eigen::RowVectorXd(5) << R0(x, L), M(x, L / 4, L),
                                                       M(x, L / 2, L), M(x, 3 * L / 4, L), R1(x, L)).finished());
      }
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  for (int c = 0; c < 5; ++c) {
    const double rms = std::sqrt(y.col(c).squaredNorm() / (n / 10.0));
    for (int k = 0; k < n; ++k) y(k, c) += noise * rms * normal(rng) + drift * rms * std::sin(k * dt / 300.0);
  }
  return y;
}

TEST(Wim, StreamWeighsAStaticRecordAndDoesNotDependOnChunks) {
  // Static moving loads through the closed-form lines, 1% noise on each
  // channel's crossing RMS, a slow drift: the weighing inverts the same
  // lines, so the weights come back within the noise (0.5% gross here);
  // fed in one piece or in chunks of 997 rows, the same vehicles bit for bit.
  const double L = 20, dt = 1.0 / 512;
  const WimSettings s = Settings(L);
  const std::vector<Truck> trucks = {{5.0, 22.0, 1, {0, 4.6}, {60e3, 80e3}},
                                     {30.0, 19.0, 1, {0, 3.6, 4.9, 11.6, 12.9}, {50e3, 80e3, 80e3, 75e3, 75e3}},
                                     {31.2, 19.5, 1, {0, 4.2, 5.55}, {55e3, 85e3, 85e3}},
                                     {70.0, 21.0, 1, {0, 1.9, 4.9, 6.25}, {65e3, 65e3, 85e3, 85e3}}};
  const int n = static_cast<int>(100.0 / dt);
  const Matrix y = StaticRecord(trucks, L, dt, n, 0.01, 0.02, 7);
  auto run = [&](int chunk) {
    WimStream stream(s, Lines(L), dt);
    std::vector<WimVehicle> all;
    for (int k = 0; k < n; k += chunk) {
      stream.feed(k * dt, y.middleRows(k, std::min(chunk, n - k)));
      for (auto& v : stream.take()) all.push_back(v);
    }
    stream.finish();
    for (auto& v : stream.take()) all.push_back(v);
    return all;
  };
  const std::vector<WimVehicle> whole = run(n), chunks = run(997);
  ASSERT_EQ(whole.size(), trucks.size());
  ASSERT_EQ(chunks.size(), trucks.size());
  for (size_t i = 0; i < trucks.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(whole[i].time, chunks[i].time);
    EXPECT_EQ(whole[i].weights, chunks[i].weights);
    ASSERT_EQ(whole[i].weights.size(), trucks[i].loads.size());
    double gross = 0;
    for (double w : trucks[i].loads) gross += w;
    EXPECT_NEAR(whole[i].gross / gross, 1.0, 0.005);
    EXPECT_NEAR(whole[i].speed / trucks[i].v, 1.0, 0.003);
    EXPECT_NEAR(whole[i].time, trucks[i].t0, 0.01);
    EXPECT_EQ(whole[i].presence, i == 1 || i == 2 ? 2 : 1);
  }
}

// The stated limit of detection against the filter's own arithmetic and
// against the stream itself. Reactions as detectors, white noise of 500 (N,
// N m) per sample at dt = 1/512 s, smoothing s = 4 ms, threshold 8. The
// detector is the smoothed derivative, the kernel k_j = -t_j g(t_j) / sum
// t_j^2 g(t_j) (t_j = j dt, g the Gaussian of scale s, |t| <= 4 s): on
// white noise its std dev is sigma ||k|| (the sum taken here; the
// continuous ||h||^2 = dt / (4 sqrt(pi) s^3) gives the same 32.8 kN/s within
// 0.1%). On traffic the detector's robust scale is wider (the reactions'
// slopes under the trucks, 1 / L per N at speed v), and the stream's
// threshold with it: the limit is stated from the scale measured. An axle steps onto the entry support (R0 jumps from 0 to 1), so a
// unit axle's detector peak is the kernel's one-sided sum sum_{t_j > 0} |k_j|
// (the step between two samples: within a few % of that), at any speed:
// P_min = 8 sigma ||k|| / sum_{t_j > 0} |k_j|. Three-axle trucks (60 kN, X,
// 80 kN at 0, 3, 6 m, 20 m/s) then keep their middle axle at X = 1.6 P_min
// (an event of 12.8 noise std devs: missed with probability ~1e-6 a truck)
// and lose it at X = 0.5 P_min (4 std devs: above 8 at 4 std devs of noise
// over the event's few samples, ~1e-4).
TEST(Wim, StatedDetectionLimitHoldsOnTheStream) {
  const double L = 20, dt = 1.0 / 512, sigma = 500;
  const WimSettings s = Settings(L);
  auto record = [&](double middle, unsigned seed) {
    std::vector<Truck> trucks;
    for (int k = 0; k < 8 && middle > 0; ++k)
      trucks.push_back({5.0 + 12.0 * k, 20.0, 1, {0, 3.0, 6.0}, {60e3, middle, 80e3}});
    const int n = static_cast<int>(105.0 / dt);
    Matrix y = StaticRecord(trucks, L, dt, n, 0.0, 0.0, seed);
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> normal;
    for (Eigen::Index k = 0; k < y.rows(); ++k)
      for (int c = 0; c < 5; ++c) y(k, c) += sigma * normal(rng);
    WimStream stream(s, Lines(L), dt);
    stream.feed(0.0, y);
    stream.finish();
    return std::make_pair(stream.take(), stream.entry_detector_noise());
  };
  // The detector's scale on noise alone, then on traffic (where the
  // reactions' slopes under the trucks widen the detector's robust scale:
  // the stream's threshold and so its limit follow it).
  const double quiet = record(0.0, 3).second;
  const double noise = record(10e3, 3).second;
  const int half = static_cast<int>(std::ceil(4 * s.smoothing / dt));
  double ramp = 0, k2 = 0, one_side = 0;
  for (int j = -half; j <= half; ++j) {
    const double t = j * dt, k = -t * std::exp(-0.5 * t * t / (s.smoothing * s.smoothing));
    ramp += -k * t;
    k2 += k * k;
    one_side += j > 0 ? std::abs(k) : 0.0;
  }
  const double gain = std::sqrt(k2) / ramp, peak = one_side / ramp;
  EXPECT_NEAR(quiet, sigma * gain, 0.03 * sigma * gain);
  EXPECT_GT(noise, quiet);
  const double limit = WimSmallestAxle(s, Lines(L), dt, true, noise, 20.0);
  const double closed = s.threshold * noise / peak;
  std::printf("detector noise %.4g without traffic (closed form %.4g), %.4g with; smallest axle %.4g N (closed "
              "form %.4g N)\n",
              quiet, sigma * gain, noise, limit, closed);
  EXPECT_NEAR(limit, closed, 0.05 * closed);
  EXPECT_NEAR(WimSmallestAxle(s, Lines(L), dt, false, noise, 20.0), limit, 0.05 * limit);  // the exit's fall: a step too
  for (const double factor : {1.6, 0.5}) {
    const auto found = record(factor * limit, 11).first;
    ASSERT_EQ(found.size(), 8u) << factor;
    int three = 0;
    for (const WimVehicle& v : found) three += v.weights.size() == 3;
    std::printf("middle axle %.1f x the limit: found on %d of 8 trucks\n", factor, three);
    if (factor > 1) EXPECT_EQ(three, 8);
    else EXPECT_EQ(three, 0);
  }
}

TEST(Wim, StreamFindsMeetingTrafficInBothDirections) {
  // Two lanes on the beam, opposite directions, static loads through the
  // closed-form lines, 1% noise: a backward truck's axle `o` behind its
  // front is at x = v (T - t) + o (T: its front at x = 0, as it leaves). It
  // enters where r1 rises and leaves where r0 falls, so the detectors' events
  // of the other sign; weighed together with the forward truck it meets
  // (presence 2), both come back within the noise as in the one-way test.
  const double L = 20, dt = 1.0 / 512;
  WimSettings s = Settings(L);
  s.both_directions = true;
  const std::vector<Truck> trucks = {{5.0, 22.0, 1, {0, 4.6}, {60e3, 80e3}},
                                     {20.0, 21.0, -1, {0, 3.6, 4.9, 11.6, 12.9}, {50e3, 80e3, 80e3, 75e3, 75e3}},
                                     {20.3, 19.5, 1, {0, 4.2, 5.55}, {55e3, 85e3, 85e3}},
                                     {45.0, 23.0, -1, {0, 4.6}, {58e3, 90e3}}};
  const int n = static_cast<int>(60.0 / dt);
  const Matrix y = StaticRecord(trucks, L, dt, n, 0.01, 0.0, 11);
  WimStream stream(s, Lines(L), dt);
  stream.feed(0.0, y);
  stream.finish();
  const std::vector<WimVehicle> found = stream.take();
  ASSERT_EQ(found.size(), trucks.size());
  // In order of the time at x = 0: the backward truck 1 leaves at 20.0 s,
  // before the forward truck 2 enters at 20.3 s; they met on the span. (At 20.4 s
  // its second axle would enter within 1 ms of the backward truck's last axle
  // leaving: the two events cancel on r0 and that axle is lost.)
  for (size_t i = 0; i < trucks.size(); ++i) {
    SCOPED_TRACE(i);
    const WimVehicle& v = found[i];
    EXPECT_EQ(v.direction, trucks[i].direction);
    EXPECT_NEAR(v.time, trucks[i].t0, 0.01);
    EXPECT_NEAR(v.speed / trucks[i].v, 1.0, 0.003);
    ASSERT_EQ(v.weights.size(), trucks[i].loads.size());
    for (size_t a = 1; a < trucks[i].offsets.size(); ++a)
      EXPECT_NEAR(v.spacing[a - 1], trucks[i].offsets[a] - trucks[i].offsets[a - 1], 0.05);
    double gross = 0;
    for (double w : trucks[i].loads) gross += w;
    EXPECT_NEAR(v.gross / gross, 1.0, 0.005);
    EXPECT_EQ(v.presence, i == 1 || i == 2 ? 2 : 1);
    // Entry and leave times (the weighing windows) of either direction.
    double length = trucks[i].offsets.back();
    EXPECT_NEAR(EntryTime(v, L), trucks[i].direction > 0 ? trucks[i].t0 : trucks[i].t0 - L / trucks[i].v, 0.02);
    EXPECT_NEAR(LeaveTime(v, L), trucks[i].t0 + (trucks[i].direction > 0 ? L + length : length) / trucks[i].v, 0.02);
  }
  // One direction only: the backward trucks are not vehicles (their
  // detector events have the other sign).
  s.both_directions = false;
  WimStream one_way(s, Lines(L), dt);
  one_way.feed(0.0, y);
  one_way.finish();
  const std::vector<WimVehicle> forward_only = one_way.take();
  for (size_t i = 0; i < trucks.size(); ++i) {
    int near = 0;
    for (const WimVehicle& v : forward_only) near += std::abs(v.time - trucks[i].t0) < 0.1;
    EXPECT_EQ(near, trucks[i].direction > 0 ? 1 : 0) << i;
  }
}

}  // namespace
}  // namespace brvean

namespace brvean {
namespace {

// vehicles.csv's class: axle groups by the 2.0 m tandem rule, "light" under
// 3.5 t; and the quality flag's rules, each alone and together.
TEST(WimClassAndFlag, ClassesByAxleGroupsAndFlagsByRule) {
  WimVehicle v;
  v.speed = 20;
  auto make = [&](std::vector<double> spacing, double axle_kn) {
    v.spacing = spacing;
    v.weights.assign(spacing.size() + 1, axle_kn * 1e3);
    v.gross = axle_kn * 1e3 * static_cast<double>(v.weights.size());
  };
  make({4.6}, 40);
  EXPECT_EQ(WimVehicleClass(v), "1-1");
  make({3.8, 1.3}, 60);
  EXPECT_EQ(WimVehicleClass(v), "1-2");
  make({3.5, 1.3, 6.0, 1.3}, 60);  // 3S2
  EXPECT_EQ(WimVehicleClass(v), "1-2-2");
  make({3.5, 1.3, 6.0, 1.3, 1.3}, 60);  // 3S3
  EXPECT_EQ(WimVehicleClass(v), "1-2-3");
  make({2.6}, 8);  // a car, 1.6 t
  EXPECT_EQ(WimVehicleClass(v), "light");
  make({1.9, 3.0, 1.3}, 60);  // twin steer: 1.9 m < 2.0 m, a group
  EXPECT_EQ(WimVehicleClass(v), "2-2");

  WimSettings s;  // speed range 5 - 40 m/s
  make({4.6}, 40);
  v.fit_rms_percent = 8;
  EXPECT_EQ(WimQualityFlag(v, s), "");
  v.fit_rms_percent = 31;
  EXPECT_EQ(WimQualityFlag(v, s), "fit residual 31%");
  v.fit_rms_percent = 8;
  v.speed = 45;
  EXPECT_EQ(WimQualityFlag(v, s), "speed outside speed_range");
  v.speed = 20;
  v.weights[1] = -1e3;
  EXPECT_EQ(WimQualityFlag(v, s), "negative axle weight");
  make(std::vector<double>(13, 1.3), 30);  // 14 axles: merged
  v.speed = 4;
  EXPECT_EQ(WimQualityFlag(v, s), "14 axles, more than 13 (vehicles merged?); speed outside speed_range");
}

}  // namespace
}  // namespace brvean
