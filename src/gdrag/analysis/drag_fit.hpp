#pragma once
// Nonlinear least-squares fit of the drag law to a measured v(z): the exact solution for v²(z)
// (drag_law.hpp) against the measured downward speeds, solved with Ceres (Levenberg–Marquardt).
// Parameters γ, v0 (the speed at the entry depth) and, on request, κ. Standard errors come from
// the covariance (JᵀJ)⁻¹ s² with s² = RSS/(n − p); a residual bootstrap gives a second opinion.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

namespace gdrag::analysis {

struct DragFitData {
  std::vector<double> depth;  // m, leading point
  std::vector<double> speed;  // m/s, downward
  double entry_depth = 0.0;   // where v = v0 (the onset)
  double mass = 0.0;          // kg
  double gravity = 0.0;       // m/s²
};

struct DragFitOptions {
  bool fit_kappa = false;
  double held_kappa = 0.0;     // N/m: κ when it is not fitted
  double initial_gamma = 0.0;  // > 0: a fallback start when the linearised one fails
  std::size_t bootstrap = 0;   // resamples; 0: none
  std::uint64_t seed = 1;
};

struct DragFitBootstrap {
  std::size_t resamples = 0;
  std::size_t block_length = 1;  // moving blocks keep the residuals' correlation
  double gamma_err = 0.0, kappa_err = 0.0, v0_err = 0.0;
};

struct DragFit {
  double gamma = 0.0, gamma_err = 0.0;
  double kappa = 0.0, kappa_err = 0.0;  // kappa_err 0 when κ was held
  double v0 = 0.0, v0_err = 0.0;
  bool kappa_fitted = false;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // order γ, κ, v0
  std::vector<double> model;                             // fitted speed at each point
  std::vector<double> residuals;                         // measured − fitted
  std::size_t points = 0, dof = 0;
  double residual_rms = 0.0;              // √(RSS/dof): the noise the errors assume
  double r_squared = 0.0;                 // 1 − RSS/TSS of the speeds
  double residual_autocorrelation = 0.0;  // lag 1; ≫ 0 means correlated noise or a wrong model
  std::size_t iterations = 0;
  std::optional<DragFitBootstrap> bootstrap;
};

// UserError when the solver finds no usable solution (the message names the data's range).
DragFit fit_drag_law(const DragFitData& data, const DragFitOptions& options);

}  // namespace gdrag::analysis
