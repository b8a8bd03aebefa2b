// Scores of an identification against a known run. See identification_score.h.
#include "brvean/identification_score.h"

#include <cmath>

#include "brvean/errors.h"
#include "identification.h"

namespace brvean {

double identification::TruthBlockMean(const SimulationResult& truth, int col, double lo, double hi, size_t* from) {
  size_t& j = *from;
  while (j < truth.time.size() && truth.time[j] < lo) ++j;
  double sum = 0;
  int n = 0;
  for (size_t i = j; i < truth.time.size() && truth.time[i] < hi; ++i, ++n) sum += truth.axle_forces(i, col);
  return n > 0 ? sum / n : NAN;
}

std::vector<AxleScore> ScoreIdentification(const SimulationResult& truth, const IdentificationResult& id,
                                           const std::vector<double>& static_loads) {
  BRVEAN_CHECK(id.axle_columns.size() == static_loads.size(), "one static load per identified axle");
  const double dt = id.time.size() > 1 ? id.time[1] - id.time[0] : 0.0;
  std::vector<AxleScore> scores;
  for (size_t a = 0; a < id.axle_columns.size(); ++a) {
    int col = -1;
    for (size_t c = 0; c < truth.axle_columns.size(); ++c)
      if (truth.axle_columns[c] == id.axle_columns[a]) col = static_cast<int>(c);
    BRVEAN_CHECK(col >= 0, "the run has the identified axle " + id.axle_columns[a]);
    std::vector<double> f, g;  // truth, identified
    size_t j = 0;
    for (size_t k = 0; k < id.time.size(); ++k) {
      if (!std::isfinite(id.forces(k, a))) continue;
      // The truth averaged over the block [t - dt/2, t + dt/2).
      const double mean = identification::TruthBlockMean(truth, col, id.time[k] - dt / 2, id.time[k] + dt / 2, &j);
      if (std::isnan(mean)) continue;
      f.push_back(mean);
      g.push_back(id.forces(k, a));
    }
    AxleScore s;
    s.axle = id.axle_columns[a];
    s.samples = static_cast<int>(f.size());
    s.static_error = id.static_weights[a] / static_loads[a] - 1;
    if (f.size() < 2) {
      scores.push_back(s);
      continue;
    }
    double mf = 0, mg = 0;
    for (size_t k = 0; k < f.size(); ++k) {
      mf += f[k] / f.size();
      mg += g[k] / f.size();
    }
    double e2 = 0, f2 = 0, de2 = 0, d2 = 0, dg2 = 0, cross = 0;
    for (size_t k = 0; k < f.size(); ++k) {
      const double d = f[k] - mf, dg = g[k] - mg;
      e2 += (g[k] - f[k]) * (g[k] - f[k]);
      f2 += f[k] * f[k];
      de2 += (dg - d) * (dg - d);
      d2 += d * d;
      dg2 += dg * dg;
      cross += d * dg;
    }
    s.rpe = std::sqrt(e2 / f2);
    s.dynamic_error = std::sqrt(de2 / d2);
    s.dynamic_correlation = cross / std::sqrt(d2 * dg2);
    s.dynamic_rms = std::sqrt(d2 / f.size());
    scores.push_back(s);
  }
  return scores;
}

}  // namespace brvean
