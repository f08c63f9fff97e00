#include "gdrag/calibration/gaussian_process.hpp"

#include <array>
#include <cmath>
#include <limits>

#include "gdrag/core/error.hpp"

namespace gdrag::calibration {
namespace {

// The hyperparameter grid, in standardised units of y and of the unit cube. Lengths from a
// seventh of the range (a response that turns within the range) to 2.5 ranges (nearly linear).
constexpr std::array kLengths = {0.15, 0.3, 0.5, 0.8, 1.3, 2.5};
constexpr std::array kSignals = {0.5, 1.0, 2.0};
constexpr std::array kNuggets = {0.01, 0.05, 0.2, 0.5};
// One length per parameter up to this many parameters (6^3 combinations); beyond, one length
// for all.
constexpr Eigen::Index kMostSeparateLengths = 3;

// A weak log-normal prior on each length (median half the range, one e-fold wide), so that a
// handful of runs does not pick a length the data cannot tell.
double log_length_prior(const Eigen::VectorXd& lengths) {
  double sum = 0.0;
  for (Eigen::Index k = 0; k < lengths.size(); ++k) {
    const double z = std::log(lengths[k] / 0.5);
    sum -= 0.5 * z * z;
  }
  return sum;
}

// The grid's length vectors: every combination, or one shared length.
std::vector<Eigen::VectorXd> length_grid(Eigen::Index dims) {
  std::vector<Eigen::VectorXd> grid;
  if (dims > kMostSeparateLengths) {
    for (const double l : kLengths) grid.push_back(Eigen::VectorXd::Constant(dims, l));
    return grid;
  }
  std::size_t combinations = 1;
  for (Eigen::Index k = 0; k < dims; ++k) combinations *= kLengths.size();
  for (std::size_t c = 0; c < combinations; ++c) {
    Eigen::VectorXd lengths(dims);
    std::size_t rest = c;
    for (Eigen::Index k = 0; k < dims; ++k) {
      lengths[k] = kLengths[rest % kLengths.size()];
      rest /= kLengths.size();
    }
    grid.push_back(lengths);
  }
  return grid;
}

}  // namespace

double GaussianProcess::kernel(const Eigen::VectorXd& a, const Eigen::VectorXd& b,
                               const Eigen::VectorXd& lengths) const {
  const double r2 = ((a - b).array() / lengths.array()).square().sum();
  return std::exp(-0.5 * r2);
}

GaussianProcess::GaussianProcess(const Eigen::MatrixXd& x, const Eigen::VectorXd& y,
                                 const Eigen::VectorXd& error)
    : x_(x) {
  const Eigen::Index n = x.rows();
  if (n == 0 || y.size() != n || error.size() != n)
    fail("calibration surrogate: needs one value and one error per observed point");
  const Eigen::Index dims = x.cols();
  trend_ = Eigen::VectorXd::Zero(dims + 1);
  if (n > dims + 1) {
    Eigen::MatrixXd basis(n, dims + 1);
    basis << Eigen::VectorXd::Ones(n), x;
    trend_ = basis.colPivHouseholderQr().solve(y);
  } else {
    trend_[0] = y.mean();
  }
  Eigen::VectorXd residual(n);
  for (Eigen::Index i = 0; i < n; ++i) residual[i] = y[i] - mean_at(x.row(i));
  const double spread = n > 1 ? std::sqrt(residual.squaredNorm() / (n - 1)) : 0.0;
  // With one point, or points on the mean, the scale comes from the errors (or the value).
  scale_ = spread > 0.0 ? spread : std::max({error.maxCoeff(), 1e-3 * std::abs(trend_[0]), 1e-12});
  const Eigen::VectorXd z = residual / scale_;
  const Eigen::VectorXd noise = (error.array() / scale_).square();

  double best = -std::numeric_limits<double>::infinity();
  for (const Eigen::VectorXd& lengths : length_grid(x.cols())) {
    Eigen::MatrixXd correlation(n, n);
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index j = 0; j <= i; ++j)
        correlation(i, j) = correlation(j, i) = kernel(x.row(i), x.row(j), lengths);
    for (const double signal : kSignals)
      for (const double nugget : kNuggets) {
        Eigen::MatrixXd k = signal * signal * correlation;
        k.diagonal().array() += noise.array() + nugget * nugget;
        Eigen::LLT<Eigen::MatrixXd> llt(k);
        if (llt.info() != Eigen::Success) continue;
        const Eigen::VectorXd alpha = llt.solve(z);
        const double log_det = 2.0 * llt.matrixLLT().diagonal().array().log().sum();
        const double score = -0.5 * z.dot(alpha) - 0.5 * log_det + log_length_prior(lengths);
        if (score > best) {
          best = score;
          lengths_ = lengths;
          signal_sd_ = signal;
          nugget_sd_ = nugget;
          alpha_ = alpha;
          factor_ = llt;
        }
      }
  }
  if (!std::isfinite(best)) fail("calibration surrogate: no kernel on the grid fits the runs");
}

Prediction GaussianProcess::predict(const Eigen::VectorXd& point) const {
  const Eigen::Index n = x_.rows();
  Eigen::VectorXd k(n);
  for (Eigen::Index i = 0; i < n; ++i)
    k[i] = signal_sd_ * signal_sd_ * kernel(point, x_.row(i), lengths_);
  const double mean = k.dot(alpha_);
  const double variance = signal_sd_ * signal_sd_ - k.dot(factor_.solve(k));
  return {mean_at(point) + scale_ * mean, scale_ * std::sqrt(std::max(variance, 0.0))};
}

double GaussianProcess::mean_at(const Eigen::VectorXd& point) const {
  return trend_[0] + trend_.tail(trend_.size() - 1).dot(point);
}

}  // namespace gdrag::calibration
