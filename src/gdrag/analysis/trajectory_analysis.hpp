#pragma once
// Everything the analysis says about one trajectory, whatever made it (simulation, IMU, camera):
// onset and window, the drag-law fit with errors, C_gd, its depth profile, the effective stress
// line and the initial force peak. `gdrag fit` prints it; `gdrag summarize` collects many.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "gdrag/analysis/depth_profile.hpp"
#include "gdrag/analysis/drag_fit.hpp"
#include "gdrag/analysis/drag_law.hpp"
#include "gdrag/analysis/effective_stress.hpp"
#include "gdrag/analysis/impact_window.hpp"
#include "gdrag/io/json_file.hpp"
#include "gdrag/io/trajectory.hpp"

namespace gdrag::analysis {

// Values given on the command line; each wins over the sidecar's.
struct MetaOverrides {
  std::optional<double> mass, diameter, bulk_density, gravity;
};

struct AnalysisOptions {
  MetaOverrides overrides;
  OnsetOptions onset;
  WindowOptions window;
  bool free_kappa = false;      // at g = 0 κ is held at 0 unless this is set; at g > 0 it is free
  std::optional<double> kappa;  // N/m: κ held at this value at any gravity instead
  double microgravity = 0.01 * 9.81;  // m/s²: below it the g = 0 law applies (*assumed*)
  std::size_t bootstrap = 0;
  std::uint64_t seed = 1;
  std::size_t profile_bins = 6;
  double stress_delay = 0.020;    // s after onset (the paper's 20 ms)
  double peak_window = 0.020;     // s after onset searched for the initial peak (*assumed*)
  double peak_smoothing = 0.002;  // s, moving average before taking the peak (*assumed*)
};

struct TrajectoryAnalysis {
  std::string source;
  double mass = 0.0, diameter = 0.0, bulk_density = 0.0, gravity = 0.0;
  double area = 0.0;  // πd²/4
  VerticalMotion motion;
  Onset onset;
  AnalysisWindow window;
  double entry_depth = 0.0;
  DragFit fit;
  bool kappa_held = false;          // κ given (AnalysisOptions::kappa), not fitted
  double cgd = 0.0, cgd_err = 0.0;  // γ/(ρ_b A); ρ_b and d taken as exact
  DepthProfile profile;
  StressLine stress;
  ForcePeak peak;
  std::vector<std::string> warnings;

  DragLaw law() const { return {mass, fit.gamma, fit.kappa, gravity}; }
};

TrajectoryAnalysis analyze_trajectory(const io::Trajectory& trajectory,
                                      const AnalysisOptions& options, const std::string& source);
// Reads TRAJ.csv (+ TRAJ.json) and analyses it.
TrajectoryAnalysis analyze_trajectory_file(const std::filesystem::path& csv,
                                           const AnalysisOptions& options);

// FIT.json: gamma, gamma_err, kappa, kappa_err, cgd, cgd_err, v0, v0_err, onset_time, then the
// inputs, window, goodness of fit, bootstrap, profile, stress line, force peak and warnings.
io::Json analysis_to_json(const TrajectoryAnalysis& analysis);
// depth, speed, model, residual of every fitted point.
void write_residuals(const std::filesystem::path& csv, const TrajectoryAnalysis& analysis);

}  // namespace gdrag::analysis
