#include "gdrag/analysis/drag_law.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace gdrag::analysis {
namespace {

constexpr double kMass = 15.72e-3;

TEST(DragLaw, MicrogravityIsTheExponentialLaw) {
  const DragLaw law{kMass, 0.029, 0.0, 0.0};
  for (double z : {0.0, 0.01, 0.05, 0.2})
    EXPECT_NEAR(drag_speed(law, 1.5, 0.0, z), 1.5 * std::exp(-law.gamma * z / kMass), 1e-14);
  EXPECT_FALSE(stopping_depth(law, 1.5, 0.0));
}

TEST(DragLaw, ClosedFormSolvesTheEquationOfMotion) {
  // (m/2) d(v²)/dz = m g − γ v² − κ z, checked by a central difference of the closed form.
  const DragLaw law{kMass, 0.029, 2.5, 9.81};
  const double h = 1e-6;
  for (double z : {0.001, 0.01, 0.02}) {
    auto u = [&](double x) {
      return drag_speed_squared(x, 0.0, 1.2, law.gamma, law.kappa, kMass, 9.81);
    };
    const double lhs = 0.5 * kMass * (u(z + h) - u(z - h)) / (2 * h);
    const double rhs = kMass * 9.81 - law.gamma * u(z) - law.kappa * z;
    EXPECT_NEAR(lhs, rhs, 1e-7);  // central difference error ~ h² u''' ≪ 1e-7 N
  }
}

TEST(DragLaw, IntegrationFollowsTheClosedFormAndStopsAtItsRoot) {
  const DragLaw law{kMass, 0.029, 2.5, 9.81};
  const DragMotion motion = integrate_drag_motion(law, 1.2, 0.0, 1.0 / 1600, 5.0, 1.0);
  ASSERT_TRUE(motion.stop_depth);
  const std::optional<double> root = stopping_depth(law, 1.2, 0.0);
  ASSERT_TRUE(root);
  EXPECT_NEAR(*motion.stop_depth, *root, 1e-9);  // RK4 with 16 substeps: ~1e-12 m
  for (const MotionSample& s : motion.samples)
    EXPECT_NEAR(s.speed, drag_speed(law, 1.2, 0.0, s.depth), 1e-8);
}

TEST(DragLaw, MicrogravityTimeMatchesTheAnalyticPath) {
  // z(t) = (m/γ) ln(1 + γ v0 t/m) for g = κ = 0.
  const DragLaw law{kMass, 0.029, 0.0, 0.0};
  const DragMotion motion = integrate_drag_motion(law, 2.0, 0.0, 1e-3, 0.3, 10.0);
  EXPECT_FALSE(motion.stop_time);
  for (const MotionSample& s : motion.samples)
    EXPECT_NEAR(s.depth, kMass / law.gamma * std::log1p(law.gamma * 2.0 * s.time / kMass), 1e-12);
}

}  // namespace
}  // namespace gdrag::analysis
