#include "gdrag/cg/cavity.hpp"

#include <gtest/gtest.h>

#include "cg/synthetic_beds.hpp"
#include "gdrag/core/error.hpp"

using namespace gdrag;

namespace {

using test::kCell;
using test::kProjectileRadius;

cg::CavityOptions options_for_bed() {
  cg::CavityOptions options;
  options.threshold = 0.5 * 0.375;  // half the bed's packing fraction
  return options;
}

constexpr double kDegree = std::numbers::pi / 180.0;

}  // namespace

// The requirement: a cut-out cone of known angle comes back within 1°.
TEST(Cavity, CutOutConeReturnsItsAngle) {
  for (const double alpha_deg : {21.0, 35.0}) {
    const cg::Cavity cavity =
        cg::measure_cavity(test::cone_bed(alpha_deg * kDegree, 0.06), options_for_bed());
    ASSERT_TRUE(cavity.cone.valid) << cavity.cone.problem;
    EXPECT_NEAR(cavity.cone.opening_angle / kDegree, alpha_deg, 1.0);
    EXPECT_GT(cavity.cone.levels, 15u);
    // The lattice's layers (3.8 mm apart) make the radius ripple with z; the error, which treats
    // residuals as noise, is then pessimistic (≈ 2.4° for a true deviation of < 0.3°).
    EXPECT_GT(cavity.cone.opening_angle_error, 0.0);
    EXPECT_LT(cavity.cone.opening_angle_error / kDegree, 3.0);
    // The cut's apex: R = R_p at z_p, so the cone meets the axis R_p / tan(α/2) below it.
    const double apex = -0.06 - kProjectileRadius / std::tan(0.5 * alpha_deg * kDegree);
    EXPECT_NEAR(cavity.cone.apex_z, apex, 0.01) << "alpha " << alpha_deg;
    EXPECT_NEAR(cavity.surface_z, 0.0, kCell);
  }
}

// Two snapshots of a cone that travels with the projectile (1 m/s for 10 ms): the wall at fixed
// height moves out at v tan(α/2). Each level's radius carries the lattice's noise, which the
// mean over ~20 levels shrinks to a few per cent.
TEST(Cavity, FrontSpeedRatioIsTanHalfAngle) {
  const double alpha = 21.0 * kDegree;
  std::vector<cg::Cavity> series;
  series.push_back(cg::measure_cavity(test::cone_bed(alpha, 0.06, 0.01), options_for_bed()));
  series.push_back(cg::measure_cavity(test::cone_bed(alpha, 0.05, 0.0), options_for_bed()));
  const std::vector<cg::FrontSpeed> speeds = cg::front_speeds(series);
  ASSERT_EQ(speeds.size(), 1u);
  EXPECT_NEAR(speeds[0].projectile_speed, 1.0, 1e-9);
  EXPECT_GT(speeds[0].levels, 10u);
  EXPECT_NEAR(speeds[0].ratio, std::tan(0.5 * alpha), 0.03);
}

TEST(Cavity, ClosedCavityGivesNoConeButNoError) {
  io::Snapshot s = test::jittered_bed(
      Vec3(-0.05, -0.05, -0.08), Vec3(0.05, 0.05, 0.0), kCell, test::kGrainRadius, 50.0, 9,
      [](const Vec3& c) { return (c - Vec3(0, 0, -0.05)).norm() > 0.018; });
  test::add_particle(s, Vec3(0, 0, -0.05), kProjectileRadius, 916.0, Vec3::Zero(),
                     io::ParticleKind::projectile);
  const cg::Cavity cavity = cg::measure_cavity(s, options_for_bed());
  EXPECT_FALSE(cavity.cone.valid);
  EXPECT_FALSE(cavity.cone.problem.empty());
}

TEST(Cavity, BadInputIsAUserError) {
  io::Snapshot grains_only =
      test::jittered_bed(Vec3::Zero(), Vec3::Constant(0.02), kCell, test::kGrainRadius, 50.0, 1);
  EXPECT_THROW(cg::measure_cavity(grains_only, options_for_bed()), UserError);
  cg::CavityOptions bad = options_for_bed();
  bad.threshold = 1.5;
  EXPECT_THROW(cg::measure_cavity(test::cone_bed(0.3, 0.05), bad), UserError);
}
