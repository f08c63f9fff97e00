#include "gdrag/analysis/effective_stress.hpp"

#include <algorithm>

namespace gdrag::analysis {

StressLine effective_stress(const StressSeries& series, double delay, double area,
                            double bulk_density) {
  StressLine line;
  line.delay = delay;
  for (std::size_t i = 0; i < series.time.size(); ++i) {
    if (series.time[i] < delay) continue;
    line.energy_density.push_back(bulk_density * series.speed[i] * series.speed[i]);
    line.stress.push_back(series.drag_force[i] / area);
  }
  if (line.stress.size() >= 3) {
    line.through_zero = fit_line_through_zero(line.energy_density, line.stress);
    line.free = fit_line(line.energy_density, line.stress);
  }
  return line;
}

ForcePeak initial_force_peak(const StressSeries& series, double window, double smoothing) {
  ForcePeak peak;
  const std::size_t n = series.time.size();
  bool found = false;
  for (std::size_t i = 0; i < n && series.time[i] <= window; ++i) {
    std::size_t lo = i, hi = i;
    while (lo > 0 && series.time[i] - series.time[lo - 1] <= 0.5 * smoothing) --lo;
    while (hi + 1 < n && series.time[hi + 1] - series.time[i] <= 0.5 * smoothing) ++hi;
    double sum = 0.0;
    for (std::size_t j = lo; j <= hi; ++j) sum += series.drag_force[j];
    const std::size_t count = hi - lo + 1;
    const double force = sum / static_cast<double>(count);
    if (!found || force > peak.force) {
      peak = {force, series.time[i]};
      found = true;
    }
  }
  return peak;
}

}  // namespace gdrag::analysis
