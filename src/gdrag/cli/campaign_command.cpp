// `gdrag campaign CAMPAIGN.toml`: a sweep of impact runs and their summary (docs/campaign.md).
#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <optional>
#include <thread>

#include "gdrag/campaign/campaign_execution.hpp"
#include "gdrag/campaign/campaign_spec.hpp"
#include "gdrag/campaign/slurm.hpp"
#include "gdrag/cli/cli_support.hpp"
#include "gdrag/cli/impact_report.hpp"
#include "gdrag/core/error.hpp"
#include "gdrag/io/json_file.hpp"
#include "gdrag/parallel/communicator.hpp"
#include "gdrag/scenario/impact_spec.hpp"

namespace gdrag::cli {
namespace {

// Particle-steps per second per thread that a job's time is estimated with before any job of
// its kind has finished: below the 1.7–1.8e7 gdrag measures on one thread of a 2-vCPU EPYC
// (README), for slower cluster cores.
constexpr double kEstimatedRatePerThread = 1e7;

// Slurm's [D-]HH:MM:SS of `seconds`, rounded up to whole minutes.
std::string slurm_time(double seconds) {
  const long minutes = static_cast<long>(std::ceil(seconds / 60.0));
  return fmt::format("{}-{:02}:{:02}:00", minutes / 1440, (minutes / 60) % 24, minutes % 60);
}

// The longest wall time of the finished jobs' summary.json in `dirs`, if any.
std::optional<double> longest_wall_time(const std::vector<std::filesystem::path>& dirs) {
  std::optional<double> longest;
  for (const std::filesystem::path& dir : dirs) {
    const std::filesystem::path file = dir / "summary.json";
    if (!std::filesystem::is_regular_file(file)) continue;
    try {
      const io::Json j = io::read_json(file);
      if (j.contains("wall_time") && j["wall_time"].is_number())
        longest = std::max(longest.value_or(0.0), j["wall_time"].get<double>());
    } catch (const UserError&) {
    }
  }
  return longest;
}

// The particle-steps a job of the campaign may take at most: its grains times its steps (the
// impact's time limit; settling's limit and the relaxation for a bed).
double most_particle_steps(const campaign::CampaignPlan& plan, bool bed) {
  if (plan.runs.empty()) return 0.0;
  const std::vector<std::string>& arguments = plan.runs.front().arguments;
  std::vector<std::string> sets;
  for (std::size_t i = 0; i + 1 < arguments.size(); ++i)
    if (arguments[i] == "--set") sets.push_back(arguments[i + 1]);
  const io::ConfigDocument document = load_config(arguments[1], sets);
  const scenario::ImpactSpec spec = scenario::read_impact_spec(document);
  const double grains =
      spec.bed.deposition.count ? static_cast<double>(*spec.bed.deposition.count) : 1e6;
  if (!bed) return grains * spec.simulation.duration / spec.simulation.engine.dt;
  const double dt = spec.preparation_dt.value_or(spec.simulation.engine.dt);
  return grains * (spec.bed.settle_time_limit + spec.relaxation.duration) / dt;
}

// A job's --time: twice the longest that finished jobs of its kind took, or twice the
// estimate from the config; five minutes more for starting and writing.
std::string estimated_time(const campaign::CampaignPlan& plan, bool bed, int threads) {
  std::vector<std::filesystem::path> dirs;
  if (bed)
    for (const campaign::BedJob& b : plan.beds) dirs.push_back(b.dir);
  else
    for (const campaign::RunJob& r : plan.runs) dirs.push_back(r.results());
  const std::optional<double> measured = longest_wall_time(dirs);
  const double seconds =
      measured ? *measured
               : most_particle_steps(plan, bed) / (kEstimatedRatePerThread * std::max(threads, 1));
  return slurm_time(2.0 * seconds + 300.0);
}

}  // namespace

void add_campaign_command(CLI::App& app) {
  struct Options {
    std::string file, out;
    bool list = false, list_beds = false, no_summary = false;
    std::optional<int> jobs, threads;
    std::vector<std::string> archived;
    std::string scheduler, partition, account, time, job;
    std::optional<int> ranks;
    std::vector<std::string> sbatch_args;
    bool status = false;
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
  cmd->add_option("--scheduler", o->scheduler,
                  "Submit the campaign's jobs to a scheduler and return (slurm)")
      ->check(CLI::IsMember({"slurm"}));
  cmd->add_flag("--status", o->status,
                "Each bed's and run's state: done, running, queued, failed (with its log's "
                "tail) or not submitted");
  cmd->add_option("--partition", o->partition, "Slurm partition of every job");
  cmd->add_option("--account", o->account, "Slurm account of every job");
  cmd->add_option("--time", o->time,
                  "Slurm time limit of each job ([D-]HH:MM:SS or minutes; default: from the "
                  "finished jobs, or estimated from the config)");
  cmd->add_option("--ranks", o->ranks,
                  "MPI ranks of each bed preparation and run (under Slurm: tasks of each job; "
                  "default 1): each runs as `mpiexec -n RANKS gdrag …`");
  cmd->add_option("--sbatch-arg", o->sbatch_args,
                  "Another #SBATCH option for every job script, e.g. --sbatch-arg=--mem=8G "
                  "(repeatable)");
  cmd->add_option("--job", o->job,
                  "Do one job of the campaign and nothing else: bed:NAME, run:LABEL or summary "
                  "(what the scheduler's jobs run)");
  set_action(*cmd, [o] {
    campaign::CampaignSpec spec = campaign::read_campaign(o->file);
    if (!o->out.empty()) spec.out_dir = std::filesystem::absolute(o->out);
    const int ranks = o->ranks.value_or(1);
    if (ranks < 1) fail("campaign: --ranks must be at least 1 (got {})", ranks);
    if (ranks > 1 && !parallel::built_with_mpi())
      fail("campaign: --ranks {}: this gdrag is built without MPI (docs/parallel.md)", ranks);
    // Here, the thread budget is shared by every rank of every job; a scheduler's job (--job)
    // gets its threads per rank (its tasks' CPUs).
    int threads = o->threads.value_or(spec.threads);
    if (o->job.empty() && o->scheduler.empty() && ranks > 1) {
      const int all = threads > 0 ? threads : static_cast<int>(std::thread::hardware_concurrency());
      threads = std::max(1, all / ranks);
    }
    campaign::CampaignPlan plan =
        campaign::plan_campaign(spec, o->jobs.value_or(spec.jobs), threads);
    campaign::adopt_archived_runs(plan, {o->archived.begin(), o->archived.end()});
    if (!std::filesystem::is_regular_file(spec.base_config))
      fail("{}: campaign.base: the impact config {} does not exist", o->file,
           spec.base_config.string());
    const std::filesystem::path exe = campaign::current_executable();
    if (!o->job.empty()) {
      campaign::SubprocessRunner runner(exe, ranks);
      std::optional<analysis::SummaryOptions> summary;
      if (!o->no_summary) summary = spec.summary;
      campaign::execute_job(plan, runner, o->job, summary, std::cout);
      return;
    }
    if (o->status) {
      const std::vector<campaign::JobStatus> status = campaign::slurm_status(plan);
      std::size_t width = 0;
      for (const campaign::JobStatus& s : status) width = std::max(width, s.what.size());
      for (const campaign::JobStatus& s : status)
        fmt::print("{:<{}}  {}{}{}\n", s.what, width, s.state,
                   s.job.empty() ? "" : " (job " + s.job + ")",
                   s.detail.empty() ? "" : ": " + s.detail);
      return;
    }
    if (o->scheduler == "slurm") {
      campaign::SlurmOptions slurm;
      slurm.executable = exe;
      slurm.campaign_file = std::filesystem::absolute(o->file);
      slurm.archived = {o->archived.begin(), o->archived.end()};
      slurm.summary = !o->no_summary;
      slurm.partition = o->partition;
      slurm.account = o->account;
      slurm.threads = o->threads.value_or(plan.threads_per_job);
      slurm.ranks = ranks;
      slurm.sbatch_args = o->sbatch_args;
      slurm.bed_time = o->time.empty() ? estimated_time(plan, true, slurm.threads) : o->time;
      slurm.run_time = o->time.empty() ? estimated_time(plan, false, slurm.threads) : o->time;
      slurm.summary_time = o->time.empty() ? "0-00:30:00" : o->time;
      const campaign::SubmissionReport report = campaign::submit_to_slurm(plan, slurm);
      for (const std::string& line : report.lines) fmt::print("campaign: {}\n", line);
      if (!report.failures.empty())
        fail(
            "campaign: {} submissions refused:\n  {}\nthe others went on; fix the cause and "
            "submit again (what is queued, running or finished is left alone)",
            report.failures.size(), fmt::join(report.failures, "\n  "));
      return;
    }
    if (o->list || o->list_beds) {
      if (o->list && o->list_beds) fail("campaign: give --list or --list-beds, not both");
      const campaign::PendingCommands pending = o->list
                                                    ? campaign::list_pending_runs(plan, exe, ranks)
                                                    : campaign::list_pending_beds(plan, exe, ranks);
      for (const std::string& line : pending.lines) fmt::print("{}\n", line);
      if (o->list && pending.beds_missing > 0)
        fmt::print(stderr,
                   "note: beds these runs start from are not prepared yet ({}): run the lines of "
                   "`gdrag campaign {} --list-beds` first\n",
                   pending.beds_missing, o->file);
      return;
    }
    campaign::SubprocessRunner runner(exe, ranks);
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
