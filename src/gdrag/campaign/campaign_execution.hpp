#pragma once
// Carrying a campaign plan out: the pending beds are prepared, then the pending runs done,
// `plan.jobs` at a time; what is already there (a checkpoint, a complete summary.json) is kept
// and skipped, so an interrupted campaign resumes where it stopped. A failed job does not stop
// the others; the cross-run summary then covers every finished run.
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "gdrag/analysis/run_summary.hpp"
#include "gdrag/campaign/campaign_plan.hpp"
#include "gdrag/campaign/campaign_runner.hpp"

namespace gdrag::campaign {

struct CampaignOutcome {
  std::size_t beds_prepared = 0, beds_reused = 0;
  std::size_t runs_done = 0, runs_skipped = 0;
  std::vector<std::string> failures;  // one message per failed or skipped-for-its-bed job
  std::optional<analysis::Summary> summary;
};

// `progress` gets one line per job started and finished.
CampaignOutcome execute_campaign(const CampaignPlan& plan, CampaignRunner& runner,
                                 const std::optional<analysis::SummaryOptions>& summary,
                                 std::ostream& progress);

// One job of the plan, done as execute_campaign does it (its settings checked, its labels
// written, the runner called, its outputs checked): "bed:NAME", "run:LABEL" or "summary". A
// finished job is left as it is. What a cluster's job runs (slurm.hpp). UserError when the job
// fails or does not exist, or when a run's bed is not prepared.
void execute_job(const CampaignPlan& plan, CampaignRunner& runner, const std::string& job,
                 const std::optional<analysis::SummaryOptions>& summary, std::ostream& progress);

struct PendingCommands {
  std::vector<std::string> lines;
  std::size_t beds_missing = 0;  // beds the listed runs need that are not prepared yet
};

// --list: one command line per pending run (under `mpiexec -n RANKS` for more than one rank).
// Each run's folder gets its run.json now, so that the labels are there whoever runs the line.
PendingCommands list_pending_runs(const CampaignPlan& plan, const std::filesystem::path& exe,
                                  int ranks = 1);
// --list-beds: one command line per bed not prepared yet that a pending run needs.
PendingCommands list_pending_beds(const CampaignPlan& plan, const std::filesystem::path& exe,
                                  int ranks = 1);

}  // namespace gdrag::campaign
