#include "gdrag/scenario/gravity_protocol.hpp"

#include "gdrag/scenario/checkpoint.hpp"

#include <filesystem>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "scenario/impact_test_support.hpp"
#include "support/test_support.hpp"

namespace gdrag::scenario {
namespace {

using test::SmallImpact;
using ::testing::HasSubstr;

BedRegion whole_region() {
  return BedRegion{Vec3::Zero(), 0.015, 0.0};
}

// One EPP grain dropped 20 mm onto the container's floor, from a packing file.
ImpactSpec single_grain(const test::TempDir& dir) {
  test::write_text(dir / "grain.csv", "x,y,z,radius\n0,0,0.0217,0.0017\n");
  std::string toml = test::small_impact_toml({});
  // The bed comes from the file instead of the deposition; no projectile.
  const auto bed = toml.find("[bed]");
  toml = toml.substr(0, bed) + fmt::format(R"([bed]
from = "{}"
material = "epp"
)",
                                           (dir / "grain.csv").string());
  return test::impact_spec_from(toml);
}

TEST(GravityProtocol, AGrainBouncesOnTheFloorWithTheMaterialsRestitution) {
  test::TempDir dir;
  const ImpactSpec spec = single_grain(dir);
  dem::Engine engine = build_bed(spec);
  double v_in = 0.0, v_out = 0.0;
  bool touched = false;
  while (engine.time() < 0.2) {
    engine.step();
    const double vz = engine.particles().velocity[0].z();
    if (engine.contact_count() > 0) {
      touched = true;
    } else if (!touched) {
      v_in = -vz;  // the last free-flight speed before the contact
    } else {
      v_out = vz;
      break;
    }
  }
  ASSERT_TRUE(touched);
  // The preset's e = 0.4; gravity acts during the 0.1 ms contact and one step (4 µs) of flight
  // on either side, ~1e-3 of the 64 ms fall, so 1 % (the Chung–Ooi tolerance) holds.
  EXPECT_NEAR(v_out / v_in, 0.4, 0.004);
  // Free fall from 20 mm: v = sqrt(2 g h) before the contact began.
  EXPECT_NEAR(v_in, std::sqrt(2 * 9.81 * 0.02), 0.01 * std::sqrt(2 * 9.81 * 0.02));
}

TEST(GravityProtocol, ABouncingGrainSettles) {
  test::TempDir dir;
  const ImpactSpec spec = single_grain(dir);
  dem::Engine engine = build_bed(spec);
  Progress quiet(Progress::Mode::off);
  const StageReport report = settle_bed(engine, spec.bed, quiet);
  EXPECT_TRUE(report.details["settled"].get<bool>()) << report.ended_by;
  EXPECT_EQ(report.details["settled_by"], "kinetic_energy") << report.ended_by;
  EXPECT_NEAR(engine.particles().position[0].z(), 0.0017, 1e-5);  // resting on the floor
}

// A grain sliding on a frictionless floor keeps its kinetic energy for ever (0.037 m g d, far
// above any threshold), yet nothing in the bed settles any more: the stage ends as steady, one
// window after the earliest check, with the grain still sliding.
TEST(GravityProtocol, ABedThatKeepsMovingButNoLongerSettlesEndsAsSteady) {
  test::TempDir dir;
  test::write_text(dir / "grain.csv", "x,y,z,radius,vx,vy,vz\n0,0,0.001700001,0.0017,0.05,0,0\n");
  std::string toml = test::small_impact_toml({});
  const auto epp = toml.find("name = \"epp\"\n");
  toml.insert(epp + std::string("name = \"epp\"\n").size(), "friction = 0.0\n");
  const auto bed = toml.find("[bed]");
  toml = toml.substr(0, bed) + fmt::format(R"([bed]
from = "{}"
material = "epp"
settle_time_limit = 0.25
)",
                                           (dir / "grain.csv").string());
  const ImpactSpec spec = test::impact_spec_from(toml);
  dem::Engine engine = build_bed(spec);
  Progress quiet(Progress::Mode::off);
  const StageReport report = settle_bed(engine, spec.bed, quiet);
  EXPECT_TRUE(report.details["settled"].get<bool>()) << report.ended_by;
  EXPECT_EQ(report.details["settled_by"], "steady") << report.ended_by;
  // Earliest check √(2 d / g) = 26 ms, then one 50 ms window; 1 ms checks.
  EXPECT_NEAR(report.simulated_time, std::sqrt(2 * 0.0034 / 9.81) + spec.bed.settle_window, 0.003);
  EXPECT_NEAR(engine.particles().velocity[0].x(), 0.05, 1e-6);  // no friction: still sliding
}

// A deep bed's bottom in miniature: 683 P9270 grains in a 20 mm column settled at 10 g carry the
// contact loads of the full-size bed's 0.19 m at 1 g. With e = 0.3, a step of 0.47 t_R feeds
// energy into those loaded contacts (the energy held near 2e-4 m g d while the bed crept
// 0.016 d per 50 ms, measured): the preparation stops and says which step would do. At 0.24 t_R
// the same bed settles (5e-5 m g d by 0.053 s, measured).
TEST(GravityProtocol, ABedThatHeatsAtTooLongAStepStopsAndNamesTheStepThatSettlesIt) {
  test::TempDir dir;
  SmallImpact column;
  column.grains = 683;
  column.container_radius = 0.02;
  column.preparation_gravity = 98.1;
  column.relax_duration = 0.001;
  test::write_text(dir / "column.toml", test::small_impact_toml(column));
  const std::string prepare = fmt::format(
      "prepare {0}/column.toml --threads 1 --set 'materials[0].restitution=0.3' --out {0}",
      dir.path().string());
  const auto hot = test::run_gdrag(prepare + "/hot --set simulation.preparation_dt=2e-5");
  EXPECT_EQ(hot.exit_code, 1) << hot.output;
  EXPECT_THAT(hot.output, HasSubstr("settling: the bed heats numerically"));
  EXPECT_THAT(hot.output, HasSubstr("The step 2e-05 s is 0.47 of the grains' Rayleigh time"));
  EXPECT_THAT(hot.output, HasSubstr("set simulation.preparation_dt to at most 1.06e-05 s"));
  EXPECT_FALSE(std::filesystem::exists(dir / "hot" / "prepared.gdck"));

  const auto cool = test::run_gdrag(prepare + "/cool --set simulation.preparation_dt=1e-5");
  ASSERT_EQ(cool.exit_code, 0) << cool.output;
  const io::Json summary = io::read_json(dir / "cool" / "summary.json");
  EXPECT_EQ(summary["stages"][0]["settled_by"], "kinetic_energy");
}

TEST(GravityProtocol, ADepositedBedSettlesUnderThePreparationGravity) {
  const ImpactRunResult& whole = test::shared_bed().result;
  ASSERT_EQ(whole.stages.front().stage, "settle");
  EXPECT_TRUE(whole.stages.front().details["settled"].get<bool>()) << whole.stages.front().ended_by;
  const Checkpoint settled = read_checkpoint(test::shared_bed().path("prepared.gdck"));
  const BedMetrics bed = measure_bed(settled.engine.particles(), whole_region());
  EXPECT_EQ(bed.grains, 600u);
  EXPECT_GT(bed.packing_fraction, 0.5);
  EXPECT_LT(bed.packing_fraction, 0.64);
  // A settled bed: several contacts per grain.
  EXPECT_GT(settled.engine.contact_count(), 2 * bed.grains);
}

TEST(GravityProtocol, ARelaxationEndedByItsDurationLastsItToTheStep) {
  SmallImpact s;
  s.relax_duration = 0.005;  // short of the 5 % expansion: the duration ends it
  const ImpactSpec spec = test::impact_spec_from(test::small_impact_toml(s));
  Checkpoint settled = read_checkpoint(test::shared_bed().path("prepared.gdck"));
  Progress quiet(Progress::Mode::off);
  const StageReport relaxed =
      relax_bed(settled.engine, spec.relaxation, spec.bed, *spec.region, Vec3::Zero(), quiet);
  ASSERT_EQ(relaxed.ended_by.rfind("duration", 0), 0u) << relaxed.ended_by;
  // A sum of dt's falls short of 0.005 s by rounding; counting in steps, no check is added.
  const double dt = settled.engine.settings().dt;
  EXPECT_EQ(relaxed.steps, steps_for(0.005, dt));
  EXPECT_NEAR(relaxed.simulated_time, 0.005, 0.5 * dt);
}

TEST(GravityProtocol, InMicrogravityTheBedRelaxesOutOfContact) {
  SmallImpact s;
  s.relax_duration = 0.5;
  const ImpactSpec spec = test::impact_spec_from(test::small_impact_toml(s));
  Checkpoint settled = read_checkpoint(test::shared_bed().path("prepared.gdck"));
  dem::Engine& engine = settled.engine;
  Progress quiet(Progress::Mode::off);
  const StageReport relaxed =
      relax_bed(engine, spec.relaxation, spec.bed, *spec.region, Vec3::Zero(), quiet);
  EXPECT_NEAR(relaxed.details["expansion"].get<double>(), 0.05, 0.005) << relaxed.ended_by;
  EXPECT_LT(relaxed.simulated_time, 0.5);
  // Released at g = 0 the grains fly apart with their stored elastic energy: at 5 % expansion
  // hardly any still touch (a settled bed has several contacts per grain).
  EXPECT_LT(engine.contact_count(), 600u / 20);
  for (const Vec3& v : engine.particles().velocity) ASSERT_EQ(v, Vec3::Zero());  // quenched
}

}  // namespace
}  // namespace gdrag::scenario
