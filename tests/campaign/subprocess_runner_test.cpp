// The real runner starts an executable per job; here a shell script stands in for gdrag. Then
// `gdrag campaign` itself, end to end as far as it goes without the engine.
#include "gdrag/campaign/campaign_runner.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cstdlib>

#include <fmt/format.h>

#include "campaign_files.hpp"
#include "gdrag/core/error.hpp"
#include "gdrag/parallel/communicator.hpp"

namespace gdrag::campaign {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

// A stand-in for gdrag: records its arguments, and for `run` writes what a finished run has.
constexpr const char* kFakeGdrag = R"(#!/bin/sh
out=""
prev=""
for a in "$@"; do
  [ "$prev" = "--out" ] && out="$a"
  prev="$a"
done
mkdir -p "$out"
printf '%s\n' "$@" > "$out/arguments.txt"
echo "working on $1"
case "$1" in
  prepare) echo "checkpoint" > "$out/relaxed.gdck" ;;
  run) echo "time,x,y,z" > "$out/trajectory.csv"; echo '{"steps": 1}' > "$out/summary.json" ;;
  *) echo "gdrag: error: unknown command $1" >&2; exit 3 ;;
esac
)";

std::filesystem::path write_script(const test::TempDir& dir, const std::string& text) {
  const auto script = dir / "fake-gdrag";
  test::write_text(script, text);
  chmod(script.c_str(), 0755);
  return script;
}

TEST(SubprocessRunner, RunsTheJobsArgumentsAndLogsTheirOutput) {
  test::TempDir dir;
  const CampaignSpec spec = test_support::write_campaign(dir);
  const CampaignPlan plan = plan_campaign(spec, 1, 2);
  SubprocessRunner runner(write_script(dir, kFakeGdrag));
  runner.prepare_bed(plan.beds[0]);
  EXPECT_TRUE(is_prepared(plan.beds[0]));
  EXPECT_THAT(test::read_text(plan.beds[0].dir / "prepare.log"), HasSubstr("working on prepare"));
  runner.run_impact(plan.runs[0]);
  EXPECT_TRUE(is_finished(plan.runs[0]));
  std::string expected;
  for (const std::string& a : plan.runs[0].arguments) expected += a + "\n";
  EXPECT_EQ(test::read_text(plan.runs[0].dir / "arguments.txt"), expected);
}

// A run stopped in its impact left impact.gdck: the campaign continues it with --resume (and
// its log goes on), instead of starting it again.
TEST(SubprocessRunner, ResumesARunThatLeftAnImpactCheckpoint) {
  test::TempDir dir;
  const CampaignSpec spec = test_support::write_campaign(dir);
  const CampaignPlan plan = plan_campaign(spec, 1, 2);
  const RunJob& run = plan.runs[0];
  EXPECT_EQ(run_arguments(run), run.arguments);
  std::filesystem::create_directories(run.dir);
  test::write_text(run.dir / "run.log", "impact  40%\n");
  test::write_text(run.dir / "impact.gdck", "checkpoint");
  std::vector<std::string> resumed = run.arguments;
  resumed.push_back("--resume");
  EXPECT_EQ(run_arguments(run), resumed);
  SubprocessRunner runner(write_script(dir, kFakeGdrag));
  runner.run_impact(run);
  std::string expected;
  for (const std::string& a : resumed) expected += a + "\n";
  EXPECT_EQ(test::read_text(run.dir / "arguments.txt"), expected);
  EXPECT_THAT(test::read_text(run.dir / "run.log"), HasSubstr("impact  40%"));
  EXPECT_THAT(test::read_text(run.dir / "run.log"), HasSubstr("working on run"));
}

// A preparation stopped while settling left stage.gdck: the campaign continues it with
// --resume (and its log goes on).
TEST(SubprocessRunner, ResumesAPreparationThatLeftAStageCheckpoint) {
  test::TempDir dir;
  const CampaignSpec spec = test_support::write_campaign(dir);
  const CampaignPlan plan = plan_campaign(spec, 1, 2);
  const BedJob& bed = plan.beds[0];
  EXPECT_EQ(prepare_arguments(bed), bed.arguments);
  std::filesystem::create_directories(bed.dir);
  test::write_text(bed.dir / "prepare.log", "settle  40%\n");
  test::write_text(bed.dir / "stage.gdck", "checkpoint");
  std::vector<std::string> resumed = bed.arguments;
  resumed.push_back("--resume");
  EXPECT_EQ(prepare_arguments(bed), resumed);
  SubprocessRunner runner(write_script(dir, kFakeGdrag));
  runner.prepare_bed(bed);
  EXPECT_THAT(test::read_text(bed.dir / "prepare.log"), HasSubstr("settle  40%"));
  EXPECT_THAT(test::read_text(bed.dir / "prepare.log"), HasSubstr("working on prepare"));
}

// With ranks, each job runs under mpiexec: every rank of it is the job's executable, and
// the campaign waits for all of them.
TEST(SubprocessRunner, RunsEachJobOnItsRanksUnderMpiexec) {
  if (!parallel::built_with_mpi()) GTEST_SKIP() << "built without MPI";
  // As CI runs it: as root, more ranks than cores.
  setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
  setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
  setenv("OMPI_MCA_rmaps_base_oversubscribe", "1", 1);
  test::TempDir dir;
  const CampaignSpec spec = test_support::write_campaign(dir);
  const CampaignPlan plan = plan_campaign(spec, 1, 2);
  std::string script = kFakeGdrag;
  const std::string mark = "echo \"working on $1\"";
  script.replace(script.find(mark), mark.size(),
                 mark + "\ntouch \"$out/rank-$OMPI_COMM_WORLD_RANK-of-$OMPI_COMM_WORLD_SIZE\"");
  SubprocessRunner runner(write_script(dir, script), 3);
  runner.run_impact(plan.runs[0]);
  EXPECT_TRUE(is_finished(plan.runs[0]));
  for (int rank = 0; rank < 3; ++rank)
    EXPECT_TRUE(std::filesystem::exists(plan.runs[0].dir / fmt::format("rank-{}-of-3", rank)))
        << "rank " << rank;
  EXPECT_THROW(SubprocessRunner(dir / "fake-gdrag", 0), UserError);
}

TEST(SubprocessRunner, AFailingJobSaysHowAndWhereToLook) {
  test::TempDir dir;
  const CampaignSpec spec = test_support::write_campaign(dir);
  CampaignPlan plan = plan_campaign(spec, 1, 2);
  plan.runs[0].arguments[0] = "walk";  // the fake fails on a command it does not know
  SubprocessRunner runner(write_script(dir, kFakeGdrag));
  try {
    runner.run_impact(plan.runs[0]);
    FAIL();
  } catch (const UserError& e) {
    EXPECT_THAT(e.what(), HasSubstr("exited with code 3"));
    EXPECT_THAT(e.what(), HasSubstr("run.log"));
    EXPECT_THAT(e.what(), HasSubstr("unknown command walk"));
  }
  SubprocessRunner missing(dir / "no-such-gdrag");
  EXPECT_THROW(missing.prepare_bed(plan.beds[0]), UserError);
}

// With --ranks, each Slurm job asks for that many tasks and its gdrag runs the job under
// mpiexec (stand-ins for sbatch and squeue take the scripts; no cluster is needed).
TEST(CampaignCommand, SlurmJobsWithRanksAskForTasksAndRunUnderMpiexec) {
  if (!parallel::built_with_mpi()) GTEST_SKIP() << "built without MPI: --ranks is refused";
  test::TempDir dir;
  test_support::write_campaign(dir);
  std::filesystem::create_directories(dir / "bin");
  test::write_text(dir / "bin" / "sbatch",
                   "#!/bin/sh\nfor a in \"$@\"; do last=\"$a\"; done\n"
                   "cp \"$last\" \"$(dirname \"$0\")/submitted-$(basename \"$last\")\"\n"
                   "echo 1234\n");
  test::write_text(dir / "bin" / "squeue", "#!/bin/sh\nexit 0\n");
  for (const char* tool : {"sbatch", "squeue"}) chmod((dir / "bin" / tool).c_str(), 0755);
  const test::CommandResult submitted = test::run_shell(
      fmt::format("PATH={}:$PATH {} campaign {} --scheduler slurm --ranks 2 --threads 3 --time 10",
                  (dir / "bin").string(), GDRAG_BINARY, (dir / "campaign.toml").string()));
  ASSERT_EQ(submitted.exit_code, 0) << submitted.output;
  std::size_t scripts = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir / "bin")) {
    if (entry.path().filename().string().rfind("submitted-", 0) != 0) continue;
    const std::string script = test::read_text(entry.path());
    EXPECT_THAT(script, HasSubstr("#SBATCH --ntasks=2\n#SBATCH --cpus-per-task=3"));
    if (script.find("--job summary") == std::string::npos) {
      EXPECT_THAT(script, HasSubstr("--threads 3 --ranks 2 --job")) << entry.path();
    }
    ++scripts;
  }
  EXPECT_GE(scripts, 2u) << submitted.output;  // a bed's job and its runs' array at least
}

TEST(CampaignCommand, ListsPendingRunsAndRefusesBadInput) {
  test::TempDir dir;
  test_support::write_campaign(dir);
  const auto file = (dir / "campaign.toml").string();
  const test::CommandResult list =
      test::run_gdrag("campaign " + file + " --list --jobs 2 --threads 4");
  ASSERT_EQ(list.exit_code, 0) << list.output;
  EXPECT_EQ(std::count(list.output.begin(), list.output.end(), '\n'), 13) << list.output;  // +note
  EXPECT_THAT(list.output, HasSubstr(" run "));
  EXPECT_THAT(list.output, HasSubstr("--threads 2"));
  EXPECT_THAT(list.output, HasSubstr("are not prepared yet"));
  const test::CommandResult beds = test::run_gdrag("campaign " + file + " --list-beds");
  EXPECT_EQ(std::count(beds.output.begin(), beds.output.end(), '\n'), 4) << beds.output;
  if (parallel::built_with_mpi()) {  // on ranks, each line as the runner would start it
    const test::CommandResult spread =
        test::run_gdrag("campaign " + file + " --list-beds --ranks 3");
    ASSERT_EQ(spread.exit_code, 0) << spread.output;
    EXPECT_EQ(spread.output.rfind("mpiexec -n 3 ", 0), 0u) << spread.output;
  }

  std::filesystem::remove(dir / "impact.toml");
  const test::CommandResult no_base = test::run_gdrag("campaign " + file);
  EXPECT_EQ(no_base.exit_code, 1);
  EXPECT_THAT(no_base.output, HasSubstr("campaign.base"));
  const test::CommandResult missing = test::run_gdrag("campaign " + (dir / "none.toml").string());
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_THAT(missing.output, HasSubstr("none.toml"));
  EXPECT_THAT(missing.output, Not(HasSubstr("terminate")));
}

}  // namespace
}  // namespace gdrag::campaign
