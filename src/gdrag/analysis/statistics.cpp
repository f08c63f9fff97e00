#include "gdrag/analysis/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <Eigen/Dense>

namespace gdrag::analysis {

double LinearFit::error(Eigen::Index i) const {
  return std::sqrt(std::max(covariance(i, i), 0.0));
}

LinearFit weighted_least_squares(const Eigen::MatrixXd& design, const Eigen::VectorXd& values,
                                 const std::vector<double>& weights) {
  const Eigen::Index n = design.rows();
  Eigen::VectorXd w = Eigen::VectorXd::Ones(n);
  if (!weights.empty()) w = Eigen::Map<const Eigen::VectorXd>(weights.data(), n);
  const Eigen::VectorXd root_w = w.cwiseSqrt();
  const Eigen::MatrixXd scaled = root_w.asDiagonal() * design;
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(scaled);
  LinearFit fit;
  fit.coefficients = qr.solve(root_w.cwiseProduct(values));
  fit.points = static_cast<std::size_t>(n);
  fit.dof = static_cast<std::size_t>(n - design.cols());
  const Eigen::VectorXd residuals = values - design * fit.coefficients;
  fit.chi_squared = (w.array() * residuals.array().square()).sum();
  const double scale = fit.dof > 0 ? fit.chi_squared / static_cast<double>(fit.dof) : 0.0;
  fit.covariance = (scaled.transpose() * scaled).inverse() * scale;
  return fit;
}

namespace {

Eigen::VectorXd as_vector(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

}  // namespace

Line fit_line(const std::vector<double>& x, const std::vector<double>& y,
              const std::vector<double>& weights) {
  Eigen::MatrixXd design(static_cast<Eigen::Index>(x.size()), 2);
  design.col(0) = as_vector(x);
  design.col(1).setOnes();
  const LinearFit fit = weighted_least_squares(design, as_vector(y), weights);
  return {fit.coefficients(0), fit.error(0), fit.coefficients(1), fit.error(1), fit.points};
}

Line fit_line_through_zero(const std::vector<double>& x, const std::vector<double>& y,
                           const std::vector<double>& weights) {
  const Eigen::MatrixXd design = as_vector(x);
  const LinearFit fit = weighted_least_squares(design, as_vector(y), weights);
  return {fit.coefficients(0), fit.error(0), 0.0, 0.0, fit.points};
}

MeanValue weighted_mean(const std::vector<double>& values, const std::vector<double>& errors) {
  MeanValue result;
  result.points = values.size();
  if (values.empty()) return result;
  std::vector<double> weights;
  for (double e : errors) weights.push_back(e > 0.0 ? 1.0 / (e * e) : 0.0);
  const bool usable = !weights.empty() &&
                      std::all_of(weights.begin(), weights.end(), [](double w) { return w > 0.0; });
  if (!usable) weights.clear();
  result.spread = standard_deviation(values);
  if (values.size() == 1) {
    result.mean = values[0];
    result.error = errors.empty() ? 0.0 : errors[0];
    return result;
  }
  const LinearFit fit =
      weighted_least_squares(Eigen::MatrixXd::Ones(static_cast<Eigen::Index>(values.size()), 1),
                             as_vector(values), weights);
  result.mean = fit.coefficients(0);
  result.error = fit.error(0);
  return result;
}

double standard_deviation(const std::vector<double>& values) {
  if (values.size() < 2) return 0.0;
  const double mean = std::accumulate(values.begin(), values.end(), 0.0) / values.size();
  double sum = 0.0;
  for (double v : values) sum += (v - mean) * (v - mean);
  return std::sqrt(sum / static_cast<double>(values.size() - 1));
}

double difference_noise(const std::vector<double>& values) {
  if (values.size() < 3) return 0.0;
  std::vector<double> diffs;
  for (std::size_t i = 1; i < values.size(); ++i) diffs.push_back(values[i] - values[i - 1]);
  auto median = [](std::vector<double> v) {
    const auto middle = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
    std::nth_element(v.begin(), middle, v.end());
    return *middle;
  };
  const double center = median(diffs);
  for (double& d : diffs) d = std::abs(d - center);
  return 1.4826 * median(diffs) / std::sqrt(2.0);
}

double autocorrelation(const std::vector<double>& values, std::size_t lag) {
  const std::size_t n = values.size();
  if (lag >= n) return 0.0;
  const double mean = std::accumulate(values.begin(), values.end(), 0.0) / n;
  double numerator = 0.0, denominator = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    denominator += (values[i] - mean) * (values[i] - mean);
    if (i + lag < n) numerator += (values[i] - mean) * (values[i + lag] - mean);
  }
  return denominator > 0.0 ? numerator / denominator : 0.0;
}

}  // namespace gdrag::analysis
