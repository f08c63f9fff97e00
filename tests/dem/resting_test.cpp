// Shortcuts of the step that must change no bit of the result, with one thread or two: grains
// at rest without contacts are skipped (EngineSettings::skip_resting), and the grains' drift
// runs inside the pair pass. A projectile enters a resting lattice.
#include <omp.h>

#include <gtest/gtest.h>

#include "dem_test_support.hpp"
#include "gdrag/dem/engine.hpp"

namespace gdrag::dem {
namespace {

using test::expect_same_motion;
using test::resting_lattice_hit;

TEST(RestingGrains, SkippingThemChangesNoBit) {
  omp_set_num_threads(1);
  Engine reference = resting_lattice_hit(false);
  reference.run(3000);
  omp_set_num_threads(2);
  Engine skipping = resting_lattice_hit(true);
  skipping.run(1500);
  // Half-way the hit has set only part of the lattice moving: the rest must have been skipped.
  const std::size_t resting = skipping.resting_count();
  EXPECT_GT(resting, 1000u) << "the far side of the lattice should still be at rest";
  EXPECT_LT(resting, 3000u) << "the projectile should have set grains moving";
  EXPECT_EQ(reference.resting_count(), 0u) << "without skipping no grain is counted as resting";
  skipping.run(1500);
  omp_set_num_threads(omp_get_num_procs());

  expect_same_motion(reference.particles(), skipping.particles());
  EXPECT_GT(reference.contact_count(), 10u) << "the projectile should be pushing into the lattice";
}

// A step whose lists cannot go stale kicks and drifts the grains inside the pair pass: the same
// arithmetic in the same order, so the same bits as the separate pass, on one thread or two.
// The hit under gravity makes both kinds of step come up: rebuilds, large-list refreshes, and
// steps drifted in the pass.
TEST(DriftInPairPass, ChangesNoBit) {
  Engine reference = resting_lattice_hit(true);
  Engine fused = resting_lattice_hit(true);
  reference.allow_drift_in_pair_pass(false);
  for (Engine* engine : {&reference, &fused}) engine->set_gravity(Vec3(0, 0, -9.81));
  omp_set_num_threads(1);
  reference.run(3000);
  omp_set_num_threads(2);
  fused.run(3000);
  omp_set_num_threads(omp_get_num_procs());

  EXPECT_EQ(reference.drifts_in_pair_pass(), 0u);
  EXPECT_GT(fused.drifts_in_pair_pass(), 1500u);
  EXPECT_GE(fused.neighbor_stats().rebuilds, 3u);
  EXPECT_EQ(fused.neighbor_stats().rebuilds, reference.neighbor_stats().rebuilds);
  EXPECT_EQ(fused.neighbor_stats().large_refreshes, reference.neighbor_stats().large_refreshes);
  const ParticleStore& a = reference.particles();
  const ParticleStore& b = fused.particles();
  expect_same_motion(a, b);
  for (std::size_t k = 0; k < a.size(); ++k)
    ASSERT_EQ(a.orientation[k].coeffs(), b.orientation[k].coeffs()) << "particle " << a.id[k];
  EXPECT_GT(reference.contact_count(), 10u) << "the projectile should be pushing into the lattice";
}

// A resting grain's force holds gravity from its last step: a new gravity must wake it.
TEST(RestingGrains, NewGravityWakesThem) {
  Engine engine = resting_lattice_hit(true);
  engine.run(200);
  ASSERT_GT(engine.resting_count(), 2000u);
  engine.set_gravity(Vec3(0, 0, -9.81));
  engine.run(10);
  EXPECT_EQ(engine.resting_count(), 0u);
  // The bottom layer, far from the projectile, feels gravity alone.
  const ParticleStore& p = engine.particles();
  int bottom = 0;
  for (std::size_t k = 0; k < p.size(); ++k)
    if (p.position[k].z() < 0.5e-3) {
      ++bottom;
      EXPECT_LT(p.velocity[k].z(), 0.0) << "particle " << p.id[k] << " did not fall";
    }
  EXPECT_EQ(bottom, 16 * 16);
}

// Within a run the grains' closing half kick is merged into the next step's opening one: the
// same arithmetic, so a run of n steps and n single steps give the same bits (here under
// gravity, so that every grain moves).
TEST(MergedKicks, ARunEqualsSingleSteps) {
  Engine single = resting_lattice_hit(true);
  Engine merged = resting_lattice_hit(true);
  single.set_gravity(Vec3(0, 0, -9.81));
  merged.set_gravity(Vec3(0, 0, -9.81));
  for (int s = 0; s < 400; ++s) single.step();
  merged.run(400);
  const ParticleStore& a = single.particles();
  const ParticleStore& b = merged.particles();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a.position[k], b.position[k]) << "particle " << a.id[k];
    ASSERT_EQ(a.velocity[k], b.velocity[k]) << "particle " << a.id[k];
    ASSERT_EQ(a.angular_velocity[k], b.angular_velocity[k]) << "particle " << a.id[k];
  }
}

// after_step() sees every step and can stop the run; the projectile (a large particle) is
// whole at each call.
TEST(MergedKicks, RunWatchingStopsWhereAsked) {
  Engine watched = resting_lattice_hit(true);
  Engine stepped = resting_lattice_hit(true);
  const std::size_t projectile = watched.index_of(16 * 16 * 12);
  int calls = 0;
  const std::uint64_t done = watched.run_watching(100, [&] {
    ++calls;
    stepped.step();
    EXPECT_EQ(watched.particles().velocity[projectile],
              stepped.particles().velocity[stepped.index_of(16 * 16 * 12)]);
    return calls == 37;
  });
  EXPECT_EQ(done, 37u);
  EXPECT_EQ(calls, 37);
  EXPECT_EQ(watched.steps_done(), 37u);
  EXPECT_EQ(watched.particles().velocity, stepped.particles().velocity);
}

}  // namespace
}  // namespace gdrag::dem
