#include "gdrag/dem/material.hpp"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dem/dem_test_support.hpp"
#include "gdrag/core/error.hpp"

namespace gdrag {
namespace {

using ::testing::HasSubstr;

TEST(Materials, PairConstantsFollowTheReference) {
  dem::Material a{"a", 1000, 5e6, 0.3, 0.4, 0.5, 0.0};
  const dem::PairConstants c = dem::make_pair_constants(a, a, 0.4, 0.5, 0.0);
  EXPECT_DOUBLE_EQ(c.e_star, 5e6 / (2 * (1 - 0.09)));
  EXPECT_DOUBLE_EQ(c.g_star, 5e6 / (4 * (2 - 0.3) * 1.3));
  EXPECT_NEAR(c.beta, std::log(0.4) / std::sqrt(std::pow(std::log(0.4), 2) + M_PI * M_PI), 1e-15);
}

TEST(Materials, CombinationIsGeometricMeanUnlessAPairOverrides) {
  dem::Material a{"a", 1000, 5e6, 0.3, 0.4, 0.5, 0.0};
  dem::Material b{"b", 1000, 5e6, 0.3, 0.9, 0.2, 0.0};
  dem::PairOverride o;
  o.a = 0;
  o.b = 1;
  const dem::MaterialTable plain({a, b}, std::vector<dem::PairOverride>{});
  EXPECT_DOUBLE_EQ(plain.pair(0, 1).restitution, std::sqrt(0.4 * 0.9));
  EXPECT_DOUBLE_EQ(plain.pair(1, 0).friction, std::sqrt(0.5 * 0.2));
  EXPECT_DOUBLE_EQ(plain.pair(0, 0).restitution, 0.4);
  o.friction = 0.7;
  const dem::MaterialTable overridden({a, b}, std::vector<dem::PairOverride>{o});
  EXPECT_DOUBLE_EQ(overridden.pair(1, 0).friction, 0.7);
  EXPECT_DOUBLE_EQ(overridden.pair(1, 0).restitution, std::sqrt(0.4 * 0.9));
}

// Bad input: each case names the key and what was expected.
TEST(SimulationSpec, RejectsBadInputWithClearMessages) {
  const std::string base = test::simulation_toml(1e-6, 1e-3);
  const std::string material = test::material_toml({"m", 5e6, 0.3, 100, 0.5, 0.5});
  const std::string one = test::particle_toml(Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), 1e-3, "m");
  struct Case {
    std::string text, message;
  };
  const Case cases[] = {
      {base + material + one + "[output]\nparticle_every = 3\n",
       "unknown key 'output.particle_every'"},
      {base + test::material_toml({"m", -1, 0.3, 100, 0.5, 0.5}) + one,
       "materials[0].youngs_modulus"},
      {base + test::material_toml({"m", 5e6, 0.5, 100, 0.5, 0.5}) + one, "(-1, 0.5)"},
      {base + test::material_toml({"m", 5e6, 0.3, 100, 0.0, 0.5}) + one, "(0, 1]"},
      {base + test::material_toml({"m", 5e6, 0.3, 100, 1.2, 0.5}) + one, "(0, 1]"},
      {base + test::material_toml({"m", 5e6, 0.3, 0, 0.5, 0.5}) + one, "density"},
      {base + material + test::particle_toml(Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), 0.0, "m"),
       "particles[0].radius"},
      {base + material + one + one, "particles 0 and 1 overlap"},
      {base + material + one + test::floor_toml("m"), "particle 0 and wall 0 overlap at the start"},
      {test::simulation_toml(1e-3, 1.0) + material + one, "stability limit"},
      {base + material + test::particle_toml(Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), 1e-3, "x"),
       "no material named 'x'"},
      {"[simulation]\ndt = 1e-6\n[gravity]\nvector = [0, 0, -9.81]\n" + material + one,
       "simulation.duration"},
      {base + material + one + "[[walls]]\ntype = \"sphere\"\npoint = [0,0,0]\nmaterial = \"m\"\n",
       "\"plane\" or \"cylinder\""},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.message);
    try {
      (void)test::engine_from_toml(c.text);
      ADD_FAILURE() << "accepted";
    } catch (const UserError& e) {
      EXPECT_THAT(e.what(), HasSubstr(c.message));
    }
  }
}

TEST(SimulationSpec, AutoTimeStepIsATenthOfTheRayleighTime) {
  const io::ConfigDocument doc = io::ConfigDocument::parse(
      "[simulation]\ndt = \"auto\"\nduration = 1\n[gravity]\nvector = [0,0,0]\n" +
          test::material_toml({"m", 5e6, 0.3, 117, 0.4, 0.5}) +
          test::particle_toml(Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), 1.6e-3, "m"),
      "t.toml");
  const scenario::SimulationSpec spec = scenario::read_simulation_spec(doc);
  const dem::Material m{"m", 117, 5e6, 0.3, 0.4, 0.5, 0};
  EXPECT_DOUBLE_EQ(spec.engine.dt, 0.1 * dem::rayleigh_time(m, 1.6e-3));
  // The bench bed's dt = 5e-6 s is 0.118 of this Rayleigh time (reference §2 practice: ≤ 0.2).
  EXPECT_NEAR(dem::rayleigh_time(m, 1.6e-3), 4.24e-5, 0.01e-5);
}

}  // namespace
}  // namespace gdrag
