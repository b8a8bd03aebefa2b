// Simulate a truck crossing (brvean::forward only: no Ceres needed).
// The truck crosses the 20 m beam at crawl speed and at 20 m/s; the program
// prints the midspan moment's peak, its static counterpart and the dynamic
// amplification, and checks the static peak against the closed form (two
// point loads on a simple span: at midspan M = sum_i P_i min(x_i, L - x_i) / 2,
// maximised over the truck's position) to 1%. Exit status 0 when it holds.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "example_bridge.h"

int main() {
  return example::Run([] {
    const double g = brvean::kGravity, span = 20.0;
    // Closed form: the static midspan moment's largest value over positions.
    const double loads[2] = {6520 * g, 8860 * g}, offsets[2] = {0.0, 4.6};
    double closed = 0;
    for (double front = 0; front <= span + 4.6; front += 0.001) {
      double m = 0;
      for (int a = 0; a < 2; ++a) {
        const double x = front - offsets[a];
        if (x >= 0 && x <= span) m += loads[a] * std::min(x, span - x) / 2;
      }
      closed = std::max(closed, m);
    }
    for (double speed : {1.0, 20.0}) {
      const brvean::SimulationResult r = brvean::Simulate(example::Crossing(speed));
      const auto& cols = r.output_columns;
      const int mid =
          static_cast<int>(std::find(cols.begin(), cols.end(), "moment:mid") - cols.begin());
      const double dynamic = r.outputs.col(mid).maxCoeff(),
                   stat = r.static_outputs.col(mid).maxCoeff();
      std::printf(
          "%4.0f m/s: midspan moment %.4g N m, static %.4g N m (closed form %.4g), amplification "
          "%.3f, "
          "%zu steps\n",
          speed, dynamic, stat, closed, dynamic / stat, r.time.size());
      if (std::abs(stat / closed - 1) > 0.01) {
        std::fprintf(stderr,
                     "static peak %.6g differs from the closed form %.6g by more than 1%%\n", stat,
                     closed);
        return 1;
      }
    }
    return 0;
  });
}
