#pragma once
// The cross-run laws of the paper, fitted over many analysed trajectories:
//   C_gd against v0 per (g̃, ρ_b) (mean in microgravity, C'_gd = k/v0 + C∞ with gravity),
//   the effective-stress slope over all g̃ = 0 runs (Fig. 4),
//   F_p/ρ_b = w (v0/v_b)^β per g̃ (Fig. 5),
//   and, beyond the paper, the depth term κ across gravities: κ = s g̃ per bed, and the
//   dimensionless κ/(ρ_b g A) per group.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "gdrag/analysis/statistics.hpp"
#include "gdrag/analysis/trajectory_analysis.hpp"

namespace gdrag::analysis {

// One analysed run with its labels (from run.json); `analysis` is empty when it failed.
struct RunRecord {
  std::string name;  // the folder's name unless run.json has "label"
  std::string material, bed;
  double g_tilde = 0.0;  // gravity in units of Earth's
  std::optional<TrajectoryAnalysis> analysis;
  std::optional<double> launch_speed;  // the sidecar's v0 (m/s), where it has one
  std::string error;                   // why it failed
  // What the impact cost, when the folder holds the summary.json of a `gdrag run`: its impact
  // stage's wall time (s) and rate (particle-steps/s), and the threads it ran on.
  struct Cost {
    double wall_time = 0.0, particle_steps_per_second = 0.0;
    std::uint64_t steps = 0;
    int threads = 0;
  };
  std::optional<Cost> cost;
};

struct ScalingOptions {
  double microgravity_g_tilde = 0.01;  // g̃ below this counts as microgravity (*assumed*)
  double peak_reference_speed = 1.0;   // v_b, m/s (the paper leaves it open; *assumed*)
};

struct DragGroup {
  double g_tilde = 0.0, bulk_density = 0.0;
  std::vector<std::size_t> runs;      // indices into the run list
  MeanValue cgd;                      // weighted by the fits' errors
  std::optional<Line> inverse_speed;  // C'_gd = slope/v0 + intercept: slope = k, intercept = C∞
  // With gravity: the mean fitted κ (N/m) and κ/(ρ_b g A), a hydrostatic-like resistance in
  // units of the bed's weight per depth over the projectile's cross-section.
  std::optional<MeanValue> kappa, kappa_scaled;
};

// κ against g̃ for one bed (material label), over its runs with gravity: a line through zero,
// κ = slope g̃, when it has runs at two gravities or more.
struct KappaLaw {
  std::string material;
  Line line;
  std::vector<double> g_tilde, kappa, kappa_err;  // the runs'
};

struct PeakLaw {
  double g_tilde = 0.0;
  double beta = 0.0, beta_err = 0.0;
  double w = 0.0, w_err = 0.0;  // F_p/ρ_b at v0 = v_b, N m³/kg
  std::size_t points = 0;
};

struct ScalingLaws {
  std::vector<DragGroup> groups;      // sorted by g̃, then ρ_b
  std::optional<MeanValue> k, c_inf;  // averages of the groups' inverse-speed fits (g̃ > 0)
  std::optional<Line> stress_through_zero, stress_free;  // all microgravity runs pooled
  std::size_t stress_points = 0;
  std::vector<PeakLaw> peaks;  // one per g̃
  double peak_reference_speed = 1.0;
  std::vector<KappaLaw> kappa_laws;  // one per bed with two gravities or more
};

// Groups need no minimum; a line needs 3 runs (2 for the mean), else it is left empty.
ScalingLaws fit_scaling_laws(const std::vector<RunRecord>& runs, const ScalingOptions& options);

bool is_microgravity(double g_tilde, const ScalingOptions& options);

}  // namespace gdrag::analysis
