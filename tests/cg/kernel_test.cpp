#include "gdrag/cg/kernel.hpp"

#include <gtest/gtest.h>

#include "gdrag/cg/quadrature.hpp"
#include "gdrag/core/error.hpp"

using namespace gdrag;

TEST(Kernel, CutKeepsTheStatedFractionAndIntegratesToOne) {
  // 97.07 % of a 3D Gaussian lies within 3 standard deviations (reference.md section 5).
  EXPECT_NEAR(cg::GaussianKernel::kept_fraction(), 0.9707, 5e-5);
  const cg::GaussianKernel kernel(1.0);
  // Radial integral 4π ∫ r² φ(r) dr by a fine midpoint rule: error ~ (dr)² ≈ 1e-8.
  double integral = 0.0;
  const double dr = 1e-4;
  for (double r = 0.5 * dr; r < 4.0; r += dr)
    integral += 4.0 * std::numbers::pi * r * r * kernel.value(r * r) * dr;
  EXPECT_NEAR(integral, 1.0, 1e-6);
  EXPECT_EQ(kernel.value(9.0 + 1e-12), 0.0);
}

TEST(Kernel, LineAverageMatchesQuadratureAlongTheSegment) {
  const cg::GaussianKernel kernel(0.8);
  const Vec3 a(0.1, -0.3, 0.2), b(2.0, 0.5, -0.4);
  for (const Vec3& x :
       {Vec3(0.5, 0.0, 0.0), Vec3(1.2, 1.1, -0.2), Vec3(-1.5, 0.2, 0.3), Vec3(2.5, 2.0, 0.4)}) {
    // Midpoint rule with 10⁵ steps: the cut makes the integrand jump by e^{-4.5} φ(0), which
    // costs at most that jump times one step, ~1e-7 φ(0); the smooth part is exact to ~1e-10.
    double average = 0.0;
    const int steps = 100000;
    for (int k = 0; k < steps; ++k)
      average += kernel.value((x - a - (k + 0.5) / steps * (b - a)).squaredNorm()) / steps;
    EXPECT_NEAR(kernel.line_average(x, a, b), average, 2e-7 * kernel.value(0.0)) << x.transpose();
  }
  EXPECT_DOUBLE_EQ(kernel.line_average(Vec3(0.3, 0, 0), a, a),
                   kernel.value((Vec3(0.3, 0, 0) - a).squaredNorm()));
}

TEST(Kernel, GaussLegendreIsExactForPolynomials) {
  const cg::QuadratureRule rule = cg::gauss_legendre(16);
  double x30 = 0.0, weights = 0.0;
  for (std::size_t q = 0; q < 16; ++q) {
    x30 += rule.weights[q] * std::pow(rule.nodes[q], 30);
    weights += rule.weights[q];
  }
  EXPECT_NEAR(weights, 2.0, 1e-14);
  EXPECT_NEAR(x30, 2.0 / 31.0, 1e-14);  // degree 30 ≤ 2·16 − 1
}

TEST(Kernel, NonPositiveWidthIsAUserError) {
  EXPECT_THROW(cg::GaussianKernel(0.0), UserError);
  EXPECT_THROW(cg::GaussianKernel(-1e-3), UserError);
}
