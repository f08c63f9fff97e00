// The engine spread over MPI ranks gives the bits of one process. Run under mpirun with any
// number of ranks (ctest runs 1, 2 and 3, oversubscribed): every rank builds the same engine,
// steps one copy on its own (the reference) and one spread over all ranks, and rank 0 compares
// every grain's state, bit for bit. Collectives run on every rank whatever a check finds, so a
// failing check never leaves a rank waiting.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <optional>
#include <random>

#include "dem/dem_test_support.hpp"
#include "gdrag/dem/engine.hpp"
#include "gdrag/parallel/communicator.hpp"

namespace gdrag {
namespace {

using parallel::Communicator;

// A column of grains falling in a box onto its floor: contacts with friction and rolling
// friction form while the grains cross the slabs, which are cut across z (the box's long axis).
std::string falling_column(int nx, int nz, double rolling_friction) {
  const double r = 1e-3, spacing = 2.3e-3;
  const double width = nx * spacing;
  std::string text = fmt::format(
      "[simulation]\ndt = 2e-7\nduration = 1\nrolling_model = \"{}\"\n"
      "[gravity]\nvector = [0, 0, -9.81]\n",
      rolling_friction > 0 ? "epsd" : "none");
  text += test::material_toml({"m", 1e7, 0.3, 1000, 0.5, 0.5});
  text += fmt::format("rolling_friction = {}\n", rolling_friction);
  const char* normals[] = {"[1,0,0]", "[-1,0,0]", "[0,1,0]", "[0,-1,0]", "[0,0,1]"};
  for (int w = 0; w < 5; ++w) {
    Vec3 point = Vec3::Zero();
    point[w / 2] = (w % 2 == 0) ? 0.0 : width;
    text += fmt::format(
        "[[walls]]\ntype = \"plane\"\npoint = [{}, {}, {}]\nnormal = {}\nmaterial = \"m\"\n",
        point.x(), point.y(), point.z(), normals[w]);
  }
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> jitter(-0.1e-3, 0.1e-3), speed(-0.3, 0.3);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < nx; ++j)
      for (int i = 0; i < nx; ++i) {
        const Vec3 x =
            Vec3(i + 0.5, j + 0.5, k + 0.5) * spacing + Vec3(jitter(rng), jitter(rng), jitter(rng));
        // Faster low in the column: the grains pile onto each other while they fall.
        const Vec3 v(speed(rng), speed(rng), speed(rng) - 2.0 * (nz - k) / nz);
        text += test::particle_toml(x, v, Vec3(500 * speed(rng), 500 * speed(rng), 0), r, "m");
      }
  return text;
}

// Two projectiles five grain radii wide falling at 2 m/s onto a bed wider than deep (its layers
// closing up at 5 cm/s each): the grid's slowest axis is y, and the slabs' boundaries on 2 and 3
// ranks (at 1/2 and 1/3 of the width) run under one of them, so its contacts span ranks.
std::string projectile_onto_bed() {
  const double r = 1e-3, spacing = 2.05e-3;
  const int nx = 24, nz = 5;
  const double width = nx * spacing;
  std::string text =
      "[simulation]\ndt = 2e-7\nduration = 1\nrolling_model = \"epsd\"\n"
      "[gravity]\nvector = [0, 0, -9.81]\n";
  text += test::material_toml({"m", 1e7, 0.3, 1000, 0.5, 0.5});
  text += "rolling_friction = 0.1\n";
  text += test::floor_toml("m");
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> jitter(-0.02e-3, 0.02e-3);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < nx; ++j)
      for (int i = 0; i < nx; ++i)
        text += test::particle_toml(
            Vec3(i + 0.5, j + 0.5, k + 0.5) * spacing + Vec3(jitter(rng), jitter(rng), 0),
            Vec3(0, 0, -0.05 * (k + 1)), Vec3::Zero(), r, "m");  // the layers close up
  // On the 2-rank boundary and on one of the 3-rank ones, whichever of x and y is slowest.
  const double radius = 5e-3, above = nz * spacing + radius + 0.2e-3;
  text += test::particle_toml(Vec3(width / 2, width / 2, above), Vec3(0, 0.1, -2.0), Vec3(0, 0, 30),
                              radius, "m");
  text += test::particle_toml(Vec3(width / 3, 2 * width / 3, above), Vec3(0, -0.1, -2.0),
                              Vec3(20, 0, 0), radius, "m");
  return text;
}

// Every grain's state, bit for bit, by id (both stores in the global order).
void expect_same_grains(const dem::ParticleStore& one, const dem::ParticleStore& spread) {
  ASSERT_EQ(one.size(), spread.size());
  std::size_t differ = 0;
  for (std::size_t k = 0; k < one.size(); ++k) {
    const bool same = one.id[k] == spread.id[k] && one.position[k] == spread.position[k] &&
                      one.velocity[k] == spread.velocity[k] &&
                      one.angular_velocity[k] == spread.angular_velocity[k] &&
                      one.force[k] == spread.force[k] && one.torque[k] == spread.torque[k];
    if (!same && differ++ < 3)
      ADD_FAILURE() << "grain " << k << " (id " << one.id[k] << " vs " << spread.id[k]
                    << ") differs: x " << one.position[k].transpose() << " vs "
                    << spread.position[k].transpose();
  }
  EXPECT_EQ(differ, 0u) << "grains of " << one.size() << " differ";
}

std::string saved(const dem::Engine& engine) {
  std::string bytes;
  engine.save_to(bytes);
  return bytes;
}

// The spread engine against one process: the grains, the contacts, the energy and the saved
// state (which rank 0 assembles into one process's bytes).
void expect_same_engines(const dem::Engine& one, const dem::Engine& spread) {
  const Communicator& world = Communicator::world();
  const dem::ParticleStore gathered = spread.gather_particles();
  const std::size_t contacts = spread.contact_count();
  const dem::EnergyReport energy = spread.energy();
  const std::optional<dem::Engine> whole =
      world.distributed() ? spread.assembled() : std::optional<dem::Engine>(spread);
  const std::uint64_t ghosts = spread.grain_count() - (spread.owned_end() - spread.owned_begin());
  const std::uint64_t all_ghosts = world.sum(ghosts);
  if (!world.root()) return;
  if (world.distributed()) {
    EXPECT_GT(all_ghosts, 0u);
  }
  EXPECT_EQ(spread.neighbor_stats().rebuilds, one.neighbor_stats().rebuilds);
  EXPECT_EQ(contacts, one.contact_count());
  const dem::EnergyReport e1 = one.energy();
  EXPECT_EQ(std::memcmp(&energy, &e1, sizeof energy), 0)
      << "kinetic " << energy.translational << " vs " << e1.translational;
  expect_same_grains(one.particles(), gathered);
  ASSERT_TRUE(whole.has_value());
  EXPECT_TRUE(saved(*whole) == saved(one)) << "the assembled state differs from one process's";
}

struct Runs {
  dem::Engine one, spread;
};

Runs compare_runs(const std::string& config, std::uint64_t steps) {
  dem::Engine one = test::engine_from_toml(config);
  one.run(steps);
  EXPECT_GT(one.neighbor_stats().rebuilds, 3u) << "the grains should have moved across cells";
  EXPECT_GT(one.contact_count(), one.grain_count() / 4) << "the grains should touch";
  dem::Engine spread = test::engine_from_toml(config);
  spread.distribute(Communicator::world());
  // In pieces, as the commands run it: a run's end closes the grains' kicks.
  spread.run(steps / 3);
  spread.run(steps - steps / 3);
  expect_same_engines(one, spread);
  return {std::move(one), std::move(spread)};
}

TEST(Decomposition, AFallingColumnWithFrictionGivesTheBitsOfOneProcess) {
  compare_runs(falling_column(8, 40, 0.0), 8000);
}

TEST(Decomposition, RollingFrictionHistoryTravelsWithItsGrains) {
  compare_runs(falling_column(6, 30, 0.1), 8000);
}

TEST(Decomposition, ProjectilesWhoseContactsSpanRanksGiveTheBitsOfOneProcess) {
  const Runs runs = compare_runs(projectile_onto_bed(), 8000);
  const std::size_t first = runs.one.grain_count();
  ASSERT_EQ(runs.one.particles().size(), first + 2) << "projectiles are large particles";
  // The ranks that own a grain touching one projectile at the end: rank 0 has every contact,
  // each rank looks for its own grains among them.
  const std::vector<dem::ContactRecord> contacts = runs.spread.contacts();
  std::uint64_t most_ranks = 0;
  for (std::size_t projectile : {first, first + 1}) {
    EXPECT_GT(runs.one.particles().velocity[projectile].z(), -1.9) << "the bed should slow it";
    const std::int64_t id = runs.one.particles().id[projectile];
    std::vector<std::int64_t> touching;
    for (const dem::ContactRecord& c : contacts)
      if (c.i == id || c.j == id) touching.push_back(c.i == id ? c.j : c.i);
    std::string bytes(reinterpret_cast<const char*>(touching.data()),
                      touching.size() * sizeof(std::int64_t));
    bytes = Communicator::world().broadcast(std::move(bytes));
    touching.resize(bytes.size() / sizeof(std::int64_t));
    std::memcpy(touching.data(), bytes.data(), bytes.size());
    bool mine = false;
    for (std::uint32_t k = runs.spread.owned_begin(); k < runs.spread.owned_end(); ++k)
      mine |= std::find(touching.begin(), touching.end(), runs.spread.particles().id[k]) !=
              touching.end();
    most_ranks = std::max(most_ranks, Communicator::world().sum(std::uint64_t{mine}));
  }
  if (Communicator::world().distributed()) {
    EXPECT_GE(most_ranks, 2u);
  }
}

// A state saved by one process (or assembled from ranks: the same bytes), loaded on every rank
// and spread as its last rebuild left it, goes on as one process does.
void continue_spread(const std::string& config, std::uint64_t before, std::uint64_t after) {
  dem::Engine one = test::engine_from_toml(config);
  one.run(before);
  const std::string state = saved(one);
  one.run(after);
  dem::Engine spread = dem::Engine::load_from(state);
  spread.distribute(Communicator::world());
  spread.run(after);
  expect_same_engines(one, spread);
}

TEST(Decomposition, AStateSavedMidRunGoesOnSpreadOverTheRanks) {
  continue_spread(falling_column(8, 40, 0.1), 3001, 4000);
}

TEST(Decomposition, AStateWithProjectilesInContactGoesOnSpreadOverTheRanks) {
  continue_spread(projectile_onto_bed(), 5003, 3000);
}

dem::ActivitySettings adaptive(double quiet_speed, std::uint32_t buffer_layers,
                               std::uint32_t interval) {
  dem::ActivitySettings a;
  a.mode = dem::ActivityMode::adaptive;
  a.quiet_speed = quiet_speed;
  a.buffer_layers = buffer_layers;
  a.interval = interval;
  return a;
}

// Adaptive activity over ranks: a projectile at 1.5 m/s into a resting lattice at g = 0 (the
// lattice freezes; the slabs' boundaries run under the projectile). With a quiet speed of 0.3
// m/s and a classification every step, grains slowed by the wave freeze right behind it, in
// contact with moving ones; with 5 cm/s or one below any motion and no classification after the
// first, every wake comes from the frontier's check, and the searches around it cross the
// boundaries. Each goes on from a state saved mid-run with frozen grains, spread as its last
// rebuild left it.
TEST(Decomposition, AdaptiveActivityFreezesAndWakesGrainsAsOneProcess) {
  const Communicator& world = Communicator::world();
  for (const dem::ActivitySettings& a :
       {adaptive(0.3, 1, 1), adaptive(0.05, 1, 1'000'000), adaptive(1e-12, 1, 1'000'000)}) {
    SCOPED_TRACE(a.quiet_speed);
    dem::Engine one = test::resting_lattice_hit(true, a);
    dem::Engine spread = test::resting_lattice_hit(true, a);
    spread.distribute(world);
    // In the same pieces: a run's first step checks the quiet speed after the closing kick of
    // the run before (docs/engine.md), so adaptive bits depend on where the runs end.
    one.run(1500);
    const std::string state = saved(one);
    spread.run(1500);
    const std::size_t frozen = spread.frozen_count();
    one.run(1500);
    spread.run(1500);
    expect_same_engines(one, spread);
    EXPECT_EQ(spread.frozen_count(), one.frozen_count());
    EXPECT_EQ(spread.wake_rounds(), one.wake_rounds());
    EXPECT_EQ(spread.classifications(), one.classifications());
    EXPECT_GT(frozen, 1000u) << "half-way, most of the lattice should be frozen";
    // The wave wakes grains at the classifications, or without them from the frontier.
    const bool periodic = a.interval < 1000;
    EXPECT_GT(periodic ? one.classifications() : one.wake_rounds(), 10u);
    dem::Engine resumed = dem::Engine::load_from(state);
    resumed.distribute(world);
    resumed.run(1500);
    expect_same_engines(one, resumed);
  }
}

TEST(Decomposition, CutPlanesSharesTheGrainsAndLeavesSlabsEmptyOnlyWhenPlanesRunOut) {
  const std::vector<std::int64_t> even = dem::cut_planes({10, 10, 10, 10}, 2);
  EXPECT_EQ(even, (std::vector<std::int64_t>{0, 2, 4}));
  const std::vector<std::int64_t> skewed = dem::cut_planes({1, 1, 1, 30}, 2);
  EXPECT_EQ(skewed, (std::vector<std::int64_t>{0, 3, 4}));
  const std::vector<std::int64_t> empty_first = dem::cut_planes({0, 0, 4, 4}, 2);
  EXPECT_EQ(empty_first, (std::vector<std::int64_t>{0, 3, 4}));
  const std::vector<std::int64_t> few = dem::cut_planes({5, 5}, 3);
  EXPECT_EQ(few.front(), 0);
  EXPECT_EQ(few.back(), 2);
  EXPECT_TRUE(std::is_sorted(few.begin(), few.end()));
}

}  // namespace
}  // namespace gdrag

int main(int argc, char** argv) {
  const gdrag::parallel::Session mpi(argc, argv);
  ::testing::InitGoogleTest(&argc, argv);
  // One rank's report is enough: the others say only what fails there.
  if (!gdrag::parallel::Communicator::world().root())
    delete ::testing::UnitTest::GetInstance()->listeners().Release(
        ::testing::UnitTest::GetInstance()->listeners().default_result_printer());
  return RUN_ALL_TESTS();
}
