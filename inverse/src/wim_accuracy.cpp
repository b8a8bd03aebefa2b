// COST 323 accuracy classes of WIM results against static reference weights
// (see wim.h).
#include <cmath>
#include <cstdio>
#include <algorithm>
#include <map>
#include <tuple>

#include "brvean/errors.h"
#include "brvean/wim.h"

namespace brvean {
namespace {

// Regularised incomplete beta I_x(a, b) by its continued fraction (modified
// Lentz), the textbook method (e.g. Abramowitz & Stegun 26.5.8).
double IncompleteBeta(double a, double b, double x) {
  if (x <= 0) return 0.0;
  if (x >= 1) return 1.0;
  const double front = std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x));
  if (x > (a + 1) / (a + b + 2)) return 1.0 - IncompleteBeta(b, a, 1.0 - x);
  const double tiny = 1e-300;
  double f = 1.0, c = 1.0, d = 0.0;
  for (int i = 0; i <= 400; ++i) {
    const int m = i / 2;
    double numerator;
    if (i == 0) numerator = 1.0;
    else if (i % 2 == 0) numerator = (m * (b - m) * x) / ((a + 2.0 * m - 1) * (a + 2.0 * m));
    else numerator = -((a + m) * (a + b + m) * x) / ((a + 2.0 * m) * (a + 2.0 * m + 1));
    d = 1.0 + numerator * d;
    if (std::abs(d) < tiny) d = tiny;
    d = 1.0 / d;
    c = 1.0 + numerator / c;
    if (std::abs(c) < tiny) c = tiny;
    const double cd = c * d;
    f *= cd;
    if (std::abs(1.0 - cd) < 1e-15) break;
  }
  return front * (f - 1.0) / a;
}

}  // namespace

// Student's t distribution function with nu degrees of freedom.
double StudentCdf(double t, double nu) {
  const double x = nu / (nu + t * t);
  const double tail = 0.5 * IncompleteBeta(0.5 * nu, 0.5, x);
  return t >= 0 ? 1.0 - tail : tail;
}

const std::vector<std::string>& Cost323Classes() {
  static const std::vector<std::string> names = {"A(5)", "B+(7)", "B(10)", "C(15)", "D+(20)", "D(25)"};
  return names;
}

// COST 323 (1999), tolerances delta (%) of the confidence intervals per class
// A(5) .. D(25): gross weight, group of axles, single axle, axle of a group,
// speed and inter-axle distance.
const std::vector<double>& Cost323Tolerances(const std::string& criterion) {
  static const std::map<std::string, std::vector<double>> table = {
      {"gross_weight", {5, 7, 10, 15, 20, 25}},   {"group_of_axles", {7, 10, 13, 18, 23, 28}},
      {"single_axle", {8, 11, 15, 20, 25, 30}},   {"axle_of_group", {10, 14, 20, 25, 30, 35}},
      {"speed", {2, 3, 4, 6, 8, 10}},             {"axle_spacing", {2, 3, 4, 6, 8, 10}}};
  const auto it = table.find(criterion);
  if (it == table.end()) throw InputError("COST 323: no criterion '" + criterion + "'");
  return it->second;
}

AccuracyCriterion Cost323Criterion(const std::string& name, const std::vector<double>& errors, double pi0) {
  AccuracyCriterion c;
  c.name = name;
  c.count = static_cast<int>(errors.size());
  const std::vector<double>& delta = Cost323Tolerances(name);
  c.accuracy_class = "E";
  if (c.count < 2) {
    c.accuracy_class = "-";  // too few results to say
    return c;
  }
  for (double e : errors) c.mean += e / c.count;
  for (double e : errors) c.std_dev += (e - c.mean) * (e - c.mean) / (c.count - 1);
  c.std_dev = std::sqrt(c.std_dev);
  const double scale = std::max(c.std_dev, 1e-12) * std::sqrt(1.0 + 1.0 / c.count);
  const double nu = c.count - 1;
  for (size_t k = 0; k < delta.size(); ++k)
    c.share_within[k] = StudentCdf((delta[k] - c.mean) / scale, nu) - StudentCdf((-delta[k] - c.mean) / scale, nu);
  for (int k = static_cast<int>(delta.size()) - 1; k >= 0; --k)
    if (c.share_within[k] >= pi0) c.accuracy_class = Cost323Classes()[k];
  return c;
}

namespace {

double Percent(double value, double truth) { return 100.0 * (value - truth) / truth; }

// [first, last] axle indices of each group (consecutive axles closer than `gap`).
std::vector<std::pair<size_t, size_t>> AxleGroups(const WimVehicle& v, double gap) {
  std::vector<std::pair<size_t, size_t>> groups;
  const size_t n = v.weights.size();
  for (size_t a = 0; a < n;) {
    size_t b = a;
    while (b + 1 < n && v.spacing[b] < gap) ++b;
    groups.push_back({a, b});
    a = b + 1;
  }
  return groups;
}

}  // namespace

std::string WimVehicleClass(const WimVehicle& v, double group_spacing) {
  if (v.gross < 3500 * 9.81) return "light";
  std::string c;
  for (const auto& [a, b] : AxleGroups(v, group_spacing)) c += (c.empty() ? "" : "-") + std::to_string(b - a + 1);
  return c;
}

std::string WimQualityFlag(const WimVehicle& v, const WimSettings& s) {
  std::vector<std::string> why;
  if (static_cast<int>(v.weights.size()) > kWimMaxAxles)
    why.push_back(std::to_string(v.weights.size()) + " axles, more than " + std::to_string(kWimMaxAxles) +
                  " (vehicles merged?)");
  if (!(v.speed >= s.min_speed && v.speed <= s.max_speed)) why.push_back("speed outside speed_range");
  if (v.fit_rms_percent > kWimFlagFitPercent) {
    char b[64];
    std::snprintf(b, sizeof b, "fit residual %.0f%%", v.fit_rms_percent);
    why.push_back(b);
  }
  for (double w : v.weights)
    if (w < 0) {
      why.push_back("negative axle weight");
      break;
    }
  std::string flag;
  for (const auto& w : why) flag += (flag.empty() ? "" : "; ") + w;
  return flag;
}

WimAccuracy CompareWithReference(const std::vector<WimVehicle>& results, const std::vector<WimVehicle>& reference,
                                 double pi0, double tolerance, double group_spacing) {
  WimAccuracy acc;
  acc.reference = static_cast<int>(reference.size());
  acc.detected = static_cast<int>(results.size());
  // Candidate pairs within the tolerance, nearest first.
  std::vector<std::tuple<double, size_t, size_t>> pairs;
  size_t lo = 0;
  for (size_t r = 0; r < reference.size(); ++r) {
    while (lo < results.size() && results[lo].time < reference[r].time - tolerance) ++lo;
    for (size_t k = lo; k < results.size() && results[k].time <= reference[r].time + tolerance; ++k)
      if (results[k].direction == reference[r].direction)
        pairs.emplace_back(std::abs(results[k].time - reference[r].time), r, k);
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<int> match(reference.size(), -1);
  std::vector<bool> taken(results.size(), false);
  for (const auto& [d, r, k] : pairs)
    if (match[r] < 0 && !taken[k]) match[r] = static_cast<int>(k), taken[k] = true;

  std::map<std::string, std::vector<double>> errors;
  std::map<std::string, WimAccuracy::Group> groups;
  std::map<std::string, std::vector<double>> group_gross;
  long spacings = 0, within = 0;
  bool two_way = false;
  for (const WimVehicle& v : reference) two_way = two_way || v.direction < 0;
  for (size_t r = 0; r < reference.size(); ++r) {
    const WimVehicle& ref = reference[r];
    std::vector<std::string> keys = {"axles=" + std::to_string(ref.weights.size()),
                                     ref.presence > 1 ? "presence>1" : "presence=1"};
    if (two_way) keys.push_back(ref.direction < 0 ? "direction=backward" : "direction=forward");
    for (const auto& key : keys) ++groups[key].reference;
    if (match[r] < 0) continue;
    const WimVehicle& v = results[match[r]];
    ++acc.matched;
    for (const auto& key : keys) {
      ++groups[key].matched;
      group_gross[key].push_back(Percent(v.gross, ref.gross));
    }
    errors["gross_weight"].push_back(Percent(v.gross, ref.gross));
    errors["speed"].push_back(Percent(v.speed, ref.speed));
    if (v.weights.size() != ref.weights.size()) continue;
    ++acc.axles_right;
    for (size_t k = 0; k < ref.spacing.size(); ++k) {
      const double e = v.spacing[k] - ref.spacing[k];
      acc.spacing_max_error = std::max(acc.spacing_max_error, std::abs(e));
      ++spacings;
      within += std::abs(e) <= 0.1;
      errors["axle_spacing"].push_back(Percent(v.spacing[k], ref.spacing[k]));
    }
    for (const auto& [a, b] : AxleGroups(ref, group_spacing)) {
      if (a == b) {
        errors["single_axle"].push_back(Percent(v.weights[a], ref.weights[a]));
        continue;
      }
      double w = 0, t = 0;
      for (size_t k = a; k <= b; ++k) {
        w += v.weights[k];
        t += ref.weights[k];
        errors["axle_of_group"].push_back(Percent(v.weights[k], ref.weights[k]));
      }
      errors["group_of_axles"].push_back(Percent(w, t));
    }
  }
  acc.detection_rate = acc.reference ? static_cast<double>(acc.matched) / acc.reference : 0.0;
  acc.false_rate = acc.detected ? static_cast<double>(acc.detected - acc.matched) / acc.detected : 0.0;
  acc.axle_count_rate = acc.matched ? static_cast<double>(acc.axles_right) / acc.matched : 0.0;
  acc.spacing_within_10cm = spacings ? static_cast<double>(within) / spacings : 0.0;
  int worst = -1;
  for (const char* name : {"gross_weight", "group_of_axles", "single_axle", "axle_of_group", "speed", "axle_spacing"}) {
    acc.criteria.push_back(Cost323Criterion(name, errors[name], pi0));
    const std::string& cls = acc.criteria.back().accuracy_class;
    if (std::string(name).find("speed") == 0 || std::string(name).find("axle_spacing") == 0 || cls == "-") continue;
    const auto& names = Cost323Classes();
    const int rank = cls == "E" ? static_cast<int>(names.size())
                                : static_cast<int>(std::find(names.begin(), names.end(), cls) - names.begin());
    worst = std::max(worst, rank);
  }
  acc.weight_class = worst < 0 ? "-" : worst >= static_cast<int>(Cost323Classes().size()) ? "E" : Cost323Classes()[worst];
  for (auto& [name, g] : groups) {
    g.name = name;
    g.gross = Cost323Criterion("gross_weight", group_gross[name], pi0);
    acc.groups.push_back(g);
  }
  return acc;
}

}  // namespace brvean
