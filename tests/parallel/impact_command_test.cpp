// Impacts under mpiexec: `gdrag run` of an impact config (deposition, settling, relaxation, the
// projectile's flight through the slabs) gives one process's files byte for byte on 2, 3 and 4
// ranks with 1 or 2 threads each; `gdrag prepare` on 2 ranks gives one process's bed, which a
// run on 3 ranks hits as one process does; an impact stopped by SIGTERM on 3 ranks resumes as
// one process; a deposited bed built in pieces steps as one process's; adaptive activity gives
// one process's files too.
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "support/impact_outputs.hpp"
#include "support/mpiexec.hpp"
#include "support/small_impact.hpp"
#include "support/test_support.hpp"

namespace gdrag {
namespace {

using test::mpiexec;
using test::occurrences;
using testing::HasSubstr;

// 700 grains settled at 1 g, relaxed for 5 ms at g = 0, hit at 1.5 m/s for 20 ms: the
// projectile sinks through the top slabs of 3 and 4 ranks. A snapshot with contacts every 4 ms
// and a checkpoint every 50 ms of wall time.
std::string impact_config(const std::string& simulation_keys = "") {
  test::SmallImpact s;
  s.grains = 700;
  s.relax_duration = 0.005;
  s.duration = 0.02;
  s.extra = "\n[output]\nsnapshot_interval = 0.004\ncontacts = true\ncheckpoint_interval = 0.05\n";
  std::string toml = test::small_impact_toml(s);
  const std::string seed = "seed = 7";
  return toml.replace(toml.find(seed), seed.size(), seed + "\n" + simulation_keys);
}

// One process's run, made once for the tests here.
struct Reference {
  test::TempDir dir;
  std::filesystem::path config = dir / "impact.toml";
  std::filesystem::path run = dir / "reference";
  Reference() {
    test::write_text(config, impact_config());
    const auto made = test::run_gdrag(
        fmt::format("run {} --out {} --threads 1 --quiet", config.string(), run.string()));
    EXPECT_EQ(made.exit_code, 0) << made.output;
  }
};
const Reference& reference() {
  static const Reference r;
  return r;
}

// Six frames: at launch, every 4 ms, and at the end.
constexpr std::size_t kFrames = 6;

TEST(SpreadImpact, GivesTheFilesOfOneProcessOnTwoThreeAndFourRanksWithOneOrTwoThreads) {
  const Reference& ref = reference();
  struct Layout {
    int ranks, threads;
  };
  for (const Layout layout : {Layout{2, 1}, Layout{3, 1}, Layout{4, 1}, Layout{2, 2}}) {
    SCOPED_TRACE(fmt::format("{} ranks × {} threads", layout.ranks, layout.threads));
    const auto out = ref.dir / fmt::format("ranks{}x{}", layout.ranks, layout.threads);
    const auto run = test::run_shell(
        mpiexec(layout.ranks, fmt::format("run {} --out {} --threads {} --quiet",
                                          ref.config.string(), out.string(), layout.threads)));
    ASSERT_EQ(run.exit_code, 0) << run.output;
    EXPECT_EQ(occurrences(run.output, "gdrag run: 700 grains"), 1u) << run.output;
    EXPECT_THAT(run.output,
                HasSubstr(fmt::format("{} ranks × {} threads", layout.ranks, layout.threads)));
    test::expect_same_impact_outputs(ref.run, out, kFrames);
    EXPECT_EQ(io::read_json(out / "summary.json").at("ranks").get<int>(), layout.ranks);
  }
}

TEST(SpreadImpact, ABedPreparedOnTwoRanksIsOneProcessesAndRanksHitItAsOneProcessDoes) {
  const Reference& ref = reference();
  const auto bed = ref.dir / "bed";
  const auto prepared = test::run_shell(
      mpiexec(2, fmt::format("prepare {} --out {} --quiet", ref.config.string(), bed.string())));
  ASSERT_EQ(prepared.exit_code, 0) << prepared.output;
  for (const char* name : {"prepared.gdck", "relaxed.gdck"}) {
    const scenario::Checkpoint a = scenario::read_checkpoint(ref.run / name),
                               b = scenario::read_checkpoint(bed / name);
    EXPECT_TRUE(test::engine_bytes(b) == test::engine_bytes(a)) << name << " differs";
  }
  const auto hit = ref.dir / "hit";
  const auto run = test::run_shell(
      mpiexec(3, fmt::format("run {} --from {} --out {} --quiet", ref.config.string(),
                             (bed / "relaxed.gdck").string(), hit.string())));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  for (const char* name : {"trajectory.csv", "impact.pvd", "snapshots/impact_00005.vtp"})
    EXPECT_TRUE(test::read_text(hit / name) == test::read_text(ref.run / name))
        << name << " differs";
}

// SIGTERM to every rank once the impact's first checkpoint is there, as Slurm's scancel sends
// it (Open MPI's mpiexec passes a SIGTERM of its own on to one rank at best before it kills
// them all: docs/parallel.md): the ranks agree on a step, rank 0 writes one checkpoint in one
// process's layout, and one process resumes it to the files of the run never stopped.
TEST(SpreadImpact, AnImpactStoppedOnThreeRanksResumesAsOneProcess) {
  const Reference& ref = reference();
  const auto out = ref.dir / "stopped";
  const auto stopped = test::run_shell(fmt::format(
      "bash -c '{} & pid=$!; "
      "while [ ! -e {}/impact.gdck ] && kill -0 $pid 2>/dev/null; do sleep 0.005; done; "
      "kill -TERM $(pgrep -P $pid); wait $pid'",
      mpiexec(
          3, fmt::format("run {} --out {} --threads 1 --quiet", ref.config.string(), out.string())),
      out.string()));
  ASSERT_NE(stopped.exit_code, 0) << "the run ended before the signal: " << stopped.output;
  EXPECT_EQ(occurrences(stopped.output, "gdrag: stopped (SIGTERM)"), 1u) << stopped.output;
  ASSERT_TRUE(std::filesystem::exists(out / "impact.gdck")) << stopped.output;
  EXPECT_FALSE(std::filesystem::exists(out / "trajectory.csv"));
  const auto resumed = test::run_gdrag(fmt::format("run {} --out {} --threads 2 --resume --quiet",
                                                   ref.config.string(), out.string()));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  test::expect_same_impact_outputs(ref.run, out, kFrames);
}

// `gdrag bench` of an impact config without a bed times the bed as deposited, built in pieces
// (rank 0 places the grains and sends each rank its share); with a relaxed bed's checkpoint it
// hits that bed (rank 0 starts with the loaded lists, which its first rebuild sends out). After
// the same steps each has one process's contacts, and says so once.
TEST(SpreadImpact, BenchOfADepositedBedOrOfACheckpointStepsAsOneProcess) {
  const Reference& ref = reference();
  auto contacts = [](const std::string& output) {
    const std::size_t end = output.find(" contacts at the end");
    const std::size_t begin = output.rfind(' ', end - 1) + 1;
    return output.substr(begin, end - begin);
  };
  for (const std::string& from :
       {std::string(), " --from " + (ref.run / "relaxed.gdck").string()}) {
    SCOPED_TRACE(from);
    const std::string bench =
        fmt::format("bench {}{} --steps 300 --warmup 50 --threads 1", ref.config.string(), from);
    const auto one = test::run_gdrag(bench);
    ASSERT_EQ(one.exit_code, 0) << one.output;
    const auto spread = test::run_shell(mpiexec(3, bench));
    ASSERT_EQ(spread.exit_code, 0) << spread.output;
    EXPECT_EQ(occurrences(spread.output, " particles, 300 steps"), 1u) << spread.output;
    EXPECT_THAT(spread.output, HasSubstr("3 ranks × 1 threads"));
    ASSERT_NE(one.output.find(" contacts at the end"), std::string::npos) << one.output;
    EXPECT_EQ(contacts(spread.output), contacts(one.output)) << spread.output << one.output;
  }
}

// Adaptive activity (from the launch on: the quiet parts of the bed freeze, and wake ahead of
// the projectile) on 2 and 3 ranks: one process's files.
TEST(SpreadImpact, AdaptiveActivityGivesTheFilesOfOneProcess) {
  test::TempDir dir;
  const auto config = dir / "adaptive.toml";
  test::write_text(config, impact_config("activity = \"adaptive\""));
  const auto one = test::run_gdrag(
      fmt::format("run {} --out {} --threads 1 --quiet", config.string(), (dir / "one").string()));
  ASSERT_EQ(one.exit_code, 0) << one.output;
  const nlohmann::json stages = io::read_json(dir / "one" / "summary.json").at("stages");
  double frozen = 0;
  for (const nlohmann::json& stage : stages)
    frozen = std::max(frozen, stage.value("frozen_fraction", 0.0));
  EXPECT_GT(frozen, 0.01) << "part of the bed should freeze while it is hit (3.5 % here)";
  for (int ranks : {2, 3}) {
    SCOPED_TRACE(fmt::format("{} ranks", ranks));
    const auto out = dir / fmt::format("ranks{}", ranks);
    const auto run = test::run_shell(mpiexec(
        ranks, fmt::format("run {} --out {} --threads 1 --quiet", config.string(), out.string())));
    ASSERT_EQ(run.exit_code, 0) << run.output;
    test::expect_same_impact_outputs(dir / "one", out, kFrames);
  }
}

}  // namespace
}  // namespace gdrag
