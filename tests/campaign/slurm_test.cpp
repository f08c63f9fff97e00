// `gdrag campaign --scheduler slurm` against a real Slurm: the one-node cluster of
// scripts/slurm-local.sh (which .ci/run starts). Without one the tests skip and say how to
// start it; the refusal without sbatch runs everywhere.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <chrono>
#include <regex>
#include <thread>

#include "gdrag/io/json_file.hpp"
#include "support/small_impact.hpp"
#include "support/test_support.hpp"

namespace gdrag::campaign {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

bool slurm_answers() {
  return test::run_shell("timeout 5 scontrol ping 2>/dev/null | grep -q 'is UP'").exit_code == 0;
}

#define REQUIRE_SLURM()                                                                   \
  if (!slurm_answers())                                                                   \
  GTEST_SKIP() << "no Slurm answers here (scontrol ping): `scripts/slurm-local.sh start " \
                  "--install` starts a one-node cluster"

// `grains` EPP grains in a cylinder of `radius` (600 in 20 mm: a second or two per job), hit at
// 1.5 m/s at g = 0; at rest after `rest_time` below 5 mm/s; the trajectory every 0.1 ms.
std::string small_impact(double duration, double rest_time, int grains = 600,
                         double radius = 0.02) {
  test::SmallImpact s;
  s.grains = grains;
  s.container_radius = radius;
  s.duration = duration;
  s.extra = fmt::format(
      "rest_time = {}\n[output]\ntrajectory_interval = 1e-4\nsnapshot_interval = 0\n", rest_time);
  return test::small_impact_toml(s);
}

// Two beds (and a third whose preparation fails) × two launch speeds at g = 0.
constexpr const char* kCampaign = R"(
[campaign]
base = "impact.toml"
out = "unused"
[sweep]
v0 = [1.0, 1.5]
g_tilde = [0]
[[beds]]
name = "P9230"
set = { "materials[0].preset" = "epp-p9230" }
[[beds]]
name = "P9270"
set = { "materials[0].preset" = "epp-p9270" }
[[beds]]
name = "broken"
set = { "bed.settle_time_limit" = -1.0 }
[summary]
figures = false
)";

struct Campaign {
  std::string file, out;
  test::CommandResult run(const std::string& options) const {
    return test::run_gdrag("campaign " + file + " --out " + out + " " + options);
  }
};

// Polls --status until nothing is queued or running; the last status.
std::string wait_for_jobs(const Campaign& c, std::chrono::seconds limit) {
  const auto end = std::chrono::steady_clock::now() + limit;
  std::string status;
  while (std::chrono::steady_clock::now() < end) {
    status = c.run("--status").output;
    if (status.find("queued") == std::string::npos && status.find("running") == std::string::npos)
      return status;
    std::this_thread::sleep_for(std::chrono::seconds(2));
  }
  ADD_FAILURE() << "jobs still queued or running after " << limit.count() << " s:\n" << status;
  return status;
}

// summary.json without what depends on the machine and the moment (wall time, rates, threads).
io::Json placeless_summary(const std::filesystem::path& file) {
  io::Json j = io::read_json(file);
  for (const char* key : {"wall_time", "particle_steps_per_second", "threads"}) j.erase(key);
  for (const char* list : {"stages", "bed_history"})
    if (j.contains(list))
      for (io::Json& stage : j[list]) {
        stage.erase("wall_time");
        stage.erase("particle_steps_per_second");
      }
  return j;
}

// The engine under the sanitizers is about ten times slower: these run in the release suite.
#ifdef GDRAG_SANITIZED
#define SKIP_WHEN_SANITIZED() GTEST_SKIP() << "minutes of engine time under the sanitizers"
#else
#define SKIP_WHEN_SANITIZED() (void)0
#endif

TEST(SlurmCampaign, GivesTheLocalCampaignsFilesAndReportsEachJobsState) {
  SKIP_WHEN_SANITIZED();
  REQUIRE_SLURM();
  test::TempDir dir;
  test::write_text(dir / "impact.toml", small_impact(0.03, 0.01));
  test::write_text(dir / "campaign.toml", kCampaign);
  const Campaign local{(dir / "campaign.toml").string(), (dir / "local").string()};
  const Campaign slurm{(dir / "campaign.toml").string(), (dir / "slurm").string()};
  const test::CommandResult here = local.run("--threads 1");
  EXPECT_EQ(here.exit_code, 1) << here.output;  // the broken bed
  EXPECT_THAT(here.output, HasSubstr("bed broken_g0"));

  const test::CommandResult submitted = slurm.run("--scheduler slurm --threads 1 --time 10");
  EXPECT_EQ(submitted.exit_code, 0) << submitted.output;
  EXPECT_THAT(submitted.output, HasSubstr("bed P9230_g0: submitted as job"));
  EXPECT_THAT(submitted.output, HasSubstr("runs of bed P9270_g0: submitted as job array"));
  EXPECT_THAT(submitted.output, HasSubstr("summary: submitted as job"));
  // Right after submitting, the runs wait for their beds.
  const std::string early = slurm.run("--status").output;
  EXPECT_THAT(early, HasSubstr("run P9270_g0_v1.00"));
  EXPECT_THAT(early, testing::AnyOf(HasSubstr("queued"), HasSubstr("running"))) << early;

  const std::string after = wait_for_jobs(slurm, std::chrono::seconds(300));
  for (const char* label : {"P9230_g0_v1.00", "P9230_g0_v1.50", "P9270_g0_v1.00", "P9270_g0_v1.50"})
    EXPECT_THAT(after, testing::ContainsRegex(std::string("run ") + label + " +done")) << after;
  // The failed bed, with its log's last words, and its runs, which never start.
  EXPECT_THAT(after, testing::ContainsRegex("bed broken_g0 +failed \\(job [0-9]+\\): [A-Z]+:"));
  EXPECT_THAT(after, HasSubstr("settle_time_limit")) << after;
  EXPECT_THAT(after, testing::ContainsRegex("run broken_g0_v1.00 +failed.*never started")) << after;

  for (const char* label :
       {"P9230_g0_v1.00", "P9230_g0_v1.50", "P9270_g0_v1.00", "P9270_g0_v1.50"}) {
    const std::filesystem::path a = dir / "local" / "runs" / label,
                                b = dir / "slurm" / "runs" / label;
    for (const char* file : {"trajectory.csv", "trajectory.json", "run.json"})
      EXPECT_EQ(test::read_text(a / file), test::read_text(b / file)) << label << " " << file;
    EXPECT_EQ(placeless_summary(a / "summary.json"), placeless_summary(b / "summary.json"))
        << label;
  }
  for (const char* bed : {"P9230_g0", "P9270_g0"})
    EXPECT_EQ(test::read_text(dir / "local" / "beds" / bed / "bed.json"),
              test::read_text(dir / "slurm" / "beds" / bed / "bed.json"));
  // The summary's table but for its last two columns, the runs' wall time and rate.
  const auto timeless = [](const std::filesystem::path& file) {
    return std::regex_replace(test::read_text(file), std::regex(",[^,\n]*,[^,\n]*\n"), "\n");
  };
  EXPECT_EQ(timeless(dir / "local" / "summary" / "summary.csv"),
            timeless(dir / "slurm" / "summary" / "summary.csv"));
  EXPECT_THAT(timeless(dir / "slurm" / "summary" / "summary.csv"), HasSubstr("P9270_g0_v1.50"));
  // The scripts stay, readable and rerunnable.
  EXPECT_THAT(test::read_text(dir / "slurm" / "slurm" / "runs-P9270_g0.sh"),
              HasSubstr("#SBATCH --time=10"));

  // Submitting again leaves what is finished alone and retries the failed bed only.
  const test::CommandResult again = slurm.run("--scheduler slurm --threads 1 --time 10");
  EXPECT_THAT(again.output, HasSubstr("bed broken_g0: submitted as job")) << again.output;
  EXPECT_THAT(again.output, Not(HasSubstr("bed P9230_g0: submitted"))) << again.output;
  (void)wait_for_jobs(slurm, std::chrono::seconds(120));
}

TEST(SlurmCampaign, ARunStoppedByItsTimeLimitResumesWhenSubmittedAgain) {
  SKIP_WHEN_SANITIZED();
  REQUIRE_SLURM();
  test::TempDir dir;
  // 4,000 grains at 1 g under a projectile set down at 0.1 m/s, never counted at rest, for 4 s:
  // 130 s on one quiet core (0.25 s took 12.6 s on a shared one). Slurm stops it at its
  // 1-minute limit (its check runs every 30 s: between 60 and 90 s) with SIGTERM, then SIGKILL
  // 10 s later (KillWait).
  test::write_text(dir / "impact.toml", small_impact(4.0, 100.0, 4000, 0.035));
  test::write_text(dir / "campaign.toml", R"(
[campaign]
base = "impact.toml"
out = "unused"
[sweep]
v0 = [0.1]
g_tilde = [1]
[summary]
figures = false
)");
  const Campaign c{(dir / "campaign.toml").string(), (dir / "out").string()};
  const test::CommandResult first = c.run("--scheduler slurm --threads 1 --time 1 --no-summary");
  ASSERT_EQ(first.exit_code, 0) << first.output;
  const std::string stopped = wait_for_jobs(c, std::chrono::seconds(300));
  EXPECT_THAT(stopped, testing::ContainsRegex("run bed_g1_v0.10 +failed.*TIMEOUT")) << stopped;
  const std::filesystem::path run = dir / "out" / "runs" / "bed_g1_v0.10";
  EXPECT_TRUE(std::filesystem::exists(run / "impact.gdck") ||
              std::filesystem::exists(run / "impact.previous.gdck"))
      << test::read_text(run / "run.log");
  const test::CommandResult again = c.run("--scheduler slurm --threads 1 --time 10 --no-summary");
  EXPECT_THAT(again.output, HasSubstr("runs of bed bed_g1: submitted")) << again.output;
  const std::string done = wait_for_jobs(c, std::chrono::seconds(400));
  EXPECT_THAT(done, testing::ContainsRegex("run bed_g1_v0.10 +done")) << done;
  EXPECT_THAT(test::read_text(run / "run.log"), HasSubstr("resum"));
}

TEST(SlurmCampaign, ARefusedSubmissionIsOneClearLineAndRecordsNothing) {
  REQUIRE_SLURM();
  test::TempDir dir;
  test::write_text(dir / "impact.toml", small_impact(0.03, 0.01));
  test::write_text(dir / "campaign.toml", kCampaign);
  const Campaign c{(dir / "campaign.toml").string(), (dir / "out").string()};
  const test::CommandResult refused = c.run("--scheduler slurm --partition no-such-partition");
  EXPECT_EQ(refused.exit_code, 1) << refused.output;
  EXPECT_THAT(refused.output, HasSubstr("sbatch refused"));
  EXPECT_THAT(refused.output, HasSubstr("partition"));
  const std::string status = c.run("--status").output;
  EXPECT_THAT(status, testing::ContainsRegex("bed P9230_g0 +not submitted")) << status;
}

TEST(SlurmCampaign, WithoutSbatchItSaysWhereToRun) {
  test::TempDir dir;
  test::write_text(dir / "impact.toml", small_impact(0.03, 0.01));
  test::write_text(dir / "campaign.toml", kCampaign);
  const test::CommandResult r =
      test::run_shell("PATH=/nonexistent " + std::string(GDRAG_BINARY) + " campaign " +
                      (dir / "campaign.toml").string() + " --scheduler slurm");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_THAT(r.output, HasSubstr("sbatch is not on the PATH"));
  EXPECT_FALSE(std::filesystem::exists(dir / "unused" / "slurm" / "jobs.json"));
}

}  // namespace
}  // namespace gdrag::campaign
