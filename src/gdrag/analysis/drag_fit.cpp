#include "gdrag/analysis/drag_fit.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>

#include <ceres/ceres.h>

#include "gdrag/analysis/drag_law.hpp"
#include "gdrag/analysis/statistics.hpp"
#include "gdrag/core/error.hpp"

namespace gdrag::analysis {
namespace {

struct SpeedResidual {
  double depth, speed, entry_depth, mass, gravity;
  template <class T>
  bool operator()(const T* gamma, const T* kappa, const T* v0, T* residual) const {
    const T u = drag_speed_squared(T(depth), entry_depth, v0[0], gamma[0], kappa[0], mass, gravity);
    using std::sqrt;
    residual[0] = T(speed) - (u > T(0.0) ? sqrt(u) : T(0.0));
    return true;
  }
};

struct Parameters {
  double gamma, kappa, v0;
};

// One Ceres problem over the given speeds; owns the parameter storage it refers to.
class SpeedProblem {
 public:
  SpeedProblem(const DragFitData& data, const std::vector<double>& speeds, Parameters start,
               bool fit_kappa)
      : p_(start) {
    for (std::size_t i = 0; i < speeds.size(); ++i) {
      auto* cost = new ceres::AutoDiffCostFunction<SpeedResidual, 1, 1, 1, 1>(
          new SpeedResidual{data.depth[i], speeds[i], data.entry_depth, data.mass, data.gravity});
      problem_.AddResidualBlock(cost, nullptr, &p_.gamma, &p_.kappa, &p_.v0);
    }
    problem_.SetParameterLowerBound(&p_.gamma, 0, 1e-12);
    problem_.SetParameterLowerBound(&p_.v0, 0, 0.0);
    if (!fit_kappa) problem_.SetParameterBlockConstant(&p_.kappa);
  }

  ceres::Solver::Summary solve() {
    ceres::Solver::Options options;
    options.linear_solver_type = ceres::DENSE_QR;
    options.max_num_iterations = 200;
    options.function_tolerance = 1e-14;
    options.parameter_tolerance = 1e-14;
    options.gradient_tolerance = 1e-16;
    options.logging_type = ceres::SILENT;
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem_, &summary);
    return summary;
  }

  // (JᵀJ)⁻¹ over the free parameters, in the order γ, κ, v0; nullopt when singular.
  std::optional<Eigen::Matrix3d> unscaled_covariance(bool fit_kappa) {
    ceres::Covariance::Options options;
    ceres::Covariance covariance(options);
    std::vector<const double*> blocks = {&p_.gamma, &p_.v0};
    if (fit_kappa) blocks.push_back(&p_.kappa);
    std::vector<std::pair<const double*, const double*>> pairs;
    for (const double* a : blocks)
      for (const double* b : blocks) pairs.emplace_back(a, b);
    if (!covariance.Compute(pairs, &problem_)) return std::nullopt;
    const double* order[3] = {&p_.gamma, &p_.kappa, &p_.v0};
    Eigen::Matrix3d result = Eigen::Matrix3d::Zero();
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        const bool free_i = fit_kappa || i != 1;
        const bool free_j = fit_kappa || j != 1;
        if (free_i && free_j) covariance.GetCovarianceBlock(order[i], order[j], &result(i, j));
      }
    return result;
  }

  const Parameters& parameters() const { return p_; }

 private:
  Parameters p_;
  ceres::Problem problem_;
};

std::vector<double> model_speeds(const DragFitData& data, const Parameters& p) {
  const DragLaw law{data.mass, p.gamma, p.kappa, data.gravity};
  std::vector<double> model;
  for (double z : data.depth) model.push_back(drag_speed(law, p.v0, data.entry_depth, z));
  return model;
}

// Shortest lag at which the residuals' autocorrelation falls below 1/e: the block length that
// keeps a bootstrap resample as correlated as the data.
std::size_t correlation_length(const std::vector<double>& residuals) {
  const std::size_t limit = std::max<std::size_t>(1, residuals.size() / 4);
  for (std::size_t lag = 1; lag < limit; ++lag)
    if (autocorrelation(residuals, lag) < std::exp(-1.0)) return lag;
  return limit;
}

DragFitBootstrap run_bootstrap(const DragFitData& data, const DragFitOptions& options,
                               const DragFit& fit) {
  DragFitBootstrap result;
  result.resamples = options.bootstrap;
  result.block_length = correlation_length(fit.residuals);
  const std::size_t n = fit.residuals.size();
  std::mt19937_64 random(options.seed);
  std::uniform_int_distribution<std::size_t> pick(0, n - result.block_length);
  std::vector<double> gammas, kappas, v0s;
  const Parameters best{fit.gamma, fit.kappa, fit.v0};
  for (std::size_t b = 0; b < options.bootstrap; ++b) {
    std::vector<double> speeds = fit.model;
    for (std::size_t i = 0; i < n;) {
      const std::size_t start = pick(random);
      for (std::size_t k = 0; k < result.block_length && i < n; ++k, ++i)
        speeds[i] += fit.residuals[start + k];
    }
    SpeedProblem problem(data, speeds, best, options.fit_kappa);
    if (!problem.solve().IsSolutionUsable()) continue;
    gammas.push_back(problem.parameters().gamma);
    kappas.push_back(problem.parameters().kappa);
    v0s.push_back(problem.parameters().v0);
  }
  result.gamma_err = standard_deviation(gammas);
  result.kappa_err = standard_deviation(kappas);
  result.v0_err = standard_deviation(v0s);
  return result;
}

// A start from the integrated law, which is linear in its parameters:
//   (m/2) v² − m g (z − z0) = (m/2) v0² − γ ∫ v² dz − κ (z² − z0²)/2.
// The integral is a trapezoid sum over the samples; noise makes this biased but close enough for
// the solver to start in the right valley.
Parameters linearised_start(const DragFitData& data, const DragFitOptions& options) {
  const std::size_t n = data.depth.size();
  Eigen::MatrixXd design(static_cast<Eigen::Index>(n), options.fit_kappa ? 3 : 2);
  Eigen::VectorXd values(static_cast<Eigen::Index>(n));
  double integral = 0.0;
  double previous_z = data.entry_depth, previous_u = data.speed.front() * data.speed.front();
  for (std::size_t i = 0; i < n; ++i) {
    const double z = data.depth[i], u = data.speed[i] * data.speed[i];
    integral += 0.5 * (u + previous_u) * (z - previous_z);
    previous_z = z;
    previous_u = u;
    const auto row = static_cast<Eigen::Index>(i);
    const double depth_term = 0.5 * (z * z - data.entry_depth * data.entry_depth);
    values(row) = 0.5 * data.mass * u - data.mass * data.gravity * (z - data.entry_depth);
    if (!options.fit_kappa) values(row) += options.held_kappa * depth_term;
    design(row, 0) = 1.0;
    design(row, 1) = -integral;
    if (options.fit_kappa) design(row, 2) = -depth_term;
  }
  const LinearFit fit = weighted_least_squares(design, values);
  Parameters start{fit.coefficients(1),
                   options.fit_kappa ? fit.coefficients(2) : options.held_kappa,
                   std::sqrt(std::max(2.0 * fit.coefficients(0) / data.mass, 1e-12))};
  if (!(start.gamma > 0.0))
    start.gamma = options.initial_gamma > 0.0 ? options.initial_gamma : data.mass;
  return start;
}

}  // namespace

DragFit fit_drag_law(const DragFitData& data, const DragFitOptions& options) {
  const std::size_t n = data.depth.size();
  const std::size_t parameters = options.fit_kappa ? 3 : 2;
  if (n <= parameters + 1 || data.speed.size() != n)
    fail("drag-law fit: {} points are too few for {} parameters", n, parameters);
  const Parameters start = linearised_start(data, options);
  SpeedProblem problem(data, data.speed, start, options.fit_kappa);
  const ceres::Solver::Summary summary = problem.solve();
  if (!summary.IsSolutionUsable())
    fail("drag-law fit did not converge on {} points (depth {:.4g} to {:.4g} m): {}", n,
         data.depth.front(), data.depth.back(), summary.message);

  DragFit fit;
  const Parameters& p = problem.parameters();
  fit.gamma = p.gamma;
  fit.kappa = p.kappa;
  fit.v0 = p.v0;
  fit.kappa_fitted = options.fit_kappa;
  fit.points = n;
  fit.dof = n - parameters;
  fit.iterations = summary.iterations.size();
  fit.model = model_speeds(data, p);
  double rss = 0.0, mean = 0.0, tss = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    fit.residuals.push_back(data.speed[i] - fit.model[i]);
    rss += fit.residuals.back() * fit.residuals.back();
    mean += data.speed[i] / static_cast<double>(n);
  }
  for (double v : data.speed) tss += (v - mean) * (v - mean);
  const double s2 = rss / static_cast<double>(fit.dof);
  fit.residual_rms = std::sqrt(s2);
  fit.r_squared = tss > 0.0 ? 1.0 - rss / tss : 1.0;
  fit.residual_autocorrelation = autocorrelation(fit.residuals, 1);

  const std::optional<Eigen::Matrix3d> unscaled = problem.unscaled_covariance(options.fit_kappa);
  if (!unscaled)
    fail(
        "drag-law fit on {} points (depth {:.4g} to {:.4g} m): the parameters are not determined "
        "by the data (singular covariance); widen the window or hold κ",
        n, data.depth.front(), data.depth.back());
  fit.covariance = *unscaled * s2;
  fit.gamma_err = std::sqrt(fit.covariance(0, 0));
  fit.kappa_err = std::sqrt(fit.covariance(1, 1));
  fit.v0_err = std::sqrt(fit.covariance(2, 2));
  if (options.bootstrap > 0) fit.bootstrap = run_bootstrap(data, options, fit);
  return fit;
}

}  // namespace gdrag::analysis
