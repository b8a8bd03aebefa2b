// The record's slow drift, fitted where the bridge is unloaded. See
// force_identification.h (RemoveBaseline).
#include <algorithm>
#include <cmath>

#include "brvean/errors.h"
#include "brvean/force_identification.h"
#include "identification.h"

namespace brvean {
namespace {

// Samples to leave out either side of the loaded interval: the first and
// last axle's entry and exit are known to a sample or two (the stated
// entry time and speed), and the deck's free vibration starts there.
constexpr int kMargin = 2;
// Fewest unloaded samples on a side to fit it from.
constexpr int kMinimumSide = 8;

// Least squares of v on [1, t] (or [1] when `line` is false) over the
// samples `at`, then once more without those beyond 3 robust std devs of
// the first fit's residual (a spike, a passing pedestrian): offset, slope.
void FitBaseline(const std::vector<double>& time, const Vector& v, const std::vector<int>& at, bool line,
                 double* offset, double* slope) {
  std::vector<int> use = at;
  for (int pass = 0; pass < 2; ++pass) {
    double n = 0, st = 0, sv = 0, stt = 0, stv = 0;
    for (int k : use) {
      n += 1, st += time[k], sv += v(k), stt += time[k] * time[k], stv += time[k] * v(k);
    }
    const double det = n * stt - st * st;
    *slope = line && det > 0 ? (n * stv - st * sv) / det : 0.0;
    *offset = (sv - *slope * st) / n;
    if (pass == 1) break;
    std::vector<double> res;
    for (int k : use) res.push_back(std::abs(v(k) - *offset - *slope * time[k]));
    std::vector<double> sorted = res;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double cut = 3 * 1.4826 * sorted[sorted.size() / 2];
    std::vector<int> kept;
    for (size_t i = 0; i < use.size(); ++i)
      if (res[i] <= cut) kept.push_back(use[i]);
    if (kept.size() < static_cast<size_t>(kMinimumSide)) break;
    use = kept;
  }
}

}  // namespace

BaselineReport RemoveBaseline(const Config& config, Baseline kind, MeasuredRecord* record) {
  BaselineReport rep;
  if (kind == Baseline::kNone) return rep;
  int unknowns = 0;
  const std::vector<identification::AxleWindow> axles = identification::AxleWindows(config, record->time, &unknowns);
  const int n = static_cast<int>(record->time.size());
  int first = n, last = -1;
  for (const auto& a : axles) {
    first = std::min(first, a.first);
    last = std::max(last, a.last);
  }
  std::vector<int> before, after;
  for (int k = 0; k < n; ++k) {
    if (k < first - kMargin) before.push_back(k);
    if (k > last + kMargin) after.push_back(k);
  }
  const bool both = static_cast<int>(before.size()) >= kMinimumSide && static_cast<int>(after.size()) >= kMinimumSide;
  const bool one = static_cast<int>(before.size()) >= kMinimumSide || static_cast<int>(after.size()) >= kMinimumSide;
  if (kind == Baseline::kLinear && !both)
    throw InputError(record->file + ": baseline: linear needs at least " + std::to_string(kMinimumSide) +
                     " samples with no axle on the bridge before and after the crossing (the record has " +
                     std::to_string(before.size()) + " before, " + std::to_string(after.size()) +
                     " after); use baseline: auto or a longer record");
  if (!one) return rep;
  std::vector<int> at = before;
  if (static_cast<int>(at.size()) < kMinimumSide) at.clear();
  if (static_cast<int>(after.size()) >= kMinimumSide) at.insert(at.end(), after.begin(), after.end());
  rep.method = both ? "linear" : "offset";
  rep.unloaded_samples = static_cast<int>(at.size());
  for (Eigen::Index c = 0; c < record->values.cols(); ++c) {
    double offset = 0, slope = 0;
    const Vector v = record->values.col(c);
    FitBaseline(record->time, v, at, both, &offset, &slope);
    for (int k = 0; k < n; ++k) record->values(k, c) -= offset + slope * record->time[k];
    rep.offset.push_back(offset);
    rep.slope.push_back(slope);
  }
  return rep;
}

}  // namespace brvean
