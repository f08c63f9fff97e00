// The contact law is written once for two vector types: Eigen's Vec3 (walls, projectiles) and
// PlainVec3 (the grain pairs' vector loop). Both must give the same law; and the pair pass must
// read each pair's own constants when the grains are of several materials.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "gdrag/dem/engine.hpp"
#include "gdrag/dem/hertz_mindlin.hpp"

namespace gdrag::dem {
namespace {

PlainVec3 plain(const Vec3& v) {
  return {v.x(), v.y(), v.z()};
}

// Equal but for rounding: the two types may sum a dot product in another order, or fuse other
// multiply-adds, so a component may differ by a few ulps of the vector's size (here 1e-12 of it,
// thousands of ulps, far below any physical difference and far above rounding).
void expect_same_vector(const Vec3& a, const PlainVec3& b, const char* what) {
  const double scale = std::max(a.norm(), 1e-300);
  EXPECT_NEAR(a.x(), b.x(), 1e-12 * scale) << what;
  EXPECT_NEAR(a.y(), b.y(), 1e-12 * scale) << what;
  EXPECT_NEAR(a.z(), b.z(), 1e-12 * scale) << what;
}

template <RollingModel kRolling>
void expect_both_types_agree(double coulomb_weight) {
  const Material epp{"epp", 117, 5e6, 0.3, 0.4, 0.5, 0.2};
  PairConstants constants = make_pair_constants(epp, epp, 0.4, 0.5, 0.2);
  constants.coulomb_damping_weight = coulomb_weight;
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  auto random_vector = [&](double size) -> Vec3 {
    return Vec3(unit(random), unit(random), unit(random)) * size;
  };
  int sliding = 0, sticking = 0;
  for (int trial = 0; trial < 200; ++trial) {
    ContactGeometry g;
    g.normal = random_vector(1.0).normalized();
    g.overlap = 1e-5 * (1.5 + unit(random));
    g.relative_velocity = random_vector(0.5);
    g.surface_spin = random_vector(0.3);
    g.relative_spin = random_vector(100.0);
    g.effective_radius = 8.5e-4;
    g.effective_mass = 1.2e-6;
    g.stiffness_root = std::sqrt(g.effective_radius * g.overlap);
    // Springs from nothing to far past the Coulomb limit, so both branches come up.
    ContactHistory history{random_vector(1e-5 * (trial % 4)), random_vector(1e-3 * (trial % 3))};
    BasicContactGeometry<PlainVec3> pg{plain(g.normal),
                                       g.overlap,
                                       plain(g.relative_velocity),
                                       plain(g.surface_spin),
                                       plain(g.relative_spin),
                                       g.effective_radius,
                                       g.effective_mass,
                                       g.stiffness_root};
    BasicContactHistory<PlainVec3> plain_history{plain(history.shear), plain(history.rolling)};
    const ContactForce c = hertz_mindlin<kRolling>(constants, g, 1e-6, history);
    const BasicContactForce<PlainVec3> pc =
        hertz_mindlin<kRolling>(constants, pg, 1e-6, plain_history);
    expect_same_vector(c.force, pc.force, "force");
    expect_same_vector(c.lever_torque, pc.lever_torque, "lever torque");
    expect_same_vector(c.rolling_torque, pc.rolling_torque, "rolling torque");
    expect_same_vector(history.shear, plain_history.shear, "tangential spring");
    expect_same_vector(history.rolling, plain_history.rolling, "rolling spring");
    EXPECT_NEAR(c.normal_force, pc.normal_force, 1e-12 * std::abs(c.normal_force));
    // Sliding shortens the spring to carry exactly the Coulomb limit; sticking leaves it below.
    const double elastic = 4.0 / 3.0 * constants.e_star * g.stiffness_root * g.overlap;
    const double limit =
        constants.friction * std::abs(elastic - coulomb_weight * (elastic - c.normal_force));
    const double spring = 8.0 * constants.g_star * g.stiffness_root * history.shear.norm();
    (std::abs(spring - limit) < 1e-9 * limit ? sliding : sticking)++;
  }
  EXPECT_GT(sliding, 20);
  EXPECT_GT(sticking, 20);
}

TEST(ContactLaw, BothVectorTypesGiveTheSameLaw) {
  for (double weight : {0.0, 1.0}) {
    expect_both_types_agree<RollingModel::none>(weight);
    expect_both_types_agree<RollingModel::cdt>(weight);
    expect_both_types_agree<RollingModel::epsd>(weight);
  }
}

// Two grains of different stiffness pressed together, without damping (e = 1) or motion: the
// pair's normal force is the Hertz force of their combined modulus, 4/3 E* sqrt(R*) δ^3/2. A
// pass that read the first material's constants for every pair would be off by a factor of 1.8.
TEST(ContactLaw, GrainPairsOfTwoMaterialsUseTheirPairsConstants) {
  const Material soft{"soft", 117, 5e6, 0.3, 1.0, 0.5, 0.0};
  const Material stiff{"stiff", 117, 5e7, 0.25, 1.0, 0.5, 0.0};
  const double r = 1e-3;
  ParticleStore p;
  p.add(Vec3(0, 0, 0), Vec3::Zero(), Vec3::Zero(), r, soft.density, 0, 0);
  p.add(Vec3(2 * r - 2e-5, 0, 0), Vec3::Zero(), Vec3::Zero(), r, stiff.density, 1, 1);
  EngineSettings settings;
  settings.dt = 1e-7;
  const MaterialTable materials({soft, stiff}, std::vector<PairOverride>{});
  Engine engine(std::move(p), {}, materials, settings);
  engine.step();
  const std::vector<ContactRecord> contacts = engine.contacts();
  ASSERT_EQ(contacts.size(), 1u);
  const ContactRecord& c = contacts[0];
  const double e_star = materials.pair(0, 1).e_star;
  ASSERT_GT(e_star, 1.5 * materials.pair(0, 0).e_star);
  const double effective_radius = 0.5 * r;
  // Relative 1e-12: the engine and this line round R* δ and its root differently.
  EXPECT_NEAR(c.normal_force,
              4.0 / 3.0 * e_star * std::sqrt(effective_radius * c.overlap) * c.overlap,
              1e-12 * std::abs(c.normal_force));
}

}  // namespace
}  // namespace gdrag::dem
