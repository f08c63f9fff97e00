// The surrogate and the search on functions whose answer is known.
#include "gdrag/calibration/calibration_search.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace gdrag::calibration {
namespace {

TEST(Halton, GivesTheRadicalInversesOfTheIndex) {
  const Eigen::VectorXd p = halton_point(5, 2);  // 5 = 101 in base 2, 12 in base 3
  EXPECT_DOUBLE_EQ(p[0], 1.0 / 2 + 0.0 / 4 + 1.0 / 8);
  EXPECT_DOUBLE_EQ(p[1], 2.0 / 3 + 1.0 / 9);
}

// A smooth response sampled at 12 points: between them the surrogate is close, and its σ
// covers the error it makes (a 3σ band: the posterior is Gaussian).
TEST(GaussianProcess, InterpolatesASmoothResponseAndKnowsItsUncertainty) {
  const auto f = [](const Eigen::VectorXd& x) {
    return 1.0 + 0.6 * x[0] + 0.3 * std::sin(3 * x[1]);
  };
  const Eigen::Index n = 12;
  Eigen::MatrixXd x(n, 2);
  Eigen::VectorXd y(n), error = Eigen::VectorXd::Constant(n, 1e-3);
  for (Eigen::Index i = 0; i < n; ++i) {
    x.row(i) = halton_point(static_cast<std::size_t>(i + 1), 2);
    y[i] = f(x.row(i));
  }
  const GaussianProcess gp(x, y, error);
  double worst = 0.0;
  for (std::size_t i = 100; i < 150; ++i) {
    const Eigen::VectorXd p = halton_point(i, 2);
    if (p.minCoeff() < 0.1 || p.maxCoeff() > 0.9) continue;  // inside the sampled hull
    const Prediction q = gp.predict(p);
    worst = std::max(worst, std::abs(q.mean - f(p)));
    EXPECT_LE(std::abs(q.mean - f(p)), 3.0 * q.sigma + 2e-3) << p.transpose();
  }
  // 0.6 and 0.3 are the response's amplitudes: 2 % of them is a close fit from 12 points.
  EXPECT_LT(worst, 0.02);
  // Far from the data the surrogate says it does not know.
  EXPECT_GT(gp.predict(Eigen::Vector2d(0.999, 0.999)).sigma,
            gp.predict(x.row(0).transpose()).sigma);
}

// The bound leads to where the target lies: C = 1 + x, target 1.3 ± 0.01, after three points.
TEST(Search, TheNextPointGoesWhereTheTargetIsPredicted) {
  Eigen::MatrixXd x(3, 1);
  x << 0.1, 0.5, 0.9;
  Eigen::MatrixXd y = (1.0 + x.array()).matrix();
  Eigen::MatrixXd e = Eigen::MatrixXd::Constant(3, 1, 0.005);
  const Surrogate s = fit_surrogate(x, y, e, {{1.3, 0.01}});
  std::vector<Eigen::VectorXd> done = {x.row(0), x.row(1), x.row(2)};
  const Eigen::VectorXd next = next_point(s, done, candidate_points(1, 512));
  EXPECT_NEAR(next[0], 0.3, 0.05);
  const Region r = consistent_region(s, candidate_points(1, 4096));
  ASSERT_GT(r.points, 0U);
  // Within the error: x in [0.29, 0.31], widened by the candidates' spacing (1/4096).
  EXPECT_NEAR(r.low[0], 0.29, 0.005);
  EXPECT_NEAR(r.high[0], 0.31, 0.005);
}

}  // namespace
}  // namespace gdrag::calibration
