// Ranks under a real Slurm (the one-node cluster of scripts/slurm-local.sh, which .ci/run
// starts; without one the test skips): `srun --mpi=pmix -n 2 gdrag run` gives one process's
// files, and scancel of a batch job whose tasks are those ranks stops the run with a checkpoint
// (every task exits 143) that one process resumes to the same files.
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "support/impact_outputs.hpp"
#include "support/small_impact.hpp"
#include "support/test_support.hpp"

namespace gdrag {
namespace {

using testing::HasSubstr;

bool slurm_answers() {
  return test::run_shell("timeout 5 scontrol ping 2>/dev/null | grep -q 'is UP'").exit_code == 0;
}

// 700 grains hit at 1.5 m/s at g = 0 for 30 ms, a snapshot every 5 ms and a checkpoint every
// 50 ms of wall time.
std::string impact_config() {
  test::SmallImpact s;
  s.grains = 700;
  s.duration = 0.03;
  s.extra = "\n[output]\nsnapshot_interval = 0.005\ncheckpoint_interval = 0.05\n";
  return test::small_impact_toml(s);
}

TEST(SlurmRanks, SrunGivesOneProcessesFilesAndScancelStopsWithACheckpointOneProcessResumes) {
  if (!slurm_answers())
    GTEST_SKIP() << "no Slurm answers here (scontrol ping): `scripts/slurm-local.sh start "
                    "--install` starts a one-node cluster";
  test::TempDir dir;
  const auto config = dir / "impact.toml";
  test::write_text(config, impact_config());
  const std::string run = fmt::format("run {} --threads 1 --quiet --out", config.string());
  const auto one = test::run_gdrag(fmt::format("{} {}", run, (dir / "one").string()));
  ASSERT_EQ(one.exit_code, 0) << one.output;

  // Open MPI over TCP: its shared-memory transport spins while it waits.
  const std::string env = "env OMPI_MCA_btl=self,tcp OMP_NUM_THREADS=1";
  const auto spread = test::run_shell(
      fmt::format("{} timeout 300 srun --mpi=pmix --ntasks=2 --cpus-per-task=1 {} {} {}", env,
                  GDRAG_BINARY, run, (dir / "srun").string()));
  ASSERT_EQ(spread.exit_code, 0) << spread.output;
  EXPECT_THAT(spread.output, HasSubstr("2 ranks × 1 threads"));
  test::expect_same_impact_outputs(dir / "one", dir / "srun", 6);

  // A batch job of two tasks, cancelled once the impact's first checkpoint is there.
  const auto stopped = dir / "stopped";
  test::write_text(dir / "job.sh", fmt::format("#!/bin/bash\n{} srun --mpi=pmix {} {} {}\n", env,
                                               GDRAG_BINARY, run, stopped.string()));
  const auto cancelled = test::run_shell(fmt::format(
      "cd {0} && job=$(sbatch --parsable --ntasks=2 --cpus-per-task=1 -o {0}/job.out job.sh) && "
      "for i in $(seq 3000); do [ -e {1}/impact.gdck ] && break; sleep 0.01; done && "
      "scancel $job && for i in $(seq 600); do squeue -h -j $job | grep -q . || break; sleep 0.1; "
      "done; cat {0}/job.out",
      dir.path().string(), stopped.string()));
  EXPECT_THAT(cancelled.output, HasSubstr("gdrag: stopped (SIGTERM)")) << cancelled.output;
  EXPECT_THAT(cancelled.output, HasSubstr("Exited with exit code 143")) << cancelled.output;
  ASSERT_TRUE(std::filesystem::exists(stopped / "impact.gdck")) << cancelled.output;
  EXPECT_FALSE(std::filesystem::exists(stopped / "trajectory.csv"))
      << "the run ended before it was cancelled: " << cancelled.output;
  const auto resumed = test::run_gdrag(fmt::format("{} {} --resume", run, stopped.string()));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  test::expect_same_impact_outputs(dir / "one", stopped, 6);
}

}  // namespace
}  // namespace gdrag
