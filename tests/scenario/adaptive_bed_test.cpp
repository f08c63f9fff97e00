// Adaptive activity on a prepared bed: a bed at rest under its weight freezes and stays as it
// is; an impact switches to it at launch, with a quiet speed that follows a slow launch, and
// reports it; its keys are checked.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gdrag/core/error.hpp"

#include "gdrag/scenario/checkpoint.hpp"
#include "scenario/impact_test_support.hpp"

namespace gdrag::scenario {
namespace {

struct Drift {
  double largest_displacement = 0.0;  // m
  double kinetic_energy = 0.0;        // J
  int moved = 0;                      // grains displaced by more than 1 µm
};

Drift drift_since(const dem::ParticleStore& start, const dem::Engine& engine) {
  Drift d;
  const dem::ParticleStore& p = engine.particles();
  for (std::size_t k = 0; k < engine.grain_count(); ++k) {
    const std::size_t was = std::find(start.id.begin(), start.id.end(), p.id[k]) - start.id.begin();
    d.largest_displacement =
        std::max(d.largest_displacement, (p.position[k] - start.position[was]).norm());
    d.kinetic_energy += 0.5 * p.mass[k] * p.velocity[k].squaredNorm();
    d.moved += (p.position[k] - start.position[was]).norm() > 1e-6;
  }
  return d;
}

TEST(AdaptiveBed, AQuietBedUnderItsWeightFreezesAndStaysAtRest) {
  const Checkpoint settled = read_checkpoint(test::shared_bed().path("prepared.gdck"));
  ASSERT_LT(settled.engine.settings().gravity.z(), -9.0) << "the shared bed settles at 1 g";
  dem::Engine exact = settled.engine;
  dem::Engine adaptive = settled.engine;
  dem::ActivitySettings a;
  a.mode = dem::ActivityMode::adaptive;
  a.quiet_speed = kDefaultQuietSpeed;
  a.buffer_layers = kDefaultBufferLayers;
  a.interval = kDefaultActivityInterval;
  adaptive.set_activity(a);
  const auto steps = static_cast<std::uint64_t>(0.2 / exact.settings().dt);
  exact.run(steps);
  adaptive.run(steps);
  const Drift e = drift_since(settled.engine.particles(), exact);
  const Drift d = drift_since(settled.engine.particles(), adaptive);
  // The prepared bed is at rest but for a few grains at its surface that still roll (in 0.2 s
  // exact mode moves 196 of its 600 grains by more than 1 µm, one by 3.3 mm; measured). Adaptive
  // mode freezes the rest (587 of 600 measured, 90 % asked) and adds no motion: no more grains
  // move, and the bed holds no more kinetic energy, than in exact mode.
  EXPECT_GE(adaptive.frozen_count(), 9 * adaptive.grain_count() / 10);
  EXPECT_LE(d.moved, e.moved);
  EXPECT_LE(d.kinetic_energy, e.kinetic_energy);
  EXPECT_GT(e.moved, 0) << "exact mode should show the bed's slight motion";
}

std::string with_activity(const std::string& keys) {
  std::string toml = test::small_impact_toml(test::shared_bed_config());
  const std::string seed = "seed = 7";
  return toml.replace(toml.find(seed), seed.size(), seed + "\n" + keys);
}

// The bed is prepared exactly; from the launch on the impact is adaptive, and its summary says
// so, with how much of the bed was frozen on average.
TEST(AdaptiveBed, AnImpactTurnsAdaptiveAtLaunchAndReportsIt) {
  test::TempDir dir;
  ImpactRunOptions options;
  options.out_dir = dir.path();
  options.threads = 2;
  options.from_checkpoint = test::shared_bed().path("relaxed.gdck");
  const ImpactRunResult r = run_impact(
      test::impact_spec_from(with_activity("activity = \"adaptive\"\nactivity_quiet_speed = 0.01")),
      options);
  ASSERT_TRUE(r.impact.has_value());
  const io::Json& details = r.impact->stage.details;
  EXPECT_EQ(details.at("activity"), "adaptive");
  EXPECT_EQ(details.at("activity_quiet_speed"), 0.01);
  const double frozen = details.at("frozen_fraction").get<double>();
  EXPECT_GT(frozen, 0.0);
  EXPECT_LT(frozen, 1.0);
  EXPECT_GT(details.at("classifications").get<std::uint64_t>(), 0u);
  EXPECT_EQ(test::shared_bed().result.impact->stage.details.at("activity"), "exact");
}

// The quiet speed in force is the config's, or the fraction of the launch speed where that is
// slower (the suite's impact is launched at 1.5 m/s).
TEST(AdaptiveBed, TheQuietSpeedFollowsASlowLaunch) {
  auto quiet_speed_of = [](const std::string& keys) {
    return activity_at_launch(test::impact_spec_from(with_activity(keys))).quiet_speed;
  };
  EXPECT_DOUBLE_EQ(quiet_speed_of("activity_quiet_speed = 0.01\nactivity_quiet_fraction = 0.004"),
                   0.004 * 1.5);
  EXPECT_EQ(quiet_speed_of("activity_quiet_speed = 0.005\nactivity_quiet_fraction = 0.004"), 0.005);
  EXPECT_EQ(quiet_speed_of("activity_quiet_speed = 0.01\nactivity_quiet_fraction = 0"), 0.01);
  EXPECT_EQ(quiet_speed_of("activity_quiet_speed = 0.01"), 0.01)
      << "the default fraction must keep 1 cm/s at 1.5 m/s, where it was measured";
}

TEST(AdaptiveBed, BadActivityKeysAreNamed) {
  auto error_of = [](const std::string& keys) -> std::string {
    try {
      test::impact_spec_from(with_activity(keys));
    } catch (const UserError& e) {
      return e.what();
    }
    return "(accepted)";
  };
  using ::testing::HasSubstr;
  EXPECT_THAT(error_of("activity = \"lazy\""),
              HasSubstr("'simulation.activity': expected \"exact\" or \"adaptive\""));
  EXPECT_THAT(error_of("activity_quiet_speed = 0"), HasSubstr("'simulation.activity_quiet_speed'"));
  EXPECT_THAT(error_of("activity_buffer_layers = -1"),
              HasSubstr("'simulation.activity_buffer_layers'"));
  EXPECT_THAT(error_of("activity_interval = 0"), HasSubstr("'simulation.activity_interval'"));
  EXPECT_THAT(error_of("activity_quiet_fraction = -0.1"),
              HasSubstr("'simulation.activity_quiet_fraction': must be >= 0"));
  EXPECT_EQ(error_of("activity = \"adaptive\""), "(accepted)");

  const std::string plain =
      "[simulation]\ndt = 1e-5\nduration = 1e-3\nactivity = \"adaptive\"\n"
      "activity_quiet_fraction = 0.01\n[gravity]\nvector = [0, 0, 0]\n[[materials]]\n"
      "name = \"pp\"\ndensity = 900\nyoungs_modulus = 5e6\npoisson_ratio = 0.3\n"
      "restitution = 0.4\nfriction = 0.5\n";
  try {
    read_simulation_spec(io::ConfigDocument::parse(plain, "plain.toml"));
    ADD_FAILURE() << "a plain run accepted activity_quiet_fraction";
  } catch (const UserError& e) {
    EXPECT_THAT(e.what(), HasSubstr("'simulation.activity_quiet_fraction': is read by impact"));
  }
}

}  // namespace
}  // namespace gdrag::scenario
