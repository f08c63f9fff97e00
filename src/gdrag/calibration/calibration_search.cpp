#include "gdrag/calibration/calibration_search.hpp"

#include <array>
#include <cmath>
#include <limits>

#include "gdrag/core/error.hpp"

namespace gdrag::calibration {
namespace {

constexpr std::array<int, 12> kPrimes = {2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37};

double radical_inverse(std::size_t index, int base) {
  double result = 0.0, digit = 1.0 / base;
  for (std::size_t i = index; i > 0; i /= base, digit /= base)
    result += static_cast<double>(i % base) * digit;
  return result;
}

// Where the candidates start in the sequence: past any initial design a calibration uses.
constexpr std::size_t kCandidateOffset = 1000;

}  // namespace

Eigen::VectorXd halton_point(std::size_t index, Eigen::Index dims) {
  if (dims > static_cast<Eigen::Index>(kPrimes.size()))
    fail("calibration: at most {} parameters, found {}", kPrimes.size(), dims);
  Eigen::VectorXd point(dims);
  for (Eigen::Index k = 0; k < dims; ++k) point[k] = radical_inverse(index, kPrimes[k]);
  return point;
}

Surrogate::Misfit Surrogate::misfit(const Eigen::VectorXd& point) const {
  Misfit m;
  for (std::size_t t = 0; t < models.size(); ++t) {
    const Prediction p = models[t].predict(point);
    m.predictions.push_back(p);
    // (q − v)/e with q ~ N(μ, σ²): a noncentral χ² of one degree, mean d² + s², variance
    // 2s⁴ + 4 s² d², where d = (μ − v)/e and s = σ/e.
    const double d = (p.mean - targets[t].value) / targets[t].error;
    const double s2 = std::pow(p.sigma / targets[t].error, 2);
    m.expected += d * d + s2;
    m.variance += 2.0 * s2 * s2 + 4.0 * s2 * d * d;
  }
  return m;
}

Surrogate fit_surrogate(const Eigen::MatrixXd& points, const Eigen::MatrixXd& values,
                        const Eigen::MatrixXd& errors, const std::vector<TargetValue>& targets) {
  Surrogate s;
  s.targets = targets;
  for (Eigen::Index t = 0; t < values.cols(); ++t)
    s.models.emplace_back(points, values.col(t), errors.col(t));
  return s;
}

std::vector<Eigen::VectorXd> candidate_points(Eigen::Index dims, std::size_t count) {
  std::vector<Eigen::VectorXd> out;
  out.reserve(count);
  for (std::size_t i = 0; i < count; ++i) out.push_back(halton_point(kCandidateOffset + i, dims));
  return out;
}

Eigen::VectorXd next_point(const Surrogate& surrogate, const std::vector<Eigen::VectorXd>& done,
                           const std::vector<Eigen::VectorXd>& candidates, double spacing) {
  double best = std::numeric_limits<double>::infinity();
  const Eigen::VectorXd* choice = nullptr;
  for (const Eigen::VectorXd& c : candidates) {
    bool near = false;
    for (const Eigen::VectorXd& d : done) near = near || (c - d).norm() < spacing;
    if (near) continue;
    const Surrogate::Misfit m = surrogate.misfit(c);
    const double bound = m.expected - 2.0 * std::sqrt(m.variance);
    if (bound < best) {
      best = bound;
      choice = &c;
    }
  }
  if (choice == nullptr) fail("calibration: every candidate is next to a set already run");
  return *choice;
}

Region consistent_region(const Surrogate& surrogate,
                         const std::vector<Eigen::VectorXd>& candidates) {
  Region r;
  r.candidates = candidates.size();
  double least = std::numeric_limits<double>::infinity();
  for (const Eigen::VectorXd& c : candidates) {
    const Surrogate::Misfit m = surrogate.misfit(c);
    if (m.expected < least) {
      least = m.expected;
      r.best = c;
      r.best_misfit = m;
    }
    bool inside = true;
    for (std::size_t t = 0; t < m.predictions.size(); ++t)
      inside = inside && std::abs(m.predictions[t].mean - surrogate.targets[t].value) <=
                             surrogate.targets[t].error;
    if (!inside) continue;
    if (r.points == 0) {
      r.low = r.high = c;
    } else {
      r.low = r.low.cwiseMin(c);
      r.high = r.high.cwiseMax(c);
    }
    ++r.points;
  }
  return r;
}

}  // namespace gdrag::calibration
