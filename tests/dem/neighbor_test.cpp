// The neighbor search must never miss a contact, also with a large particle among grains.
#include <omp.h>

#include <random>

#include <gtest/gtest.h>

#include "dem/dem_test_support.hpp"
#include "gdrag/dem/engine.hpp"

namespace gdrag {
namespace {

// A projectile 10× a grain ploughing through a loose packing of grains in a cylinder.
std::string projectile_in_grains(double skin, double large_skin) {
  std::string text = test::simulation_toml(2e-6, 1.0, Vec3(0, 0, -9.81)) +
                     test::material_toml({"grain", 5e6, 0.3, 117, 0.4, 0.5}) +
                     test::material_toml({"shell", 5e6, 0.3, 900, 0.4, 0.5});
  text +=
      "[[walls]]\ntype = \"cylinder\"\npoint = [0, 0, 0]\nradius = 0.03\nmaterial = \"grain\"\n";
  text += test::floor_toml("grain");
  text += fmt::format("[neighbor]\nskin = {}\nlarge_skin = {}\nsort = false\n", skin, large_skin);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> jitter(-0.1e-3, 0.1e-3), radius(1.6e-3, 1.8e-3);
  const double spacing = 3.9e-3;
  for (int k = 0; k < 8; ++k)
    for (int j = -7; j <= 7; ++j)
      for (int i = -7; i <= 7; ++i) {
        const Vec3 x(i * spacing + jitter(rng), j * spacing + jitter(rng),
                     (k + 0.6) * spacing + jitter(rng));
        if (std::hypot(x.x(), x.y()) > 0.03 - 2e-3) continue;
        text += test::particle_toml(x, Vec3::Zero(), Vec3::Zero(), radius(rng), "grain");
      }
  text +=
      test::particle_toml(Vec3(0.002, 0, 0.05), Vec3(0, 0, -2.0), Vec3(0, 0, 50), 0.016, "shell");
  return text;
}

// With sorting off, the pair order does not depend on the skin, so a run whose lists hold every
// pair within 5 mm (a reference that cannot miss a contact within a rebuild interval) and a run
// with a thin skin must agree bit for bit.
TEST(NeighborSearch, ThinSkinMissesNoContact) {
  dem::Engine reference = test::engine_from_toml(projectile_in_grains(5e-3, 8e-3));
  dem::Engine thin = test::engine_from_toml(projectile_in_grains(5e-5, 2e-4));
  reference.run(6000);
  thin.run(6000);
  EXPECT_GT(thin.neighbor_stats().rebuilds, reference.neighbor_stats().rebuilds);
  EXPECT_GT(thin.neighbor_stats().large_refreshes, 10u);
  const dem::ParticleStore& a = reference.particles();
  const dem::ParticleStore& b = thin.particles();
  const std::size_t projectile = thin.index_of(static_cast<std::int64_t>(b.size()) - 1);
  EXPECT_LT(b.position[projectile].z(), 0.05 - 0.01)
      << "the projectile should have entered the grains";
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a.id[k], b.id[k]);
    ASSERT_EQ(a.position[k], b.position[k]) << "particle " << a.id[k];
    ASSERT_EQ(a.velocity[k], b.velocity[k]) << "particle " << a.id[k];
  }
}

// Sorting grains by cell changes only the summation order: the same physics to round-off.
TEST(NeighborSearch, SortingKeepsThePhysics) {
  std::string sorted_config = projectile_in_grains(2e-4, 4e-4);
  const std::string unsorted_config = sorted_config;
  sorted_config.replace(sorted_config.find("sort = false"), 12, "sort = true ");
  dem::Engine sorted = test::engine_from_toml(sorted_config);
  dem::Engine unsorted = test::engine_from_toml(unsorted_config);
  sorted.run(3000);
  unsorted.run(3000);
  for (std::size_t k = 0; k < unsorted.particles().size(); ++k) {
    const std::int64_t id = unsorted.particles().id[k];
    const Vec3 a = unsorted.particles().position[k];
    const Vec3 b = sorted.particles().position[sorted.index_of(id)];
    // Chaotic growth of round-off over 3000 steps stays far below a micrometre.
    EXPECT_LT((a - b).norm(), 1e-9) << "particle " << id;
  }
}

// The list holds exactly the pairs within r_i + r_j + skin, counted by brute force: sorted by
// cell (the half stencil scanned as runs of grains) and unsorted (all 27 cells), on one thread
// and two, in boxes whose longest side (the grid's slowest axis) is z, x or y. Every edge and
// corner of the grid is visited; grains may overlap, as only the list is looked at (built
// before any step, and no grain moves far enough in it for another).
TEST(NeighborSearch, ListHoldsExactlyThePairsWithinReach) {
  const double skin = 0.5e-3;
  const dem::Material epp{"epp", 117, 5e6, 0.3, 0.4, 0.5, 0.0};
  for (const Vec3& box :
       {Vec3(0.03, 0.03, 0.05), Vec3(0.06, 0.03, 0.025), Vec3(0.025, 0.06, 0.03)}) {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> unit(0.0, 1.0), radius(1.6e-3, 1.8e-3);
    dem::ParticleStore grains;
    for (std::int64_t id = 0; id < 3000; ++id)
      grains.add(box.cwiseProduct(Vec3(unit(rng), unit(rng), unit(rng))), Vec3::Zero(),
                 Vec3::Zero(), radius(rng), 117, 0, id);
    std::size_t expected = 0;
    for (std::size_t i = 0; i < grains.size(); ++i)
      for (std::size_t j = i + 1; j < grains.size(); ++j) {
        const double reach = grains.radius[i] + grains.radius[j] + skin;
        expected += (grains.position[i] - grains.position[j]).squaredNorm() < reach * reach;
      }
    ASSERT_GT(expected, 10000u);
    for (const bool sorted : {true, false})
      for (const int threads : {1, 2}) {
        omp_set_num_threads(threads);
        dem::EngineSettings settings;
        settings.dt = 1e-7;
        settings.skin = skin;
        settings.sort_particles = sorted;
        dem::Engine engine(grains, {}, dem::MaterialTable({epp}, std::vector<dem::PairOverride>{}),
                           settings);
        engine.run(1);
        EXPECT_EQ(engine.neighbor_stats().rebuilds, 1u);
        EXPECT_EQ(engine.neighbor_stats().pairs, expected)
            << "box " << box.transpose() << (sorted ? ", sorted, " : ", unsorted, ") << threads
            << " threads";
      }
  }
}

}  // namespace
}  // namespace gdrag
