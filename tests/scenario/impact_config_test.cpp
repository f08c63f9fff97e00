// Config errors name their key; the CLI runs an impact end to end (`gdrag run`, `gdrag bench`).
#include <csignal>
#include <filesystem>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gdrag/core/error.hpp"

#include "gdrag/io/config.hpp"
#include "gdrag/io/json_file.hpp"
#include "gdrag/scenario/checkpoint.hpp"
#include "gdrag/scenario/impact_spec.hpp"
#include "gdrag/scenario/packing_file.hpp"
#include "scenario/impact_test_support.hpp"
#include "support/test_support.hpp"

namespace gdrag::scenario {
namespace {

using test::SmallImpact;
using ::testing::HasSubstr;

std::string error_of(const std::string& toml) {
  try {
    test::impact_spec_from(toml);
  } catch (const UserError& e) {
    return e.what();
  }
  return "(accepted)";
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

// `gdrag decompose` splits a config's deposited bed without running it: every split holds all
// the grains, slabs cut only the slowest axis, and the table is also written as JSON.
TEST(DecomposeCommand, SplitsTheDepositedBedAndWritesTheTable) {
  test::TempDir dir;
  SmallImpact s;
  s.grains = 2000;
  test::write_text(dir / "impact.toml", test::small_impact_toml(s));
  const auto r =
      test::run_gdrag(fmt::format("decompose {} --ranks 2,3 --layouts slabs,blocks --json {}",
                                  (dir / "impact.toml").string(), (dir / "split.json").string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("gdrag decompose: 2000 grains in"));
  const io::Json table = io::read_json(dir / "split.json");
  ASSERT_EQ(table["splits"].size(), 4u);
  for (const io::Json& split : table["splits"]) {
    const double ranks = split["ranks"].get<double>();
    EXPECT_NEAR(split["mean_owned"].get<double>() * ranks, 2000.0, 1e-9) << split.dump();
    EXPECT_GE(split["busiest_over_mean"].get<double>(), 1.0);
    if (split["layout"] == "slabs") {
      EXPECT_EQ(split["parts_slowest_first"][0].get<int>(), split["ranks"].get<int>());
    }
  }
  const auto plain = test::run_gdrag(
      fmt::format("decompose {}", (test::source_dir() / "bench/peers/gdrag-bed50k.toml").string()));
  EXPECT_EQ(plain.exit_code, 1);
  EXPECT_THAT(plain.output, HasSubstr("not an impact config"));
}

// The impact configs the project ships read without a refused key; the ten-million-grain bed
// is the full-scale one in a bin 2.9 times as wide and deep.
TEST(ImpactConfig, TheShippedImpactConfigsRead) {
  const std::filesystem::path examples = std::filesystem::path(GDRAG_SOURCE_DIR) / "examples";
  for (const char* name :
       {"demo.toml", "paper/full-scale-microgravity.toml", "scale/ten-million.toml"}) {
    SCOPED_TRACE(name);
    const io::ConfigDocument document = io::ConfigDocument::load(examples / name);
    const ImpactSpec spec = read_impact_spec(document);
    EXPECT_NO_THROW(document.root().reject_unknown_keys());
    ASSERT_TRUE(spec.bed.deposition.count.has_value());
  }
  const io::ConfigDocument ten = io::ConfigDocument::load(examples / "scale/ten-million.toml");
  const ImpactSpec spec = read_impact_spec(ten);
  EXPECT_EQ(*spec.bed.deposition.count, 10'000'000u);
  EXPECT_DOUBLE_EQ(spec.bed.deposition.container_radius, 0.45);
}

TEST(ImpactConfig, ReadsPresetsWithOverrides) {
  const std::string toml =
      replaced(test::small_impact_toml({}), "name = \"epp\"", "name = \"epp\"\nfriction = 0.3");
  const ImpactSpec spec = test::impact_spec_from(toml);
  const dem::Material& epp = spec.simulation.materials.material(0);
  EXPECT_NEAR(epp.density, 70.0 / 0.6, 1e-12);  // ρ_b / φ
  EXPECT_EQ(epp.restitution, 0.4);
  EXPECT_EQ(epp.youngs_modulus, 5e6);
  EXPECT_EQ(epp.friction, 0.3);
  ASSERT_EQ(spec.simulation.walls.size(), 2u);  // the container: cylinder and floor
  EXPECT_EQ(*spec.floor_z, 0.0);
  EXPECT_EQ(spec.relaxation.expansion, 0.05);
  EXPECT_TRUE(spec.relaxation.quench);
}

TEST(ImpactConfig, BadValuesNameTheirKey) {
  const std::string good = test::small_impact_toml({});
  EXPECT_THAT(error_of(replaced(good, "preset = \"epp-p9270\"", "preset = \"epp-p9999\"")),
              HasSubstr("'materials[0].preset': unknown preset 'epp-p9999' (known: epp-p9230"));
  EXPECT_THAT(error_of(replaced(good, "radius_max = 0.0018", "radius_max = 0.0012")),
              HasSubstr("'bed.radius_max': must be >= radius_min"));
  EXPECT_THAT(error_of(replaced(good, "count = 600", "count = 600\nfill_height = 0.02")),
              HasSubstr("'bed.count': give either count or fill_height"));
  EXPECT_THAT(error_of(replaced(good, "v0 = 1.5", "v0 = -1")), HasSubstr("'projectile.v0'"));
  // The grains' Rayleigh time is 4.23e-5 s; the limit is half of it.
  EXPECT_THAT(error_of(replaced(good, "dt = \"auto\"", "dt = \"auto\"\npreparation_dt = 3e-5")),
              HasSubstr("'simulation.preparation_dt': 3e-05 s is above the stability limit"));
  EXPECT_THAT(error_of(replaced(good, "mass = 0.002", "")),
              HasSubstr("'projectile.mass': missing"));
  EXPECT_THAT(error_of(replaced(good, "material = \"shell\"", "material = \"steel\"")),
              HasSubstr("'projectile.material': no material named 'steel'"));
  EXPECT_THAT(error_of(replaced(good, "height = 0.1", "height = 0.1\nfill_height = 1")),
              HasSubstr("unknown key 'container.fill_height'"));
  EXPECT_THAT(error_of(replaced(good, "[relaxation]\nduration = 0", "[relaxation]\nduration = -1")),
              HasSubstr("'relaxation.duration': must be >= 0"));
}

TEST(ImpactConfig, UnknownKeysAreNamed) {
  test::TempDir dir;
  test::write_text(dir / "typo.toml",
                   replaced(test::small_impact_toml({}), "count = 600", "count = 600\ncuont = 1"));
  const auto r = test::run_gdrag(
      fmt::format("run {} --out {}", (dir / "typo.toml").string(), (dir / "out").string()));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("unknown key 'bed.cuont'"));
}

// The paper's configs are what users copy: each must read, and each says which activity mode it
// uses (their committed results are exact-mode runs).
TEST(ImpactConfig, ThePapersConfigsReadAndSayWhichActivityModeTheyUse) {
  int configs = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(test::source_dir() / "examples/paper")) {
    if (entry.path().extension() != ".toml") continue;
    const io::ConfigDocument document = io::ConfigDocument::load(entry.path());
    // A campaign or a calibration names one of these as its base.
    if (document.root().has("campaign") || document.root().has("parameter")) continue;
    SCOPED_TRACE(entry.path().filename().string());
    ASSERT_TRUE(is_impact_config(document));
    const ImpactSpec spec = read_impact_spec(document);
    document.root().reject_unknown_keys();
    EXPECT_EQ(document.values().count("simulation.activity"), 1u);
    EXPECT_EQ(spec.simulation.activity.mode, dem::ActivityMode::exact);
    ++configs;
  }
  EXPECT_GE(configs, 8);
}

TEST(ImpactConfig, GdragRunWritesTheOutputsAndGdragBenchTimesTheImpact) {
  test::TempDir dir;
  SmallImpact s;
  s.duration = 0.004;
  s.extra = "[output]\nsnapshot_interval = 0.002\ncontacts = true\n";
  test::write_text(dir / "impact.toml", test::small_impact_toml(s));
  const auto r = test::run_gdrag(fmt::format("run {} --out {} --threads 2 --from {}",
                                             (dir / "impact.toml").string(), (dir / "out").string(),
                                             test::shared_bed().path("prepared.gdck").string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("impact: time limit"));
  EXPECT_THAT(r.output, HasSubstr("penetration"));
  const std::string csv = test::read_text(dir / "out" / "trajectory.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "time,x,y,z,vx,vy,vz,ax,ay,az,fx,fy,fz,wx,wy,wz,qw,qx,qy,qz");
  const io::Json meta = io::read_json(dir / "out" / "trajectory.json");
  for (const char* key :
       {"mass", "diameter", "bulk_density", "gravity", "surface_z", "floor_z", "v0"})
    EXPECT_TRUE(meta.contains(key) && meta[key].is_number()) << key;
  const io::Json summary = io::read_json(dir / "out" / "summary.json");
  for (const char* key : {"version", "config_hash", "seed", "threads", "steps", "wall_time",
                          "particle_steps_per_second", "stop_reason", "final_depth"})
    EXPECT_TRUE(summary.contains(key)) << key;
  EXPECT_EQ(summary["stop_reason"], "time_limit");
  EXPECT_EQ(summary["threads"], 2);
  // Every stage says how often the neighbor list was rebuilt (for tuning the skin).
  ASSERT_TRUE(summary["stages"].is_array() && !summary["stages"].empty());
  for (const io::Json& stage : summary["stages"])
    EXPECT_TRUE(stage.contains("neighbor_rebuilds") && stage["neighbor_rebuilds"].is_number())
        << stage.dump();
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "impact.pvd"));
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "snapshots" / "impact_00002_contacts.vtp"));
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "relaxed.gdck"));

  const auto bench = test::run_gdrag(
      fmt::format("bench {} --steps 50 --warmup 5 --threads 1 --from {}",
                  (dir / "impact.toml").string(), (dir / "out" / "relaxed.gdck").string()));
  ASSERT_EQ(bench.exit_code, 0) << bench.output;
  EXPECT_THAT(bench.output, HasSubstr("601 particles"));  // the bed and the projectile
  EXPECT_THAT(bench.output, ::testing::MatchesRegex("(.|\n)*particle-steps/s: [0-9.e+]+\n$"));
}

TEST(ImpactConfig, GdragPackingExportsACheckpointThatABedReadsBackExactly) {
  test::TempDir dir;
  const std::filesystem::path checkpoint = test::shared_bed().path("relaxed.gdck");
  const auto r = test::run_gdrag(
      fmt::format("packing {} --out {}", checkpoint.string(), (dir / "bed.csv").string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("600 particles"));
  const dem::Engine engine = read_checkpoint(checkpoint).engine;
  dem::ParticleStore back;
  read_packing_csv(dir / "bed.csv", 0, 1.0, 0, back);
  ASSERT_EQ(back.size(), engine.particles().size());
  for (std::int64_t id = 0; id < 600; ++id) {
    const std::size_t k = engine.index_of(id);
    EXPECT_EQ(back.position[id], engine.particles().position[k]) << id;  // exact round trip
    EXPECT_EQ(back.velocity[id], engine.particles().velocity[k]) << id;
    EXPECT_EQ(back.radius[id], engine.particles().radius[k]) << id;
  }
  const auto bad = test::run_gdrag(
      fmt::format("packing {} --out {}", (dir / "none.gdck").string(), (dir / "x.csv").string()));
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_THAT(bad.output, HasSubstr("none.gdck"));
  EXPECT_FALSE(std::filesystem::exists(dir / "x.csv"));
}

TEST(ImpactConfig, GdragRunRefusesADamagedCheckpointClearly) {
  test::TempDir dir;
  test::write_text(dir / "impact.toml", test::small_impact_toml({}));
  test::write_text(dir / "bed.gdck", "GDRGCKPT garbage");
  const auto r =
      test::run_gdrag(fmt::format("run {} --out {} --from {}", (dir / "impact.toml").string(),
                                  (dir / "out").string(), (dir / "bed.gdck").string()));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("gdrag: error: "));
  EXPECT_THAT(r.output, HasSubstr("bed.gdck: checkpoint format version"));
}

}  // namespace
}  // namespace gdrag::scenario

namespace gdrag::scenario {
namespace {

// SIGTERM (and SIGINT, the same path) during a long stage: the run ends with 128 + the signal,
// says what is kept, and leaves no half-written file. The demo's 25,000-grain preparation lasts
// several seconds; the signal comes 2 s in.
TEST(Interrupt, ASignalEndsTheRunCleanlyWithItsExitCode) {
  test::TempDir dir;
  const auto out = dir / "out";
  const auto stopped = test::run_shell(
      fmt::format("timeout --preserve-status -s TERM 2 {} run {}/examples/demo.toml --out {}",
                  GDRAG_BINARY, GDRAG_SOURCE_DIR, out.string()));
  const std::string& output = stopped.output;
  ASSERT_NE(stopped.exit_code, -1) << output;
  EXPECT_EQ(stopped.exit_code, 128 + SIGTERM) << output;
  EXPECT_THAT(output, HasSubstr("gdrag: stopped (SIGTERM): every file written is whole"));
  EXPECT_THAT(output, HasSubstr("--resume"));
  if (std::filesystem::exists(out)) {
    for (const auto& entry : std::filesystem::directory_iterator(out)) {
      EXPECT_EQ(entry.path().string().find(".tmp"), std::string::npos) << entry.path();
    }
  }
}

}  // namespace
}  // namespace gdrag::scenario
