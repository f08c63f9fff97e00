// Conservation laws and determinism in many-particle systems.
#include <omp.h>

#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "gdrag/dem/force_blocks.hpp"

#include "dem/dem_test_support.hpp"

namespace gdrag {
namespace {

// A gas of `n` spheres on a jittered lattice in a box of six planes, random velocities.
std::string box_gas(int per_side, double restitution, double friction, double dt,
                    double box_walls = true, const Vec3& gravity = Vec3::Zero()) {
  const double r = 1e-3, spacing = 2.6e-3;
  const double size = per_side * spacing;
  std::string text = test::simulation_toml(dt, 1.0, gravity) +
                     test::material_toml({"m", 1e7, 0.3, 1000, restitution, friction});
  if (box_walls) {
    const char* normals[] = {"[1,0,0]", "[-1,0,0]", "[0,1,0]", "[0,-1,0]", "[0,0,1]", "[0,0,-1]"};
    for (int w = 0; w < 6; ++w) {
      const double at = (w % 2 == 0) ? 0.0 : size;
      const int axis = w / 2;
      Vec3 point = Vec3::Zero();
      point[axis] = at;
      text += fmt::format(
          "[[walls]]\ntype = \"plane\"\npoint = [{}, {}, {}]\nnormal = {}\nmaterial = \"m\"\n",
          point.x(), point.y(), point.z(), normals[w]);
    }
  }
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> jitter(-0.2e-3, 0.2e-3), speed(-0.5, 0.5);
  for (int i = 0; i < per_side; ++i)
    for (int j = 0; j < per_side; ++j)
      for (int k = 0; k < per_side; ++k) {
        const Vec3 x =
            Vec3(i + 0.5, j + 0.5, k + 0.5) * spacing + Vec3(jitter(rng), jitter(rng), jitter(rng));
        const Vec3 v(speed(rng), speed(rng), speed(rng));
        const Vec3 w(1000 * speed(rng), 1000 * speed(rng), 1000 * speed(rng));
        text += test::particle_toml(x, v, w, r, "m");
      }
  return text;
}

// Elastic and frictionless: velocity Verlet keeps the total energy (kinetic + Hertz springs).
// 1e-6 over 1e5 steps is the bar; at dt = t_R/50 the symplectic integrator's error is
// bounded oscillation far below it.
TEST(Conservation, EnergyElasticFrictionlessBox) {
  dem::Engine engine = test::engine_from_toml(box_gas(6, 1.0, 0.0, 1e-7));
  engine.step();
  const double e0 = engine.energy().total();
  engine.run(100000);
  const double e1 = engine.energy().total();
  EXPECT_LT(std::abs(e1 - e0) / e0, 1e-6) << "E0 = " << e0 << ", E1 = " << e1;
  EXPECT_GT(engine.neighbor_stats().rebuilds, 1u)
      << "the gas should have needed new neighbor lists";
}

// Without walls or gravity, dissipative frictional collisions keep linear and angular momentum.
TEST(Conservation, MomentumWithFrictionAndDamping) {
  dem::Engine engine = test::engine_from_toml(box_gas(6, 0.5, 0.5, 5e-7, false));
  auto angular_momentum = [&] {
    const dem::ParticleStore& p = engine.particles();
    Vec3 total = Vec3::Zero();
    for (std::size_t k = 0; k < p.size(); ++k)
      total +=
          p.mass[k] * p.position[k].cross(p.velocity[k]) + p.angular_velocity[k] / p.inv_inertia[k];
    return total;
  };
  const Vec3 p0 = engine.momentum();
  const Vec3 l0 = angular_momentum();
  const double e0 = engine.energy().total();
  engine.run(20000);
  EXPECT_LT(engine.energy().total(), e0) << "collisions should have dissipated energy";
  // Round-off only: the scales are Σ m|v| ≈ 216 × 4.2e-6 kg × 0.5 m/s and, about the origin,
  // Σ m|x||v| with |x| ≈ 0.01 m.
  const double scale = 216 * 4.2e-6 * 0.5;
  EXPECT_LT((engine.momentum() - p0).norm(), 1e-12 * scale);
  EXPECT_LT((angular_momentum() - l0).norm(), 1e-12 * scale * 0.01);
}

// Forces are evaluated per pair and gathered in a fixed order: one or two threads give the same
// bits. The system is large enough (3375 grains) that every loop runs in parallel.
TEST(Determinism, OneAndTwoThreadsAgree) {
  const std::string config = box_gas(15, 0.4, 0.5, 5e-7, true, Vec3(0, 0, -9.81));
  auto run_with = [&](int threads) {
    omp_set_num_threads(threads);
    dem::Engine engine = test::engine_from_toml(config);
    engine.run(1500);
    return engine.particles();
  };
  const dem::ParticleStore one = run_with(1);
  const dem::ParticleStore two = run_with(2);
  omp_set_num_threads(omp_get_num_procs());
  ASSERT_EQ(one.size(), two.size());
  for (std::size_t k = 0; k < one.size(); ++k) {
    ASSERT_EQ(one.id[k], two.id[k]);
    ASSERT_EQ(one.position[k], two.position[k]) << "particle " << one.id[k];
    ASSERT_EQ(one.angular_velocity[k], two.angular_velocity[k]) << "particle " << one.id[k];
  }
}

// Each grain sums its pair shares in the order of its partners, whatever block holds them: blocks
// of about 64 grains, of 1024 (3 of them) and one block of all give the same bits, on one thread
// and on two. A split of the grains over processes that keeps that order needs no more.
TEST(Determinism, WhereTheForceBlocksAreCutChangesNoBit) {
  const std::string config = box_gas(15, 0.4, 0.5, 5e-7, true, Vec3(0, 0, -9.81));
  auto run_with = [&](std::uint32_t grains_per_block, int threads) {
    omp_set_num_threads(threads);
    dem::Engine engine = test::engine_from_toml(config);
    engine.set_grains_per_block(grains_per_block);
    engine.rebuild_neighbors();
    // The cuts asked for: a block reaches at least as far as the partners of the one before.
    const std::uint32_t blocks = engine.force_block_count();
    if (grains_per_block == 64) {
      EXPECT_GT(blocks, 20u);
    } else if (grains_per_block == dem::ForceBlocks::kGrainsPerBlock) {
      EXPECT_EQ(blocks, 3u);
    } else {
      EXPECT_EQ(blocks, 1u);
    }
    engine.run(1500);
    std::stringstream state;
    engine.save(state);
    return state.str();
  };
  const std::string standard = run_with(dem::ForceBlocks::kGrainsPerBlock, 2);
  for (const auto& [grains, threads] :
       {std::pair<std::uint32_t, int>{64, 2}, {64, 1}, {100000, 1}, {100000, 2}})
    EXPECT_TRUE(run_with(grains, threads) == standard)
        << grains << " grains per block on " << threads << " threads";
  omp_set_num_threads(omp_get_num_procs());
}

// The measured work that a spread engine cuts its slabs by: each block's time since the last
// split, shared evenly by its grains, and forgotten at the next split.
TEST(ForceBlocksTest, EachGrainCarriesItsBlocksTimeUntilTheNextSplit) {
  dem::GrainPairList pairs;
  pairs.row_start.assign(301, 0);  // 300 grains without pairs
  dem::ForceBlocks blocks;
  blocks.set_grains_per_block(100);
  blocks.split(pairs, 300);
  ASSERT_EQ(blocks.count(), 3u);
  EXPECT_EQ(blocks.grain_seconds(300), std::vector<double>(300, 0.0));
  blocks.add_seconds(1, 2.0);
  blocks.add_seconds(1, 1.0);
  const std::vector<double> seconds = blocks.grain_seconds(300);
  for (std::uint32_t k = 0; k < 300; ++k)
    EXPECT_DOUBLE_EQ(seconds[k],
                     blocks.block_of(k) == 1 ? 3.0 / (blocks.end(1) - blocks.begin(1)) : 0.0)
        << k;
  blocks.balance(1, 1, pairs, dem::GrainActivity{});  // a balance keeps them
  EXPECT_EQ(blocks.grain_seconds(300), seconds);
  blocks.split(pairs, 300);
  EXPECT_EQ(blocks.grain_seconds(300), std::vector<double>(300, 0.0));
}

}  // namespace
}  // namespace gdrag
