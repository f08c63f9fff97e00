// `gdrag campaign CAMPAIGN.toml`: a sweep of impact runs and their summary (docs/campaign.md).
#include <fmt/format.h>

#include <iostream>

#include "gdrag/campaign/campaign_execution.hpp"
#include "gdrag/campaign/campaign_spec.hpp"
#include "gdrag/cli/cli_support.hpp"
#include "gdrag/core/error.hpp"

namespace gdrag::cli {

void add_campaign_command(CLI::App& app) {
  struct Options {
    std::string file, out;
    bool list = false, list_beds = false, no_summary = false;
    std::optional<int> jobs, threads;
    std::vector<std::string> archived;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "campaign", "Sweep v0 x gravity x bed over prepared beds, resumably, then summarize");
  cmd->add_option("campaign", o->file, "Campaign file (TOML)")->required();
  cmd->add_flag("--list", o->list,
                "Print one command line per pending run (for a job array) instead of running");
  cmd->add_flag("--list-beds", o->list_beds,
                "Print one command line per bed still to prepare instead of running");
  cmd->add_option("--jobs", o->jobs, "Runs at once (default: the file's campaign.jobs, or 1)");
  cmd->add_option("--threads", o->threads,
                  "Threads of all jobs together (default: the file's campaign.threads, or all "
                  "cores)");
  cmd->add_option("--out", o->out, "Output folder (default: the file's campaign.out)");
  cmd->add_flag("--no-summary", o->no_summary, "Skip the cross-run summary");
  cmd->add_option("--archived", o->archived,
                  "A folder of finished runs kept elsewhere (e.g. docs/gravities/runs): a run "
                  "found there with this campaign's run.json is not run again, and the summary "
                  "reads it from there (repeatable)");
  set_action(*cmd, [o] {
    campaign::CampaignSpec spec = campaign::read_campaign(o->file);
    if (!o->out.empty()) spec.out_dir = std::filesystem::absolute(o->out);
    campaign::CampaignPlan plan = campaign::plan_campaign(spec, o->jobs.value_or(spec.jobs),
                                                          o->threads.value_or(spec.threads));
    campaign::adopt_archived_runs(plan, {o->archived.begin(), o->archived.end()});
    if (!std::filesystem::is_regular_file(spec.base_config))
      fail("{}: campaign.base: the impact config {} does not exist", o->file,
           spec.base_config.string());
    const std::filesystem::path exe = campaign::current_executable();
    if (o->list || o->list_beds) {
      if (o->list && o->list_beds) fail("campaign: give --list or --list-beds, not both");
      const campaign::PendingCommands pending =
          o->list ? campaign::list_pending_runs(plan, exe) : campaign::list_pending_beds(plan, exe);
      for (const std::string& line : pending.lines) fmt::print("{}\n", line);
      if (o->list && pending.beds_missing > 0)
        fmt::print(stderr,
                   "note: beds these runs start from are not prepared yet ({}): run the lines of "
                   "`gdrag campaign {} --list-beds` first\n",
                   pending.beds_missing, o->file);
      return;
    }
    campaign::SubprocessRunner runner(exe);
    std::optional<analysis::SummaryOptions> summary;
    if (!o->no_summary) summary = spec.summary;
    const campaign::CampaignOutcome outcome =
        campaign::execute_campaign(plan, runner, summary, std::cout);
    fmt::print("campaign: beds: {} prepared, {} reused; runs: {} done, {} already finished\n",
               outcome.beds_prepared, outcome.beds_reused, outcome.runs_done, outcome.runs_skipped);
    if (outcome.summary) {
      for (const auto& g : outcome.summary->laws.groups)
        fmt::print("  g~ = {:.3g}, rho_b = {:.4g}: C_gd = {:.3f} ± {:.3f} ({} runs)\n", g.g_tilde,
                   g.bulk_density, g.cgd.mean, g.cgd.error, g.cgd.points);
      fmt::print("  summary: {}/summary.md and {} more files\n", plan.summary_dir.string(),
                 outcome.summary->files.size() - 1);
    }
    if (!outcome.failures.empty())
      fail(
          "campaign: {} problems:\n  {}\nrerun the same command to retry the failed runs "
          "(finished ones are kept)",
          outcome.failures.size(), fmt::join(outcome.failures, "\n  "));
  });
}

}  // namespace gdrag::cli
