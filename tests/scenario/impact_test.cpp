#include "gdrag/core/error.hpp"
#include "gdrag/scenario/impact_stage.hpp"

#include <gtest/gtest.h>

#include "gdrag/io/trajectory.hpp"
#include "gdrag/scenario/checkpoint.hpp"
#include "gdrag/scenario/impact_run.hpp"
#include "scenario/impact_test_support.hpp"
#include "support/test_support.hpp"

namespace gdrag::scenario {
namespace {

using test::SmallImpact;

// The paper's gravities in units of g̃ (9.81 m/s²).
class Ballistic : public ::testing::TestWithParam<double> {};

TEST_P(Ballistic, AProjectileInEmptySpaceFollowsTheParabola) {
  const double g = GetParam() * 9.81;
  test::TempDir dir;
  test::write_text(dir / "grain.csv", "x,y,z,radius\n0.1,0,0.0017,0.0017\n");
  const std::string toml = fmt::format(R"(
[simulation]
dt = "auto"
duration = 0.05
[gravity]
vector = [0, 0, {}]
[[materials]]
preset = "epp-p9230"
[[walls]]
type = "plane"
point = [0, 0, 0]
normal = [0, 0, 1]
material = "epp-p9230"
[bed]
from = "{}"
material = "epp-p9230"
preparation_gravity = 0
[relaxation]
duration = 0
[projectile]
diameter = 0.032
mass = 0.01572
material = "epp-p9230"
v0 = 1.0
direction = [0.6, 0, 0.8]
horizontal_position = [0, 0]
gap = 0.5
angular_velocity = [0, 3, 0]
)",
                                       -g, (dir / "grain.csv").string());
  const ImpactSpec spec = test::impact_spec_from(toml);
  ImpactRunOptions options;
  options.out_dir = dir / "out";
  const ImpactRunResult result = run_impact(spec, options);
  ASSERT_TRUE(result.impact);
  EXPECT_EQ(result.impact->reason, StopReason::time_limit);
  const io::Trajectory t = io::read_trajectory(dir / "out" / "trajectory.csv");
  ASSERT_GT(t.samples.size(), 400u);
  const io::TrajectorySample& first = t.samples.front();
  EXPECT_NEAR(first.position.z(), 0.016 + 0.5, 1e-12);  // the floor's clearance plus the gap
  for (const io::TrajectorySample& s : t.samples) {
    const double time = s.time;
    // Velocity Verlet is exact for a constant force: only round-off of ~1e4 steps (≈ 1e-12 m)
    // separates them.
    EXPECT_NEAR(s.position.x(), 0.6 * time, 1e-10);
    EXPECT_NEAR(s.position.z(), first.position.z() + 0.8 * time - 0.5 * g * time * time, 1e-10);
    EXPECT_NEAR(s.velocity.z(), 0.8 - g * time, 1e-10);
    EXPECT_NEAR(s.acceleration.z(), -g, 1e-12);
    // f = F − m g: zero up to the round-off of that difference.
    EXPECT_LT(s.force.norm(), 1e-15 * 0.01572 * std::max(g, 1.0));
    EXPECT_NEAR(s.angular_velocity.y(), 3.0, 1e-12);
  }
  // It turned about y by ω t.
  const io::TrajectorySample& last = t.samples.back();
  const Eigen::AngleAxisd turned(last.orientation);
  EXPECT_NEAR(turned.angle(), 3.0 * last.time, 1e-9);
  EXPECT_NEAR(*t.meta.gravity, g, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(PaperGravities, Ballistic, ::testing::Values(0.0, 1e-4, 0.165, 0.38, 1.0));

TEST(Impact, TheImpactSkinReplacesTheBedsFromTheLaunchOn) {
  test::SmallImpact config;
  config.extra = "[neighbor]\nimpact_skin = 0.0009\n";
  const ImpactSpec spec = test::impact_spec_from(test::small_impact_toml(config));
  Checkpoint settled = read_checkpoint(test::shared_bed().path("prepared.gdck"));
  const double bed_skin = settled.engine.settings().skin;
  EXPECT_NE(bed_skin, 0.0009);
  const std::uint64_t builds = settled.engine.neighbor_stats().rebuilds;
  launch_projectile(settled.engine, spec, *spec.region);
  EXPECT_EQ(settled.engine.settings().skin, 0.0009);
  EXPECT_EQ(settled.engine.neighbor_stats().rebuilds, builds + 1);  // rebuilt with it at once
  config.extra = "[neighbor]\nimpact_skin = 0\n";
  EXPECT_THROW(test::impact_spec_from(test::small_impact_toml(config)), UserError);
}

TEST(Impact, InMicrogravityTheMomentumTheProjectileLosesGoesToTheBedAndWalls) {
  const ImpactSpec spec = test::impact_spec_from(test::small_impact_toml({}));
  Checkpoint settled = read_checkpoint(test::shared_bed().path("prepared.gdck"));
  dem::Engine& engine = settled.engine;
  engine.set_gravity(Vec3::Zero());
  const std::int64_t id = launch_projectile(engine, spec, *spec.region);

  // Momentum of the projectile and of the grains; the walls' share from their contact forces,
  // integrated as velocity Verlet does (trapezoid), so the balance is exact up to round-off.
  auto split = [&](Vec3& projectile, Vec3& grains) {
    const dem::ParticleStore& p = engine.particles();
    projectile = grains = Vec3::Zero();
    for (std::size_t k = 0; k < p.size(); ++k)
      (p.id[k] == id ? projectile : grains) += p.mass[k] * p.velocity[k];
  };
  auto wall_force = [&] {
    Vec3 f = Vec3::Zero();
    for (const dem::ContactRecord& c : engine.contacts())
      if (c.j < 0) f += c.force;
    return f;
  };
  engine.step();  // forces of the state with the projectile in it
  Vec3 projectile0, grains0;
  split(projectile0, grains0);
  Vec3 wall_impulse = Vec3::Zero();
  Vec3 f_before = wall_force();
  const double dt = engine.settings().dt;
  const double end = engine.time() + 0.012;
  while (engine.time() < end) {
    engine.step();
    const Vec3 f_after = wall_force();
    wall_impulse += 0.5 * dt * (f_before + f_after);
    f_before = f_after;
  }
  Vec3 projectile1, grains1;
  split(projectile1, grains1);
  const Vec3 lost = projectile0 - projectile1;
  ASSERT_GT(lost.norm(), 0.2 * projectile0.norm());        // it did slow down in the bed
  const Vec3 gained = (grains1 - grains0) - wall_impulse;  // bed + what the walls took
  EXPECT_LT((lost - gained).norm(), 0.01 * lost.norm())
      << lost.transpose() << " vs " << gained.transpose();
}

TEST(Impact, StopsAtDOver2AboveTheFloorAndSaysWhy) {
  SmallImpact s;
  s.duration = 0.2;
  s.projectile_mass = 0.02;  // ten times the bed's mass: it goes through to the floor
  test::TempDir dir;
  const ImpactRunResult r = test::run_from(s, "relaxed.gdck", dir.path());
  ASSERT_TRUE(r.impact);
  EXPECT_EQ(r.impact->reason, StopReason::floor);
  const io::Trajectory t = io::read_trajectory(dir / "trajectory.csv");
  EXPECT_NEAR(t.samples.back().position.z() - 0.008, 0.008, 2e-4);  // lowest point d/2 up
  EXPECT_EQ(r.summary["stop_reason"], "floor");
}

TEST(Impact, StopsWhenTheProjectileRestsAtOneG) {
  SmallImpact s;
  s.impact_gravity = 9.81;
  s.v0 = 0.1;
  s.duration = 0.3;
  test::TempDir dir;
  const ImpactRunResult r = test::run_from(s, "prepared.gdck", dir.path());
  ASSERT_TRUE(r.impact);
  EXPECT_EQ(r.impact->reason, StopReason::rest) << r.impact->stage.ended_by;
  EXPECT_GT(r.impact->final_depth, 0.0);
}

}  // namespace
}  // namespace gdrag::scenario
