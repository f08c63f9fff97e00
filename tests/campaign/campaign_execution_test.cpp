// Scheduling, resumption, --list and the summary of a campaign, with a runner that writes
// synthetic trajectories (the engine is not needed).
#include "gdrag/campaign/campaign_execution.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>

#include "campaign_files.hpp"
#include "gdrag/core/error.hpp"
#include "synthetic_runner.hpp"

namespace gdrag::campaign {
namespace {

using test_support::SyntheticRunner;
using test_support::write_campaign;
using ::testing::HasSubstr;

struct Campaign {
  test::TempDir dir;
  CampaignSpec spec = write_campaign(dir);
  CampaignPlan plan = plan_campaign(spec, 1, 2);
  SyntheticRunner runner;
  std::ostringstream log;

  CampaignOutcome execute() { return execute_campaign(plan, runner, spec.summary, log); }
};

template <class Call>
std::string error_of(Call&& call) {
  try {
    call();
  } catch (const UserError& e) {
    return e.what();
  }
  return "(accepted)";
}

int total(const std::map<std::string, int>& counts) {
  int sum = 0;
  for (const auto& [name, n] : counts) sum += n;
  return sum;
}

TEST(Campaign, PreparesEachBedOnceRunsEveryPointAndSummarizes) {
  Campaign c;
  const CampaignOutcome outcome = c.execute();
  EXPECT_TRUE(outcome.failures.empty()) << c.log.str();
  EXPECT_EQ(outcome.beds_prepared, 4u);
  EXPECT_EQ(outcome.runs_done, 12u);
  ASSERT_EQ(c.runner.prepared.size(), 4u);
  for (const auto& [bed, times] : c.runner.prepared) EXPECT_EQ(times, 1) << bed;
  EXPECT_EQ(c.runner.ran.size(), 12u);
  EXPECT_EQ(total(c.runner.ran), 12);

  // The labels reach the summary: four groups (g̃ × ρ_b) with the synthetic laws.
  ASSERT_TRUE(outcome.summary);
  const analysis::Summary& s = *outcome.summary;
  ASSERT_EQ(s.runs.size(), 12u);
  EXPECT_EQ(s.runs[0].name, "P9230_g0_v0.80");
  EXPECT_EQ(s.runs[0].material, "P9230");
  EXPECT_EQ(s.runs[0].bed, "P9230");
  ASSERT_EQ(s.laws.groups.size(), 4u);
  for (const analysis::DragGroup& g : s.laws.groups) {
    if (g.g_tilde == 0.0) {
      EXPECT_NEAR(g.cgd.mean, 1.2, 4 * g.cgd.error);  // 4σ of the weighted mean
    }
  }
  ASSERT_TRUE(s.laws.k && s.laws.c_inf);
  EXPECT_NEAR(s.laws.k->mean, 2.1, 4 * s.laws.k->error);
  EXPECT_NEAR(s.laws.c_inf->mean, 1.3, 4 * s.laws.c_inf->error);
  EXPECT_TRUE(std::filesystem::exists(c.plan.summary_dir / "summary.md"));
  const io::Json labels = io::read_json(c.plan.runs[7].dir / "run.json");
  EXPECT_EQ(labels["label"], "P9270_g0_v1.20");
  EXPECT_EQ(labels["material"], "P9270");
  EXPECT_EQ(labels["g_tilde"], 0.0);
}

TEST(Campaign, ResumesKeepingFinishedRunsAndPreparedBeds) {
  Campaign c;
  c.execute();
  c.runner.prepared.clear();
  c.runner.ran.clear();
  const CampaignOutcome again = c.execute();
  EXPECT_TRUE(c.runner.prepared.empty());
  EXPECT_TRUE(c.runner.ran.empty());
  EXPECT_EQ(again.runs_skipped, 12u);
  EXPECT_EQ(again.beds_reused, 4u);
  EXPECT_TRUE(again.summary);

  // A run without its summary.json and one whose summary.json was cut short are done again;
  // their beds come from the checkpoints.
  std::filesystem::remove(c.plan.runs[2].dir / "summary.json");
  test::write_text(c.plan.runs[9].dir / "summary.json", "{\"stop_reason\": \"re");
  const CampaignOutcome resumed = c.execute();
  EXPECT_TRUE(c.runner.prepared.empty());
  EXPECT_EQ(c.runner.ran.size(), 2u);
  EXPECT_EQ(c.runner.ran.count(c.plan.runs[2].label), 1u);
  EXPECT_EQ(c.runner.ran.count(c.plan.runs[9].label), 1u);
  EXPECT_EQ(resumed.runs_done, 2u);
  EXPECT_EQ(resumed.runs_skipped, 10u);
}

// On another machine the campaign's folder is gone, but its finished runs are committed
// elsewhere (as scripts/archive-run.sh leaves them): they are not run again.
TEST(Campaign, RunsArchivedElsewhereAreNotRunAgainAndTheSummaryReadsThem) {
  Campaign c;
  c.execute();
  const std::filesystem::path archive = c.dir / "archive";
  std::filesystem::create_directories(archive);
  for (const RunJob& run : c.plan.runs)
    std::filesystem::copy(run.dir, archive / run.label, std::filesystem::copy_options::recursive);
  std::filesystem::remove_all(c.spec.out_dir);
  std::filesystem::remove_all(archive / c.plan.runs[4].label);  // one was never archived
  const std::string labels = test::read_text(archive / c.plan.runs[0].label / "run.json");
  c.runner.ran.clear();
  adopt_archived_runs(c.plan, {archive});
  EXPECT_EQ(c.plan.runs[0].results(), archive / c.plan.runs[0].label);
  EXPECT_TRUE(c.plan.runs[4].archived.empty());
  const PendingCommands beds = list_pending_beds(c.plan, "/opt/gdrag");  // only the one it needs
  ASSERT_EQ(beds.lines.size(), 1u);
  EXPECT_THAT(beds.lines[0], HasSubstr(c.plan.beds[c.plan.runs[4].bed_job].name));
  const CampaignOutcome outcome = c.execute();
  EXPECT_TRUE(outcome.failures.empty()) << c.log.str();
  ASSERT_EQ(c.runner.ran.size(), 1u);
  EXPECT_EQ(c.runner.ran.count(c.plan.runs[4].label), 1u);
  EXPECT_EQ(outcome.runs_skipped, 11u);
  ASSERT_TRUE(outcome.summary);
  EXPECT_EQ(outcome.summary->runs.size(), 12u);
  EXPECT_EQ(test::read_text(archive / c.plan.runs[0].label / "run.json"), labels);
  EXPECT_FALSE(std::filesystem::exists(c.plan.runs[0].dir / "run.json"));

  // A copy made with other settings is refused, by name; so is a folder that does not exist.
  Campaign other;
  test::write_text(archive / other.plan.runs[1].label / "run.json", "{\"label\": \"other\"}");
  EXPECT_THAT(error_of([&] { adopt_archived_runs(other.plan, {archive}); }),
              HasSubstr(other.plan.runs[1].label + "/run.json was made with other settings"));
  EXPECT_THAT(error_of([&] { adopt_archived_runs(other.plan, {c.dir / "nowhere"}); }),
              HasSubstr("--archived"));
}

TEST(Campaign, OnlyBedsThatPendingRunsNeedArePrepared) {
  Campaign c;
  c.execute();
  std::filesystem::remove(c.plan.beds[3].checkpoint);  // P9270_g1, but all its runs are done
  std::filesystem::remove(c.plan.beds[0].checkpoint);  // P9230_g0 ...
  std::filesystem::remove(c.plan.runs[0].dir / "summary.json");  // ... which one run needs
  c.runner.prepared.clear();
  c.execute();
  ASSERT_EQ(c.runner.prepared.size(), 1u);
  EXPECT_EQ(c.runner.prepared.begin()->first, "P9230_g0");
}

TEST(Campaign, RunsSeveralAtOnceWithinTheThreadBudget) {
  Campaign c;
  c.plan = plan_campaign(c.spec, 3, 6);
  c.runner.rendezvous = 3;  // the first runs wait (up to 5 s) until three run together
  const CampaignOutcome outcome = c.execute();
  EXPECT_TRUE(outcome.failures.empty()) << c.log.str();
  EXPECT_EQ(c.runner.most_at_once, 3);
  EXPECT_EQ(total(c.runner.ran), 12);
  for (const RunJob& run : c.plan.runs) {
    const auto at = std::find(run.arguments.begin(), run.arguments.end(), "--threads");
    ASSERT_NE(at, run.arguments.end());
    EXPECT_EQ(*(at + 1), "2");  // 6 threads / 3 jobs
  }
}

TEST(Campaign, AFailedJobDoesNotStopTheOthers) {
  Campaign c;
  c.runner.fail = {"P9230_g0_v1.20", "P9270_g1"};
  const CampaignOutcome outcome = c.execute();
  ASSERT_EQ(outcome.failures.size(), 5u) << c.log.str();  // 1 run, 1 bed, its 3 runs
  EXPECT_THAT(outcome.failures[0], HasSubstr("P9270_g1: preparation failed"));
  EXPECT_THAT(c.log.str(), HasSubstr("not run, its bed P9270_g1 failed"));
  EXPECT_EQ(outcome.runs_done, 8u);
  EXPECT_EQ(outcome.beds_prepared, 3u);  // the failed one does not count
  ASSERT_TRUE(outcome.summary);
  EXPECT_EQ(outcome.summary->runs.size(), 8u);

  // Once the cause is gone, the same call does just what is missing.
  c.runner.fail.clear();
  c.runner.ran.clear();
  const CampaignOutcome retried = c.execute();
  EXPECT_TRUE(retried.failures.empty());
  EXPECT_EQ(retried.runs_done, 4u);
  EXPECT_EQ(c.runner.prepared["P9270_g1"], 2);
}

TEST(Campaign, AChangedCampaignIsRefusedNotMixed) {
  Campaign c;
  c.execute();
  std::string text = test_support::kCampaign;
  text.replace(text.find("\"bed.count\" = 4000"), 18, "\"bed.count\" = 5000");
  const CampaignSpec changed = write_campaign(c.dir, text);
  const CampaignPlan plan = plan_campaign(changed, 1, 2);
  try {
    execute_campaign(plan, c.runner, changed.summary, c.log);
    FAIL() << "a campaign whose beds changed must not reuse the old ones";
  } catch (const UserError& e) {
    EXPECT_THAT(e.what(), HasSubstr("bed.json was made with other settings"));
  }
}

TEST(Campaign, ListGivesOneLinePerPendingRunAndWritesItsLabels) {
  Campaign c;
  const PendingCommands beds = list_pending_beds(c.plan, "/opt/gdrag");
  ASSERT_EQ(beds.lines.size(), 4u);
  EXPECT_THAT(beds.lines[0], HasSubstr("/opt/gdrag prepare "));
  PendingCommands runs = list_pending_runs(c.plan, "/opt/gdrag");
  ASSERT_EQ(runs.lines.size(), 12u);
  EXPECT_EQ(runs.beds_missing, 4u);
  EXPECT_THAT(runs.lines[0], HasSubstr("--from "));
  EXPECT_THAT(runs.lines[0], HasSubstr("--set 'materials[0].preset=\"epp-p9230\"'"));
  EXPECT_TRUE(std::filesystem::exists(c.plan.runs[11].dir / "run.json"));

  c.execute();
  std::filesystem::remove(c.plan.runs[4].dir / "summary.json");
  runs = list_pending_runs(c.plan, "/opt/gdrag");
  ASSERT_EQ(runs.lines.size(), 1u);
  EXPECT_EQ(runs.beds_missing, 0u);
  EXPECT_THAT(runs.lines[0], HasSubstr(c.plan.runs[4].dir.string()));
  EXPECT_TRUE(list_pending_beds(c.plan, "/opt/gdrag").lines.empty());
}

TEST(Campaign, NothingFinishedIsAFailureNotACrash) {
  Campaign c;
  c.runner.fail = {"P9230_g0", "P9230_g1", "P9270_g0", "P9270_g1"};
  const CampaignOutcome outcome = c.execute();
  EXPECT_FALSE(outcome.summary);
  EXPECT_THAT(outcome.failures.back(), HasSubstr("nothing to summarize"));
}

}  // namespace
}  // namespace gdrag::campaign
