#pragma once
// The local drag coefficient C_gd(z) in depth bins: one fitted number can hide a profile that is
// high at entry, low mid-bed and high near the floor. From the measured drag force when there is
// one (force or acceleration column), else from the slope of v²(z).
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace gdrag::analysis {

struct ProfileInput {
  std::vector<double> depth;       // m, the window's samples
  std::vector<double> speed;       // m/s
  std::vector<double> drag_force;  // N; empty: use d(v²)/dz
  double mass = 0.0, gravity = 0.0;
  double kappa = 0.0;       // the fit's κ, removed before dividing by v²
  double drag_scale = 0.0;  // ρ_b A, so that C_gd = γ / drag_scale
  double global_cgd = 0.0;  // the fit's C_gd, for the curvature check
};

struct ProfileBin {
  double depth_min = 0.0, depth_max = 0.0;
  std::size_t points = 0;
  double cgd = 0.0, cgd_err = 0.0;
};

struct DepthProfile {
  std::string method;  // "force" or "slope of v^2"
  std::vector<ProfileBin> bins;
  double chi_squared_per_dof = 0.0;  // of the bins against the global C_gd
  std::optional<std::string> curvature_warning;
};

// `bins` equal-width depth bins (those with fewer than 5 samples are dropped). In a bin, from the
// force: γ = Σ (F − κz) v² / Σ v⁴ (a line through zero in v²); from the speeds: the slope S of v²
// against z gives γ = (m g − κ z̄ − m S/2) / mean(v²). The warning is raised when the bins
// disagree with the global value beyond their errors (χ²/dof > 4) and by more than 15 %
// (both *assumed* thresholds).
DepthProfile local_drag_profile(const ProfileInput& input, std::size_t bins);

}  // namespace gdrag::analysis
