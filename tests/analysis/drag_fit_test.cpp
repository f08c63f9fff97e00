#include "gdrag/analysis/drag_fit.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "gdrag/analysis/drag_law.hpp"

namespace gdrag::analysis {
namespace {

constexpr double kMass = 15.72e-3;

DragFitData exact_data(const DragLaw& law, double v0, double noise, std::uint64_t seed) {
  DragFitData data{{}, {}, 0.0, law.mass, law.gravity};
  const DragMotion motion = integrate_drag_motion(law, v0, 0.0, 1.0 / 1600, 1.0, 0.12);
  std::mt19937_64 random(seed);
  std::normal_distribution<double> normal(0.0, noise);
  for (const MotionSample& s : motion.samples) {
    data.depth.push_back(s.depth);
    data.speed.push_back(s.speed + normal(random));
  }
  return data;
}

TEST(DragFit, RecoversExactMicrogravityParameters) {
  const DragLaw law{kMass, 0.029, 0.0, 0.0};
  const DragFit fit = fit_drag_law(exact_data(law, 1.3, 0.0, 1), {});
  EXPECT_NEAR(fit.gamma, law.gamma, 1e-8);  // noise-free: limited by the solver's tolerance
  EXPECT_NEAR(fit.v0, 1.3, 1e-8);
  EXPECT_EQ(fit.kappa, 0.0);
}

TEST(DragFit, RecoversGravityParametersWithKappa) {
  const DragLaw law{kMass, 0.035, 3.0, 9.81};
  DragFitOptions options;
  options.fit_kappa = true;
  const DragFit fit = fit_drag_law(exact_data(law, 1.5, 0.002, 7), options);
  EXPECT_NEAR(fit.gamma, law.gamma, 4 * fit.gamma_err);  // 4σ: fails 1 in 16000 seeds
  EXPECT_NEAR(fit.kappa, law.kappa, 4 * fit.kappa_err);
  EXPECT_LT(fit.gamma_err, 0.1 * law.gamma);
}

// κ held at its true value: γ comes out exact on noise-free data (the solver's tolerance), and
// κ stays where it was put. Held at half of it, γ takes up the missing drag and so comes out
// larger, which is what a held κ must be able to show.
TEST(DragFit, HoldsAGivenKappa) {
  const DragLaw law{kMass, 0.035, 3.0, 9.81};
  DragFitOptions options;
  options.held_kappa = law.kappa;
  const DragFit held = fit_drag_law(exact_data(law, 1.5, 0.0, 1), options);
  EXPECT_FALSE(held.kappa_fitted);
  EXPECT_EQ(held.kappa, law.kappa);
  EXPECT_NEAR(held.gamma, law.gamma, 1e-8);
  options.held_kappa = 0.5 * law.kappa;
  const DragFit low = fit_drag_law(exact_data(law, 1.5, 0.0, 1), options);
  EXPECT_EQ(low.kappa, 0.5 * law.kappa);
  EXPECT_GT(low.gamma, 1.05 * law.gamma);
}

}  // namespace
}  // namespace gdrag::analysis
