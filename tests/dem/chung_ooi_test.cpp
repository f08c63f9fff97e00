// The Chung & Ooi (Granular Matter 13, 643–656, 2011) single-contact benchmarks, tests 1–8
// (reference §3). Every case is a TOML config read by the same code as `gdrag run`. Tolerances
// are the issue's: contact time, maximum overlap and force within 1 %, restitution within 1 %,
// the gross-sliding laws within 2 %.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "dem/dem_test_support.hpp"

namespace gdrag {
namespace {

using test::MaterialSpec;

// ∫₀¹ (1 − x^(5/2))^(−1/2) dx: half a Hertz contact lasts this many δ_max / v.
constexpr double kHertzHalfDurationFactor = 1.47164;

double sphere_mass(double density, double r) {
  return density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
}

struct HertzPrediction {
  double max_overlap, max_force, contact_time;
};

// Elastic Hertz impact at approach speed v: δ_max = (15 m* v² / (16 E* √R*))^(2/5).
HertzPrediction hertz(double e_star, double r_eff, double m_eff, double v) {
  HertzPrediction p;
  p.max_overlap = std::pow(15 * m_eff * v * v / (16 * e_star * std::sqrt(r_eff)), 0.4);
  p.max_force = 4.0 / 3.0 * e_star * std::sqrt(r_eff) * std::pow(p.max_overlap, 1.5);
  p.contact_time = 2 * kHertzHalfDurationFactor * p.max_overlap / v;
  return p;
}

// A wall far stiffer than the sphere stands in for the rigid plane of tests 2 and 4–6.
MaterialSpec rigid_like(const MaterialSpec& m) {
  MaterialSpec wall = m;
  wall.name = "rigid";
  wall.youngs_modulus = m.youngs_modulus * 1e8;
  return wall;
}

void expect_within(double measured, double expected, double relative, const char* what) {
  EXPECT_NEAR(measured, expected, relative * std::abs(expected)) << what;
}

const MaterialSpec kGlass{"glass", 4.8e10, 0.20, 2800};
const MaterialSpec kLimestone{"limestone", 2.0e10, 0.25, 2500};
const MaterialSpec kAlAlloy{"al_alloy", 7.0e10, 0.30, 2699};
const MaterialSpec kMgAlloy{"mg_alloy", 4.0e10, 0.35, 1800};
const MaterialSpec kAlOxide{"al_oxide", 3.8e11, 0.23, 4000};
const MaterialSpec kCastIron{"cast_iron", 1.0e11, 0.25, 7000};
const MaterialSpec kAlAlloy4{"al_alloy", 7.0e10, 0.33, 2700};
const MaterialSpec kSteel{"steel", 2.08e11, 0.30, 7850};
const MaterialSpec kPolyethylene{"polyethylene", 1.0e9, 0.40, 1400};
const MaterialSpec kNylon{"nylon", 2.5e9, 0.40, 1000};
const MaterialSpec kCopper{"copper", 1.2e11, 0.35, 8900};

// Test 1: two equal spheres, head on at ±10 m/s, elastic.
TEST(ChungOoi, Test1_TwoSpheresNormalElastic) {
  struct Case {
    MaterialSpec material;
    double overlap_um, force_kn, time_us;  // published
  };
  for (const Case& c : {Case{kGlass, 274, 10.7, 40.3}, Case{kLimestone, 368, 7.11, 54.2}}) {
    SCOPED_TRACE(c.material.name);
    const double r = 0.01, v = 10;
    const double dt = c.time_us * 1e-6 / 2000;
    dem::Engine engine =
        test::engine_from_toml(test::simulation_toml(dt, 1e-3) + test::material_toml(c.material) +
                               test::particle_toml(Vec3(-r - 1e-5, 0, 0), Vec3(v, 0, 0),
                                                   Vec3::Zero(), r, c.material.name) +
                               test::particle_toml(Vec3(r + 1e-5, 0, 0), Vec3(-v, 0, 0),
                                                   Vec3::Zero(), r, c.material.name));
    const test::ImpactRecord impact = test::watch_impact(engine, 1e-3);
    ASSERT_TRUE(impact.ended);
    const double e_star =
        c.material.youngs_modulus / (2 * (1 - std::pow(c.material.poisson_ratio, 2)));
    const HertzPrediction p = hertz(e_star, r / 2, sphere_mass(c.material.density, r) / 2, 2 * v);
    expect_within(impact.max_overlap, p.max_overlap, 0.01, "max overlap vs Hertz");
    expect_within(impact.max_normal_force, p.max_force, 0.01, "max force vs Hertz");
    expect_within(impact.contact_time, p.contact_time, 0.01, "contact time vs Hertz");
    // The published values have three digits: within 1 % as well.
    expect_within(impact.max_overlap, c.overlap_um * 1e-6, 0.01, "max overlap vs published");
    expect_within(impact.max_normal_force, c.force_kn * 1e3, 0.01, "max force vs published");
    expect_within(impact.contact_time, c.time_us * 1e-6, 0.01, "contact time vs published");
    // Elastic: the spheres leave with the speed they came with.
    expect_within(engine.particles().velocity[engine.index_of(1)].x(), v, 0.01, "rebound speed");
  }
}

// Test 2: a sphere on a rigid plane at 0.2 m/s, elastic.
TEST(ChungOoi, Test2_SphereOnRigidPlaneElastic) {
  struct Case {
    MaterialSpec material;
    double overlap_um, force_kn, time_us;
  };
  for (const Case& c : {Case{kAlAlloy, 49.7, 11.37, 732}, Case{kMgAlloy, 52.1, 7.23, 767}}) {
    SCOPED_TRACE(c.material.name);
    const double r = 0.1, v = 0.2;
    const double dt = c.time_us * 1e-6 / 2000;
    const MaterialSpec wall = rigid_like(c.material);
    dem::Engine engine =
        test::engine_from_toml(test::simulation_toml(dt, 0.01) + test::material_toml(c.material) +
                               test::material_toml(wall) + test::floor_toml(wall.name) +
                               test::particle_toml(Vec3(0, 0, r + 1e-6), Vec3(0, 0, -v),
                                                   Vec3::Zero(), r, c.material.name));
    const test::ImpactRecord impact = test::watch_impact(engine, 0.01);
    ASSERT_TRUE(impact.ended);
    const double e_star =
        1 / ((1 - std::pow(c.material.poisson_ratio, 2)) / c.material.youngs_modulus +
             (1 - std::pow(wall.poisson_ratio, 2)) / wall.youngs_modulus);
    const HertzPrediction p = hertz(e_star, r, sphere_mass(c.material.density, r), v);
    expect_within(impact.max_overlap, p.max_overlap, 0.01, "max overlap vs Hertz");
    expect_within(impact.max_normal_force, p.max_force, 0.01, "max force vs Hertz");
    expect_within(impact.contact_time, p.contact_time, 0.01, "contact time vs Hertz");
    expect_within(impact.max_overlap, c.overlap_um * 1e-6, 0.01, "max overlap vs published");
    expect_within(impact.max_normal_force, c.force_kn * 1e3, 0.01, "max force vs published");
    expect_within(impact.contact_time, c.time_us * 1e-6, 0.01, "contact time vs published");
  }
}

// Test 3: normal impact on a plane with damping: the rebound restitution equals the input e.
TEST(ChungOoi, Test3_RestitutionOnPlane) {
  for (MaterialSpec material : {kAlOxide, kCastIron}) {
    for (double e : {0.2, 0.4, 0.6, 0.8, 1.0}) {
      SCOPED_TRACE(fmt::format("{} e = {}", material.name, e));
      material.restitution = e;
      const double r = 2.5e-3, v = 3.9;
      const double e_star =
          material.youngs_modulus / (2 * (1 - std::pow(material.poisson_ratio, 2)));
      const double dt = hertz(e_star, r, sphere_mass(material.density, r), v).contact_time / 2000;
      dem::Engine engine =
          test::engine_from_toml(test::simulation_toml(dt, 1e-3) + test::material_toml(material) +
                                 test::floor_toml(material.name) +
                                 test::particle_toml(Vec3(0, 0, r + 1e-7), Vec3(0, 0, -v),
                                                     Vec3::Zero(), r, material.name));
      ASSERT_TRUE(test::watch_impact(engine, 1e-3).ended);
      expect_within(engine.particles().velocity[0].z() / v, e, 0.01, "restitution");
    }
  }
}

// Rebound of a sphere hitting a (rigid-like) floor obliquely: contact-point slip and spin.
struct ObliqueResult {
  Vec3 velocity, angular_velocity;
};

ObliqueResult oblique_impact(MaterialSpec material, double restitution, double friction, double r,
                             const Vec3& velocity, const Vec3& spin) {
  material.restitution = restitution;
  material.friction = friction;
  const MaterialSpec wall = rigid_like(material);
  const double e_star = material.youngs_modulus / (1 - std::pow(material.poisson_ratio, 2));
  const double t_c = hertz(e_star, r, sphere_mass(material.density, r), -velocity.z()).contact_time;
  dem::Engine engine = test::engine_from_toml(
      test::simulation_toml(t_c / 2000, 10 * t_c) + test::material_toml(material) +
      test::material_toml(wall) + test::floor_toml(wall.name) +
      test::particle_toml(Vec3(0, 0, r + 1e-9 * r), velocity, spin, r, material.name));
  EXPECT_TRUE(test::watch_impact(engine, 10 * t_c).ended);
  return {engine.particles().velocity[0], engine.particles().angular_velocity[0]};
}

// Test 4: oblique impacts at |v| = 3.9 m/s; in gross sliding (tan θ ≥ 3.5 μ (1 + e), θ from the
// normal) e_t = 1 − μ (1 + e) cot θ and ω' = 2.5 μ (1 + e) v cos θ / R (rolling sense).
TEST(ChungOoi, Test4_ObliqueImpactGrossSliding) {
  const double mu = 0.092, e = 0.98, r = 2.5e-3, speed = 3.9;
  for (const MaterialSpec& material : {kAlOxide, kAlAlloy4}) {
    for (double degrees : {40.0, 50.0, 60.0, 70.0, 80.0, 85.0}) {
      SCOPED_TRACE(fmt::format("{} at {}°", material.name, degrees));
      const double theta = degrees * std::numbers::pi / 180;
      const Vec3 v(speed * std::sin(theta), 0, -speed * std::cos(theta));
      const ObliqueResult out = oblique_impact(material, e, mu, r, v, Vec3::Zero());
      expect_within(out.velocity.x() / v.x(), 1 - mu * (1 + e) / std::tan(theta), 0.02, "e_t");
      expect_within(out.angular_velocity.y(), 2.5 * mu * (1 + e) * speed * std::cos(theta) / r,
                    0.02, "rebound spin");
    }
  }
}

// Test 5: v_n = 5 m/s, e = 1, μ = 0.3: for ψ = v_t/(μ v_n) beyond gross sliding (ψ > 7) the
// contact point leaves with ψ − 7 and the spin with R ω'/(μ v_n) = 5.
TEST(ChungOoi, Test5_ObliqueImpactLargeTangentialSpeed) {
  const double mu = 0.3, v_n = 5, r = 1e-5;
  for (const MaterialSpec& material : {kSteel, kPolyethylene}) {
    for (double psi : {8.0, 10.0, 14.0}) {
      SCOPED_TRACE(fmt::format("{} psi = {}", material.name, psi));
      const ObliqueResult out =
          oblique_impact(material, 1.0, mu, r, Vec3(psi * mu * v_n, 0, -v_n), Vec3::Zero());
      const double contact_slip = out.velocity.x() - r * out.angular_velocity.y();
      expect_within(contact_slip / (mu * v_n), psi - 7, 0.02, "normalised rebound slip");
      expect_within(r * out.angular_velocity.y() / (mu * v_n), 5, 0.02, "normalised rebound spin");
    }
  }
}

// Gross sliding of a spinning sphere (tests 6–8): with χ = 3.5 μ (1 + e) v_n / (R ω0) ≤ 1 the
// contact slides throughout, ω'/ω0 = 1 − 5χ/7 and the centre leaves with μ (1 + e) v_n sideways.
struct SpinExpectation {
  double spin_ratio, tangential_speed;
};
SpinExpectation gross_sliding_spin(double mu, double e, double v_n, double r, double omega0) {
  const double chi = 3.5 * mu * (1 + e) * v_n / (r * omega0);
  return {1 - 5 * chi / 7, mu * (1 + e) * v_n};
}

// LIGGGHTS' Coulomb limit μ|F_n| (coulomb_limit = "total") includes the damping force, which
// at e = 0.5 adds 10–20 % to the gross-sliding impulse: shown here so the difference is known.
TEST(ChungOoi, Test6_LiggghtsCoulombLimitExceedsTheRigidBodyLaw) {
  const double mu = 0.4, e = 0.5, v_n = 0.2, r = 0.1, omega0 = 10;
  MaterialSpec material = kAlAlloy;
  material.restitution = e;
  material.friction = mu;
  const MaterialSpec wall = rigid_like(material);
  dem::Engine engine = test::engine_from_toml(
      "[simulation]\ndt = 4e-7\nduration = 0.01\ncoulomb_limit = \"total\"\n[gravity]\nvector = "
      "[0,0,0]\n" +
      test::material_toml(material) + test::material_toml(wall) + test::floor_toml(wall.name) +
      test::particle_toml(Vec3(0, 0, r * (1 + 1e-9)), Vec3(0, 0, -v_n), Vec3(0, omega0, 0), r,
                          material.name));
  ASSERT_TRUE(test::watch_impact(engine, 0.01).ended);
  const double excess = engine.particles().velocity[0].x() /
                        gross_sliding_spin(mu, e, v_n, r, omega0).tangential_speed;
  EXPECT_GT(excess, 1.10);
  EXPECT_LT(excess, 1.20);
}

// Test 6: a sphere spinning at ω0 hits a plane at v_n = 0.2 m/s (μ 0.4, e 0.5).
TEST(ChungOoi, Test6_SpinningSphereOnPlane) {
  const double mu = 0.4, e = 0.5, v_n = 0.2, r = 0.1;
  for (const MaterialSpec& material : {kAlAlloy, kNylon}) {
    for (double omega0 : {6.0, 10.0, 30.0}) {
      SCOPED_TRACE(fmt::format("{} omega0 = {}", material.name, omega0));
      const ObliqueResult out =
          oblique_impact(material, e, mu, r, Vec3(0, 0, -v_n), Vec3(0, omega0, 0));
      const SpinExpectation expected = gross_sliding_spin(mu, e, v_n, r, omega0);
      expect_within(out.angular_velocity.y() / omega0, expected.spin_ratio, 0.02, "spin ratio");
      // Spinning about +y, the contact point slides towards −x: friction pushes the centre to +x.
      expect_within(out.velocity.x(), expected.tangential_speed, 0.02, "tangential rebound");
    }
  }
}

// Test 7: two equal spheres at ±0.2 m/s, both spinning at ω0 the same way (their contact points
// slide at 2 R ω0 relative to each other): each follows the law of test 6.
TEST(ChungOoi, Test7_TwoSpinningSpheres) {
  const double mu = 0.4, e = 0.5, v = 0.2, r = 0.1;
  for (MaterialSpec material : {kAlAlloy, kCopper}) {
    for (double omega0 : {6.0, 10.0, 30.0}) {
      SCOPED_TRACE(fmt::format("{} omega0 = {}", material.name, omega0));
      material.restitution = e;
      material.friction = mu;
      const double e_star =
          material.youngs_modulus / (2 * (1 - std::pow(material.poisson_ratio, 2)));
      const double t_c =
          hertz(e_star, r / 2, sphere_mass(material.density, r) / 2, 2 * v).contact_time;
      dem::Engine engine = test::engine_from_toml(
          test::simulation_toml(t_c / 2000, 10 * t_c) + test::material_toml(material) +
          test::particle_toml(Vec3(0, 0, r * (1 + 1e-9)), Vec3(0, 0, -v), Vec3(0, omega0, 0), r,
                              material.name) +
          test::particle_toml(Vec3(0, 0, -r * (1 + 1e-9)), Vec3(0, 0, v), Vec3(0, omega0, 0), r,
                              material.name));
      ASSERT_TRUE(test::watch_impact(engine, 10 * t_c).ended);
      const SpinExpectation expected = gross_sliding_spin(mu, e, v, r, omega0);
      for (std::int64_t id : {0, 1}) {
        const std::size_t k = engine.index_of(id);
        expect_within(engine.particles().angular_velocity[k].y() / omega0, expected.spin_ratio,
                      0.02, "spin ratio");
        expect_within(std::abs(engine.particles().velocity[k].x()), expected.tangential_speed, 0.02,
                      "tangential rebound");
      }
      EXPECT_NEAR(engine.momentum().x(), 0, 1e-12);
    }
  }
}

// Test 8: a spinning sphere (R 0.1 m) on a much larger fixed sphere (R 0.5 m): the large one is
// kept out of the cell grid, so this runs the large-particle contact path.
TEST(ChungOoi, Test8_SphereOnLargerSphere) {
  const double mu = 0.4, e = 0.5, v_n = 0.2, r = 0.1, big = 0.5;
  for (MaterialSpec material : {kAlAlloy, kNylon}) {
    for (double omega0 : {6.0, 10.0, 30.0}) {
      SCOPED_TRACE(fmt::format("{} omega0 = {}", material.name, omega0));
      material.restitution = e;
      material.friction = mu;
      const double e_star =
          material.youngs_modulus / (2 * (1 - std::pow(material.poisson_ratio, 2)));
      const double t_c =
          hertz(e_star, r * big / (r + big), sphere_mass(material.density, r), v_n).contact_time;
      dem::Engine engine = test::engine_from_toml(
          test::simulation_toml(t_c / 2000, 10 * t_c) + test::material_toml(material) +
          test::particle_toml(Vec3(0, 0, r * (1 + 1e-9)), Vec3(0, 0, -v_n), Vec3(0, omega0, 0), r,
                              material.name) +
          test::particle_toml(Vec3(0, 0, -big), Vec3::Zero(), Vec3::Zero(), big, material.name,
                              true));
      ASSERT_TRUE(test::watch_impact(engine, 10 * t_c).ended);
      const std::size_t k = engine.index_of(0);
      const SpinExpectation expected = gross_sliding_spin(mu, e, v_n, r, omega0);
      expect_within(engine.particles().angular_velocity[k].y() / omega0, expected.spin_ratio, 0.02,
                    "spin ratio");
      expect_within(engine.particles().velocity[k].x(), expected.tangential_speed, 0.02,
                    "tangential rebound");
      expect_within(engine.particles().velocity[k].z() / v_n, e, 0.01, "restitution");
      EXPECT_EQ(engine.particles().velocity[engine.index_of(1)], Vec3::Zero())
          << "the fixed sphere moved";
    }
  }
}

}  // namespace
}  // namespace gdrag
