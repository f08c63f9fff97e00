// Saving and loading the engine's state: a loaded engine continues bit-identically.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dem/dem_test_support.hpp"
#include "gdrag/core/error.hpp"

namespace gdrag {
namespace {

std::string grains_and_projectile() {
  std::string text =
      test::simulation_toml(2e-6, 1.0, Vec3(0, 0, -9.81)) +
      test::material_toml({"grain", 5e6, 0.3, 117, 0.4, 0.5}) + test::floor_toml("grain") +
      "[[walls]]\ntype = \"cylinder\"\npoint = [0, 0, 0]\nradius = 0.02\nmaterial = \"grain\"\n";
  for (int k = 0; k < 4; ++k)
    for (int j = -4; j <= 4; ++j)
      for (int i = -4; i <= 4; ++i) {
        if (std::hypot(i, j) * 3.9e-3 > 0.02 - 2.5e-3) continue;
        text += test::particle_toml(Vec3(i * 3.9e-3 + 1e-4 * k, j * 3.9e-3, (k + 0.6) * 3.9e-3),
                                    Vec3::Zero(), Vec3::Zero(), 1.7e-3, "grain");
      }
  return text +
         test::particle_toml(Vec3(0, 0, 0.04), Vec3(0, 0, -1.5), Vec3(0, 20, 0), 0.016, "grain");
}

TEST(EngineState, LoadedEngineContinuesBitIdentically) {
  dem::Engine uninterrupted = test::engine_from_toml(grains_and_projectile());
  uninterrupted.run(4000);
  std::stringstream state;
  uninterrupted.save(state);
  uninterrupted.run(3000);
  dem::Engine resumed = dem::Engine::load(state);
  EXPECT_EQ(resumed.steps_done(), 4000u);
  resumed.run(3000);
  ASSERT_EQ(resumed.particles().size(), uninterrupted.particles().size());
  EXPECT_GT(uninterrupted.contact_count(), 50u);
  for (std::size_t k = 0; k < resumed.particles().size(); ++k) {
    ASSERT_EQ(resumed.particles().position[k], uninterrupted.particles().position[k]) << k;
    ASSERT_EQ(resumed.particles().angular_velocity[k],
              uninterrupted.particles().angular_velocity[k])
        << k;
  }
  EXPECT_EQ(resumed.time(), uninterrupted.time());
}

// An engine saved before its first step (no lists built yet) loads and runs as the original.
TEST(EngineState, ANeverSteppedEngineLoadsAndRunsAsTheOriginal) {
  dem::Engine original = test::engine_from_toml(grains_and_projectile());
  std::stringstream state;
  original.save(state);
  dem::Engine loaded = dem::Engine::load(state);
  original.run(500);
  loaded.run(500);
  test::expect_same_motion(original.particles(), loaded.particles());
}

TEST(EngineState, DamagedOrForeignDataIsRefused) {
  dem::Engine engine = test::engine_from_toml(grains_and_projectile());
  engine.run(10);
  std::stringstream state;
  engine.save(state);
  const std::string bytes = state.str();
  std::stringstream truncated(bytes.substr(0, bytes.size() / 2));
  EXPECT_THROW((void)dem::Engine::load(truncated), UserError);
  std::stringstream foreign("P6\n640 480\n255\n....");
  try {
    (void)dem::Engine::load(foreign);
    FAIL();
  } catch (const UserError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("not a gdrag engine state"));
  }
  std::string scrambled = bytes;
  for (std::size_t k = 200; k < 260; ++k) scrambled[k] = static_cast<char>(0xff);
  std::stringstream damaged(scrambled);
  EXPECT_THROW((void)dem::Engine::load(damaged), UserError);
}

// The per-block wall pass and the rebuild's history look-up rely on each wall list being sorted
// by grain: a state whose list is not is refused. Three grains just above the floor are its wall
// list, {0, 1, 2}; the last such run of bytes in the state is that list (the cell grid's order,
// the same numbers, comes earlier), and two of its entries are swapped.
TEST(EngineState, UnsortedWallListIsRefused) {
  std::string text = test::simulation_toml(1e-6, 1.0, Vec3(0, 0, -9.81)) +
                     test::material_toml({"grain", 5e6, 0.3, 117, 0.4, 0.5}) +
                     test::floor_toml("grain");
  for (int i = 0; i < 3; ++i)
    text += test::particle_toml(Vec3(i * 5e-3, 0, 1.71e-3), Vec3::Zero(), Vec3::Zero(), 1.7e-3,
                                "grain");
  dem::Engine engine = test::engine_from_toml(text);
  engine.run(2);
  std::stringstream state;
  engine.save(state);
  std::string bytes = state.str();
  std::string list(sizeof(std::uint64_t) + 3 * sizeof(std::uint32_t), '\0');
  const std::uint64_t count = 3;
  std::memcpy(list.data(), &count, sizeof count);
  for (std::uint32_t k = 0; k < 3; ++k)
    std::memcpy(list.data() + sizeof count + k * sizeof k, &k, sizeof k);
  const std::size_t at = bytes.rfind(list);
  ASSERT_NE(at, std::string::npos) << "the wall list {0, 1, 2} should be in the state";
  std::stringstream intact(bytes);
  EXPECT_NO_THROW((void)dem::Engine::load(intact));
  std::swap_ranges(bytes.begin() + at + 8, bytes.begin() + at + 12, bytes.begin() + at + 12);
  std::stringstream reordered(bytes);
  try {
    (void)dem::Engine::load(reordered);
    FAIL() << "a wall list out of order should be refused";
  } catch (const UserError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("wall list order"));
  }
}

}  // namespace
}  // namespace gdrag
