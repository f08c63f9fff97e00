#pragma once
// The paper's Fig. 4 and Fig. 5 quantities for one trajectory: the effective stress F_d/A against
// the energy density ρ_b v² after a delay (the initial peak left out), and that initial peak.
#include <cmath>
#include <cstddef>
#include <optional>
#include <vector>

#include "gdrag/analysis/statistics.hpp"

namespace gdrag::analysis {

struct StressSeries {
  std::vector<double> time;        // s since onset
  std::vector<double> speed;       // m/s
  std::vector<double> drag_force;  // N
};

struct StressLine {
  double delay = 0.0;                  // s after onset
  std::vector<double> energy_density;  // ρ_b v², Pa
  std::vector<double> stress;          // F_d/A, Pa
  std::optional<Line> through_zero;    // none with fewer than 3 points after the delay
  std::optional<Line> free;
};

struct ForcePeak {
  double force = 0.0;             // N
  double time_after_onset = 0.0;  // s
};

// Points with time ≥ delay; line fits through zero and with an intercept.
StressLine effective_stress(const StressSeries& series, double delay, double area,
                            double bulk_density);

// The largest drag force within `window` after onset, on the force smoothed by a centred moving
// average of `smoothing` seconds (so that one noisy sample is not the peak).
ForcePeak initial_force_peak(const StressSeries& series, double window, double smoothing);

}  // namespace gdrag::analysis
