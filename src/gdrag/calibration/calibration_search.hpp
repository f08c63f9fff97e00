#pragma once
// Where to look next. A calibration starts with a space-filling design (the first points of a
// Halton sequence over the unit cube of the parameters), then lets the surrogate lead: one
// Gaussian process per target (gaussian_process.hpp) predicts each measured quantity, and the
// next set is the candidate with the lowest confidence bound on the misfit
//   χ²(x) = Σ_t ((q_t(x) − value_t) / error_t)²,
// E[χ²] − 2 √Var[χ²] under the surrogate: low where the predicted misfit is small (use) or its
// uncertainty large (explore). Everything is deterministic, so the same runs lead to the same
// next set.
#include <optional>
#include <vector>

#include <Eigen/Dense>

#include "gdrag/calibration/gaussian_process.hpp"

namespace gdrag::calibration {

// The d-dimensional Halton point of `index` (index ≥ 1), bases 2, 3, 5, ...
Eigen::VectorXd halton_point(std::size_t index, Eigen::Index dims);

// What a target needs of a surrogate: the target's value and error.
struct TargetValue {
  double value = 0.0, error = 0.0;
};

struct Surrogate {
  std::vector<GaussianProcess> models;  // one per target
  std::vector<TargetValue> targets;
  // E[χ²] and Var[χ²] at a point, from each target's prediction.
  struct Misfit {
    double expected = 0.0, variance = 0.0;
    std::vector<Prediction> predictions;
  };
  Misfit misfit(const Eigen::VectorXd& point) const;
};

// Observations: one row per finished set (unit-cube coordinates), and per target the measured
// values and errors (rows × targets).
Surrogate fit_surrogate(const Eigen::MatrixXd& points, const Eigen::MatrixXd& values,
                        const Eigen::MatrixXd& errors, const std::vector<TargetValue>& targets);

// The candidates the search and the region are judged on: the first `count` Halton points
// after the initial design's.
std::vector<Eigen::VectorXd> candidate_points(Eigen::Index dims, std::size_t count);

// The next set: the candidate with the lowest bound that is not within `spacing` (unit-cube
// distance) of a set already run.
Eigen::VectorXd next_point(const Surrogate& surrogate, const std::vector<Eigen::VectorXd>& done,
                           const std::vector<Eigen::VectorXd>& candidates, double spacing = 0.03);

// The parameter region consistent with the targets: the candidates whose predicted value of
// every target lies within that target's error.
struct Region {
  std::size_t points = 0, candidates = 0;
  Eigen::VectorXd low, high;  // unit-cube bounds of those points (empty when none)
  // The candidate of least E[χ²], and its predictions.
  Eigen::VectorXd best;
  Surrogate::Misfit best_misfit;
};
Region consistent_region(const Surrogate& surrogate,
                         const std::vector<Eigen::VectorXd>& candidates);

}  // namespace gdrag::calibration
