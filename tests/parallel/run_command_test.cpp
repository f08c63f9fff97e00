// `gdrag run` and `gdrag bench` of a plain simulation under mpiexec: the files of one process
// byte for byte on 2 and 3 ranks; a checkpoint written on 3 ranks (stopped by SIGTERM) resumes
// on 1 and on 2; a bad config is reported once; a rank killed mid-run ends the run; a command
// that does not spread refuses to start on several ranks.
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gdrag/io/json_file.hpp"
#include "support/mpiexec.hpp"
#include "support/plain_lattice.hpp"
#include "support/test_support.hpp"

namespace gdrag {
namespace {

using testing::HasSubstr;

// The lattice falling in its box (support/plain_lattice.hpp) with rolling friction, a frame
// every 1500 steps.
std::string plain_config(const std::filesystem::path& packing, double duration,
                         const std::string& output) {
  return test::plain_lattice_config(
      packing, fmt::format("duration = {}\nrolling_model = \"epsd\"\n", duration),
      "rolling_friction = 0.1\n", "particles_every = 1500\n" + output);
}

using test::mpiexec;
using test::occurrences;

struct Plain {
  test::TempDir dir;
  std::filesystem::path config = dir / "plain.toml";
  std::filesystem::path reference = dir / "reference";
  Plain(double duration, const std::string& output) {
    test::write_text(config, plain_config(dir / "packing.csv", duration, output));
    const auto made = test::run_gdrag(
        fmt::format("run {} --out {} --threads 1", config.string(), reference.string()));
    EXPECT_EQ(made.exit_code, 0) << made.output;
  }
};

TEST(SpreadRun, GivesTheFilesOfOneProcessOnTwoAndThreeRanks) {
  const Plain plain(0.03, "");
  for (int ranks : {2, 3}) {
    SCOPED_TRACE(fmt::format("{} ranks", ranks));
    const auto out = plain.dir / fmt::format("ranks{}", ranks);
    const auto run = test::run_shell(mpiexec(
        ranks, fmt::format("run {} --out {} --threads 1", plain.config.string(), out.string())));
    ASSERT_EQ(run.exit_code, 0) << run.output;
    EXPECT_EQ(occurrences(run.output, "gdrag run: 1728 particles"), 1u) << run.output;
    EXPECT_THAT(run.output, HasSubstr(fmt::format("{} ranks × 1 threads", ranks)));
    test::expect_same_plain_outputs(plain.reference, out);
    EXPECT_EQ(io::read_json(out / "summary.json").at("ranks").get<int>(), ranks);
  }
}

// Stopped by SIGTERM to mpiexec once its checkpoint is there: every rank stops at the same
// step and rank 0 writes one checkpoint (one process's layout) and says so once; resumed as one
// process and on two ranks, it gives the files of the run never stopped. (Open MPI's mpiexec
// passes SIGTERM on to the ranks, kills them a second later (odls_base_sigkill_timeout), which
// a bed this small needs not, and exits 1 itself whatever they return: docs/parallel.md.)
TEST(SpreadRun, ACheckpointWrittenOnThreeRanksResumesOnOneAndOnTwo) {
  const Plain plain(0.12, "checkpoint_interval = 0.05");
  const auto stopped_dir = plain.dir / "stopped";
  const auto stopped = test::run_shell(
      fmt::format("bash -c '{} & pid=$!; "
                  "while [ ! -e {}/run.gdck ] && kill -0 $pid 2>/dev/null; do sleep 0.005; done; "
                  "sleep 0.2; kill -TERM $pid; wait $pid'",
                  mpiexec(3, fmt::format("run {} --out {} --threads 1", plain.config.string(),
                                         stopped_dir.string())),
                  stopped_dir.string()));
  ASSERT_NE(stopped.exit_code, 0) << "the run ended before the signal: " << stopped.output;
  EXPECT_EQ(occurrences(stopped.output, "gdrag: stopped (SIGTERM)"), 1u) << stopped.output;
  ASSERT_TRUE(std::filesystem::exists(stopped_dir / "run.gdck")) << stopped.output;
  EXPECT_FALSE(std::filesystem::exists(stopped_dir / "particles.csv"));
  for (int ranks : {1, 2}) {
    SCOPED_TRACE(fmt::format("resumed on {} ranks", ranks));
    const auto run = plain.dir / fmt::format("resumed{}", ranks);
    std::filesystem::copy(stopped_dir, run);
    const std::string args =
        fmt::format("run {} --out {} --threads 1 --resume", plain.config.string(), run.string());
    const auto resumed = ranks == 1 ? test::run_gdrag(args) : test::run_shell(mpiexec(ranks, args));
    ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
    test::expect_same_plain_outputs(plain.reference, run);
  }
}

TEST(SpreadRun, ABadConfigIsReportedOnceWithExitCodeOne) {
  test::TempDir dir;
  const auto config = dir / "bad.toml";
  test::write_text(config, plain_config(dir / "packing.csv", 0.01, "") + "[simulation.extra]\n");
  const auto run = test::run_shell(
      mpiexec(3, fmt::format("run {} --out {}", config.string(), (dir / "out").string())));
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_EQ(occurrences(run.output, "gdrag: error:"), 1u) << run.output;
  EXPECT_EQ(occurrences(run.output, "error (rank"), 0u) << run.output;
  EXPECT_THAT(run.output, HasSubstr("extra"));
}

// A rank killed (as the kernel's OOM killer would) ends the whole run; the shell's timeout
// would say it hung.
TEST(SpreadRun, ARankKilledMidRunEndsTheRunWithoutAHang) {
  const Plain plain(0.12, "checkpoint_interval = 0.05");
  const auto out = plain.dir / "killed";
  const auto killed = test::run_shell(fmt::format(
      "timeout 60 bash -c '{} & pid=$!; "
      "while [ ! -e {}/run.gdck ] && kill -0 $pid 2>/dev/null; do sleep 0.005; done; "
      "kill -KILL $(pgrep -P $pid | tail -1); wait $pid'; echo \"exit $?\"",
      mpiexec(3, fmt::format("run {} --out {} --threads 1", plain.config.string(), out.string())),
      out.string()));
  EXPECT_THAT(killed.output, testing::Not(HasSubstr("exit 0"))) << killed.output;
  EXPECT_THAT(killed.output, testing::Not(HasSubstr("exit 124"))) << "hung: " << killed.output;
  EXPECT_FALSE(std::filesystem::exists(out / "particles.csv"));
}

TEST(SpreadRun, ACommandThatDoesNotSpreadRefusesToStartOnSeveralRanks) {
  const auto alone = test::run_gdrag("version");
  EXPECT_THAT(alone.output, HasSubstr("MPI: built in"));
  const auto run = test::run_shell(mpiexec(2, "version"));
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_EQ(occurrences(run.output, "gdrag version runs as one process, not on 2 ranks"), 1u)
      << run.output;
}

TEST(SpreadBench, PrintsTheGrainCountOnce) {
  const Plain plain(0.001, "");
  const auto run = test::run_shell(
      mpiexec(2, fmt::format("bench {} --steps 20 --threads 1", plain.config.string())));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_EQ(occurrences(run.output, "gdrag bench: 1728 particles, 20 steps"), 1u) << run.output;
  EXPECT_THAT(run.output, HasSubstr("2 ranks × 1 threads"));
}

}  // namespace
}  // namespace gdrag
