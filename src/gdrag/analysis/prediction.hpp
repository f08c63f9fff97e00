#pragma once
// The forward model for planning a landing or a penetrator: from the projectile, the bed and the
// gravity to v(z), z(t), the stopping depth and time (or that it never stops) and when it reaches
// a given depth. Defaults follow the paper's laws, or a law gdrag measured (measured_law.hpp):
//   microgravity (g̃ < 0.01): C_gd = 1.2 (experiment, 1.2 ± 0.2), κ = 0;
//   with gravity: C'_gd = k/v0 + C∞, k = 2.1 m/s, C∞ = 1.3 (the average of the paper's 1 g fits);
//   κ has no published value, so with gravity it must be given.
#include <filesystem>
#include <optional>
#include <string>

#include "gdrag/analysis/drag_law.hpp"
#include "gdrag/analysis/measured_law.hpp"

namespace gdrag::analysis {

struct PredictionInput {
  double gravity = 0.0, bulk_density = 0.0, diameter = 0.0, mass = 0.0, v0 = 0.0;  // SI
  std::optional<double> cgd;    // fixes C_gd, else the paper's law
  std::optional<double> k;      // m/s, in C'_gd = k/v0 + C∞ (default 2.1)
  std::optional<double> c_inf;  // default 1.3
  std::optional<double> kappa;  // N/m; required when g̃ ≥ 0.01 (unless `measured`)
  // gdrag's own law at this gravity (interpolate_measured_law) in place of the paper's; the
  // values given above still win over it.
  std::optional<InterpolatedLaw> measured;
  std::optional<double> depth;     // m: report when this depth is reached
  std::optional<double> interval;  // s between output rows (default: m/(γ v0)/200)
  double earth_gravity = 9.81;
  double microgravity_g_tilde = 0.01;
};

struct Prediction {
  double cgd = 0.0, gamma = 0.0, kappa = 0.0;
  std::string cgd_law;  // where C_gd came from, for the summary
  DragMotion motion;    // to the stop, else to the given depth, else to 3 m/γ (v down to 5 %
                        // of v0 at g = 0)
  std::optional<double> terminal_speed;  // √(m g/γ) when it never stops at g > 0
  std::optional<double> time_to_depth;   // when `depth` is reached (none: it stops before)
};

Prediction predict_impact(const PredictionInput& input);

// time, depth, speed, acceleration (downward), one row per sample, and the stop if any.
void write_prediction(const std::filesystem::path& csv, const Prediction& prediction);

}  // namespace gdrag::analysis
