#pragma once
// Small linear least-squares fits shared by the analysis: lines with and without intercept,
// weighted means, and residual diagnostics. Nonlinear fits go through Ceres (drag_fit.hpp).
#include <cstddef>
#include <vector>

#include <Eigen/Core>

namespace gdrag::analysis {

// y ≈ design · coefficients, weighted by `weights` (1/σ²; empty: all 1). The covariance is
// (XᵀWX)⁻¹ scaled by χ²/dof, so that errors follow the observed scatter when the weights only
// fix relative sizes (as numpy.polyfit and gnuplot do).
struct LinearFit {
  Eigen::VectorXd coefficients;
  Eigen::MatrixXd covariance;
  double chi_squared = 0.0;  // weighted sum of squared residuals
  std::size_t points = 0;
  std::size_t dof = 0;  // points − coefficients
  double error(Eigen::Index i) const;
};
// Needs more points than coefficients; callers check and say what is missing.
LinearFit weighted_least_squares(const Eigen::MatrixXd& design, const Eigen::VectorXd& values,
                                 const std::vector<double>& weights = {});

struct Line {
  double slope = 0.0, slope_err = 0.0;
  double intercept = 0.0, intercept_err = 0.0;  // zero for a line through the origin
  std::size_t points = 0;
};
Line fit_line(const std::vector<double>& x, const std::vector<double>& y,
              const std::vector<double>& weights = {});
Line fit_line_through_zero(const std::vector<double>& x, const std::vector<double>& y,
                           const std::vector<double>& weights = {});

struct MeanValue {
  double mean = 0.0;
  double error = 0.0;   // standard error of the (weighted) mean
  double spread = 0.0;  // sample standard deviation of the values
  std::size_t points = 0;
};
// Inverse-variance weighted mean of values with standard errors (errors empty: plain mean).
MeanValue weighted_mean(const std::vector<double>& values, const std::vector<double>& errors = {});

double standard_deviation(const std::vector<double>& values);
// Robust noise level of a series from its successive differences: 1.4826·MAD(Δ)/√2.
double difference_noise(const std::vector<double>& values);
// Sample autocorrelation of a series at `lag` (about its mean).
double autocorrelation(const std::vector<double>& values, std::size_t lag);

}  // namespace gdrag::analysis
