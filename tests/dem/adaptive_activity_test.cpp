// Adaptive activity (grain_activity.hpp): frozen regions wake before anything reaches them, a
// quiet bed stays at rest, and the result is the same on any number of threads and after a
// checkpoint's round trip.
#include <omp.h>

#include <sstream>

#include <gtest/gtest.h>

#include "dem_test_support.hpp"
#include "gdrag/core/error.hpp"
#include "gdrag/dem/engine.hpp"

namespace gdrag::dem {
namespace {

using test::expect_same_motion;
using test::resting_lattice_hit;

ActivitySettings adaptive(double quiet_speed, std::uint32_t buffer_layers = 2,
                          std::uint32_t interval = 20) {
  ActivitySettings a;
  a.mode = ActivityMode::adaptive;
  a.quiet_speed = quiet_speed;
  a.buffer_layers = buffer_layers;
  a.interval = interval;
  return a;
}

// With a quiet speed below any motion only grains exactly at rest freeze, and they must wake
// before a moving grain reaches them: a grain woken as its neighbour starts to push it is a
// resting grain touched in exact mode, so every bit of the hit is exact mode's. One buffer
// layer and no periodic classification after the first: every wake must come from the
// frontier's check.
TEST(AdaptiveActivity, BelowAnyMotionItGivesExactModesBits) {
  Engine exact = resting_lattice_hit(true);
  Engine adaptive_engine = resting_lattice_hit(true, adaptive(1e-12, 1, 1'000'000));
  exact.run(1500);
  adaptive_engine.run(1500);
  // Half-way the compaction has reached part of the lattice; the rest is frozen.
  EXPECT_GT(adaptive_engine.frozen_count(), 1000u);
  EXPECT_LT(adaptive_engine.frozen_count(), 3000u);
  EXPECT_EQ(adaptive_engine.classifications(), 1u) << "only the first is periodic";
  EXPECT_GT(adaptive_engine.wake_rounds(), 10u) << "the compaction should have woken grains";
  exact.run(1500);
  adaptive_engine.run(1500);
  expect_same_motion(exact.particles(), adaptive_engine.particles());
  EXPECT_EQ(exact.contact_count(), adaptive_engine.contact_count());
}

// With a quiet speed of 5 cm/s (a thirtieth of the projectile's) grains left slow by the wave
// freeze. The grains the projectile strikes first, next to the frozen lattice, move as in exact
// mode to round-off until the slow ones begin to freeze. Without periodic classifications, the
// wakes come from the frontier's check and the projectile's list.
TEST(AdaptiveActivity, AStruckGrainNextToAFrozenRegionMovesAsInExactMode) {
  Engine exact = resting_lattice_hit(true);
  Engine adaptive_engine = resting_lattice_hit(true, adaptive(0.05, 2, 1'000'000));
  const std::size_t projectile = exact.index_of(16 * 16 * 12);
  // The projectile's first contact: both engines alike up to it and for the steps after.
  int first_contact = -1;
  for (int s = 0; s < 3000 && first_contact < 0; ++s) {
    exact.step();
    adaptive_engine.step();
    if (exact.contact_force_on(projectile).squaredNorm() > 0) first_contact = s;
  }
  ASSERT_GE(first_contact, 0) << "the projectile should reach the lattice";
  EXPECT_GT(adaptive_engine.frozen_count(), 2500u) << "the lattice away from it should be frozen";
  for (int s = 0; s < 200; ++s) {
    exact.step();
    adaptive_engine.step();
  }
  expect_same_motion(exact.particles(), adaptive_engine.particles());
}

// The same run on one thread and on two, bit for bit, and after a save and load half-way.
TEST(AdaptiveActivity, IsTheSameOnAnyThreadCountAndAfterAResume) {
  const ActivitySettings a = adaptive(0.05);
  omp_set_num_threads(1);
  Engine one = resting_lattice_hit(true, a);
  one.run(3000);
  omp_set_num_threads(2);
  Engine two = resting_lattice_hit(true, a);
  two.run(1500);
  EXPECT_GT(two.frozen_count(), 0u);
  std::stringstream state;
  two.save(state);
  Engine resumed = Engine::load(state);
  resumed.run(1500);
  omp_set_num_threads(omp_get_num_procs());
  EXPECT_GT(one.frozen_count(), 0u);
  EXPECT_EQ(one.frozen_count(), resumed.frozen_count());
  EXPECT_EQ(one.classifications(), resumed.classifications());
  EXPECT_EQ(one.wake_rounds(), resumed.wake_rounds());
  expect_same_motion(one.particles(), resumed.particles());
}

// Grains slowed by the wave freeze right behind it (a quiet speed of a fifth of the projectile's,
// a classification every step): one process drifting the grains inside the pair pass or before
// it (as ranks do) decides the same, and so does a state saved and loaded half-way (its drift
// bounds tell its first step which way the lists fit).
TEST(AdaptiveActivity, TheDriftInsideThePairPassOrBeforeItAndAResumeGiveTheSameBits) {
  const ActivitySettings a = adaptive(0.3, 1, 1);
  Engine inside = resting_lattice_hit(true, a);
  inside.run(1500);
  std::stringstream state;
  inside.save(state);
  inside.run(1500);
  EXPECT_GT(inside.drifts_in_pair_pass(), 1500u);
  Engine before = resting_lattice_hit(true, a);
  before.allow_drift_in_pair_pass(false);
  before.run(1500);
  before.run(1500);
  EXPECT_EQ(before.drifts_in_pair_pass(), 0u);
  Engine resumed = Engine::load(state);
  resumed.run(1500);
  for (const Engine* other : {&before, &resumed}) {
    EXPECT_GT(inside.frozen_count(), 0u);
    EXPECT_EQ(other->frozen_count(), inside.frozen_count());
    EXPECT_EQ(other->classifications(), inside.classifications());
    expect_same_motion(inside.particles(), other->particles());
  }
}

// Frozen regions skip whole dormant blocks: blocks cut otherwise give the same bits.
TEST(AdaptiveActivity, WhereTheForceBlocksAreCutChangesNoBit) {
  const ActivitySettings a = adaptive(0.05);
  Engine standard = resting_lattice_hit(true, a);
  standard.run(2000);
  Engine small = resting_lattice_hit(true, a);
  small.set_grains_per_block(64);
  small.rebuild_neighbors();
  EXPECT_GT(small.force_block_count(), standard.force_block_count());
  small.run(2000);
  EXPECT_GT(small.frozen_count(), 0u);
  EXPECT_EQ(small.frozen_count(), standard.frozen_count());
  expect_same_motion(standard.particles(), small.particles());
}

// Back to exact mode every frozen grain wakes, at rest.
TEST(AdaptiveActivity, BackToExactWakesEveryGrain) {
  Engine engine = resting_lattice_hit(true, adaptive(0.05));
  engine.run(500);
  ASSERT_GT(engine.frozen_count(), 0u);
  engine.set_activity({});
  EXPECT_EQ(engine.frozen_count(), 0u);
  engine.run(10);
  EXPECT_EQ(engine.frozen_count(), 0u);
}

// A change of gravity wakes every frozen grain, and the next step's drift, when it runs on its
// own before the grains are classified again (the lists may not fit it: a skin of a nanometre),
// moves each of them: the blocks it skipped whole as dormant are dormant no more. A lattice four
// times as wide has blocks away from the projectile that are.
TEST(AdaptiveActivity, TheStepAfterAChangeOfGravityDriftsEveryWokenGrain) {
  Engine engine = resting_lattice_hit(true, adaptive(0.05), 32);
  engine.allow_drift_in_pair_pass(false);
  engine.run(500);
  engine.set_skin(1e-9);
  std::vector<std::pair<std::int64_t, Vec3>> frozen;  // by id: a rebuild may reorder the grains
  for (std::uint32_t k = 0; k < engine.grain_count(); ++k)
    if (engine.frozen(k))
      frozen.emplace_back(engine.particles().id[k], engine.particles().position[k]);
  ASSERT_GT(frozen.size(), 10000u) << "the lattice away from the projectile should be frozen";
  engine.set_gravity(Vec3(0, 0, -9.81));
  engine.run(1);
  int still = 0;
  for (const auto& [id, position] : frozen)
    still += engine.particles().position[engine.index_of(id)] == position;
  EXPECT_EQ(still, 0) << "of " << frozen.size() << " grains frozen before the change";
}

TEST(AdaptiveActivity, RefusesThresholdsThatCannotWork) {
  Engine engine = resting_lattice_hit(true);
  EXPECT_THROW(engine.set_activity(adaptive(0.0)), UserError);
  EXPECT_THROW(engine.set_activity(adaptive(0.01, 2, 0)), UserError);
}

}  // namespace
}  // namespace gdrag::dem
