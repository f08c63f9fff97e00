// The campaign file and the plan made from it: folders, labels, command lines, bad input.
#include "gdrag/campaign/campaign_spec.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "campaign_files.hpp"
#include "gdrag/campaign/campaign_plan.hpp"
#include "gdrag/core/error.hpp"

namespace gdrag::campaign {
namespace {

using test_support::kCampaign;
using test_support::write_campaign;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

std::string error_of(const std::string& text) {
  test::TempDir dir;
  try {
    const CampaignSpec spec = write_campaign(dir, text);
    (void)plan_campaign(spec, spec.jobs, spec.threads);
  } catch (const UserError& e) {
    return e.what();
  }
  return "";
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at == std::string::npos) throw std::logic_error("test text lacks: " + from);
  return text.replace(at, from.size(), to);
}

TEST(CampaignSpec, ReadsTheSweepWithPathsBesideTheFile) {
  test::TempDir dir;
  const CampaignSpec spec = write_campaign(dir);
  EXPECT_EQ(spec.base_config, std::filesystem::weakly_canonical(dir / "impact.toml"));
  EXPECT_EQ(spec.out_dir, std::filesystem::weakly_canonical(dir / "out"));
  EXPECT_THAT(spec.v0, ElementsAre(0.8, 1.2, 1.6));
  EXPECT_THAT(spec.gravity, ElementsAre(0.0, 9.81));  // g̃ × earth_gravity
  ASSERT_EQ(spec.beds.size(), 2u);
  EXPECT_EQ(spec.beds[0].material, "P9230");  // defaults to the name
  ASSERT_EQ(spec.beds[1].overrides.size(), 2u);
  // A table's keys come in sorted order; strings as basic "strings".
  EXPECT_EQ(io::to_assignment(spec.beds[1].overrides[0]), "bed.count=4000");
  EXPECT_EQ(io::to_assignment(spec.beds[1].overrides[1]), "materials[0].preset=\"epp-p9270\"");
  EXPECT_EQ(io::to_assignment(spec.common_overrides[0]), "output.trajectory_rate=2000");
  EXPECT_FALSE(spec.summary.figures);
}

TEST(CampaignSpec, NumbersAreWrittenShortestAndStayFloats) {
  test::TempDir dir;
  const CampaignSpec spec =
      write_campaign(dir, replaced(kCampaign, R"("output.trajectory_rate" = 2000)",
                                   R"("a.friction" = 0.3
"b.dt" = 1.3e-5
"c.one" = 1.0
"d.vector" = [0.0, 0.1, -9.81]
"e.count" = 3)"));
  std::vector<std::string> texts;
  for (const auto& o : spec.common_overrides) texts.push_back(io::to_assignment(o));
  // toml++ alone writes 0.29999999999999999 and 1.2999999999999999e-05; "1" would read as an
  // integer.
  EXPECT_THAT(texts, ElementsAre("a.friction=0.3", "b.dt=1.3e-05", "c.one=1.0",
                                 "d.vector=[0.0, 0.1, -9.81]", "e.count=3"));
}

TEST(CampaignPlan, OneBedPerGravityAndOneRunPerPoint) {
  test::TempDir dir;
  const CampaignSpec spec = write_campaign(dir);
  const CampaignPlan plan = plan_campaign(spec, 2, 6);
  EXPECT_EQ(plan.threads_per_job, 3);
  ASSERT_EQ(plan.beds.size(), 4u);
  ASSERT_EQ(plan.runs.size(), 12u);
  EXPECT_EQ(plan.beds[1].name, "P9230_g1");
  EXPECT_EQ(plan.beds[1].checkpoint, spec.out_dir / "beds" / "P9230_g1" / "relaxed.gdck");
  const RunJob& run = plan.runs[5];  // P9230, g̃ = 1, v0 = 1.6
  EXPECT_EQ(run.label, "P9230_g1_v1.60");
  EXPECT_EQ(run.dir, spec.out_dir / "runs" / "P9230_g1_v1.60");
  EXPECT_EQ(plan.beds[run.bed_job].name, "P9230_g1");
  EXPECT_EQ(run.labels["g_tilde"], 1.0);
  EXPECT_EQ(run.labels["material"], "P9230");
  EXPECT_EQ(run.labels["v0"], 1.6);
  // run.json and bed.json name their files from the campaign's output folder: no absolute paths.
  EXPECT_EQ(run.labels["config"], "../impact.toml");
  EXPECT_EQ(run.labels["from"], "beds/P9230_g1/relaxed.gdck");
  EXPECT_EQ(plan.beds[1].settings["config"], "../impact.toml");
  EXPECT_THAT(run.arguments,
              ElementsAre("run", spec.base_config.string(), "--out", run.dir.string(), "--from",
                          plan.beds[1].checkpoint.string(), "--threads", "3", "--set",
                          "output.trajectory_rate=2000", "--set", "bed.count=4000", "--set",
                          "materials[0].preset=\"epp-p9230\"", "--set",
                          "gravity.vector=[0.0, 0.0, -9.81]", "--set", "projectile.v0=1.6"));
  // The bed relaxes at the impact's gravity: its preparation gets it too, but no v0.
  EXPECT_THAT(plan.beds[0].arguments,
              ElementsAre("prepare", spec.base_config.string(), "--out", plan.beds[0].dir.string(),
                          "--threads", "3", "--set", "output.trajectory_rate=2000", "--set",
                          "bed.count=4000", "--set", "materials[0].preset=\"epp-p9230\"", "--set",
                          "gravity.vector=[0.0, 0.0, 0.0]"));
}

TEST(CampaignPlan, GravityInMetresPerSecondSquaredAndOtherKeys) {
  test::TempDir dir;
  std::string text = replaced(kCampaign, "g_tilde = [0, 1]", "gravity = [1.62]");
  text += "\n[keys]\nv0 = \"launch.speed\"\ngravity = \"gravity.impact\"\n";
  const CampaignSpec spec = write_campaign(dir, text);
  const CampaignPlan plan = plan_campaign(spec, 1, 1);
  ASSERT_EQ(plan.runs.size(), 6u);
  EXPECT_EQ(plan.runs[0].label, "P9230_g0.165_v0.80");
  EXPECT_NEAR(plan.runs[0].g_tilde, 1.62 / 9.81, 1e-15);
  EXPECT_EQ(plan.runs[0].arguments.back(), "launch.speed=0.8");
  EXPECT_EQ(plan.runs[0].arguments[plan.runs[0].arguments.size() - 3],
            "gravity.impact=[0.0, 0.0, -1.62]");
}

TEST(CampaignPlan, CommandLinesAreShellQuoted) {
  EXPECT_EQ(command_line("/usr/bin/gdrag", {"run", "a b.toml", "--set", "m[0].p=\"x\"", "it's"}),
            "/usr/bin/gdrag run 'a b.toml' --set 'm[0].p=\"x\"' 'it'\\''s'");
}

TEST(CampaignSpec, BadFilesAreNamed) {
  EXPECT_THAT(error_of("[sweep]\nv0 = [1]\ng_tilde = [0]\n"), HasSubstr("'campaign'"));
  struct Case {
    const char *from, *to, *message;
  };
  const Case cases[] = {
      {"base = \"impact.toml\"\n", "", "campaign.base"},
      {"g_tilde = [0, 1]", "g_tilde = [0]\ngravity = [0]", "exactly one of g_tilde"},
      {"v0 = [0.8, 1.2, 1.6]", "v0 = [0.8, -1]", "sweep.v0"},
      {"v0 = [0.8, 1.2, 1.6]", "v0 = [0.8, 0.8]", "listed twice"},
      {"v0 = [0.8, 1.2, 1.6]", "v0 = [1.501, 1.502]", "same folder name 'P9230_g0_v1.50'"},
      {"name = \"P9270\"", "name = \"P9230\"", "defined twice"},
      {"name = \"P9270\"", "name = \"a/b\"", "beds[1].name"},
      {"\"bed.count\" = 4000 }\n\n[summary]", "\"bed..count\" = 4000 }\n\n[summary]",
       "not a config key"},
      {"\"output.trajectory_rate\"", "output.trajectory_rate", "quote dotted keys"},
      {"jobs = 1", "jobs = 3", "do not fit"},
      {"figures = false", "figure = false", "unknown key 'summary.figure'"},
  };
  for (const Case& c : cases)
    EXPECT_THAT(error_of(replaced(kCampaign, c.from, c.to)), HasSubstr(c.message)) << c.to;
}

TEST(CampaignSpec, TheExamplesRead) {
  for (const char* name : {"examples/campaign-reduced.toml", "examples/paper/campaign.toml"}) {
    const CampaignSpec spec = read_campaign(test::source_dir() / name);
    const CampaignPlan plan = plan_campaign(spec, 1, 2);
    EXPECT_GE(plan.runs.size(), 4u) << name;
    EXPECT_EQ(spec.beds.size(), 2u) << name;
  }
}

}  // namespace
}  // namespace gdrag::campaign
