#pragma once
// Handing a campaign to Slurm: each bed a job, each bed's impacts a job array that starts once
// its bed is done (afterok), the cross-run summary a last job (afterany: it summarizes whatever
// finished). Every job runs `gdrag campaign FILE --job bed:NAME | run:LABEL | summary`, which
// does that one job as the local executor does (execute_job), so a campaign through Slurm gives
// the local campaign's files. The job scripts and what was submitted live in OUT/slurm/:
//
//   OUT/slurm/bed-NAME.sh        one bed's job
//   OUT/slurm/runs-NAME.sh       the job array of the runs of bed NAME (index: the run's place)
//   OUT/slurm/summary.sh         the summary
//   OUT/slurm/jobs.json          each bed's, run's and the summary's last job id
//   OUT/slurm/logs/              Slurm's own output of each job (the runs log into run.log)
//
// Submitting again submits only what is neither finished nor queued nor running; a run its
// scheduler stopped (a time limit: SIGTERM, then SIGKILL) left its checkpoint and resumes.
#include <filesystem>
#include <string>
#include <vector>

#include "gdrag/campaign/campaign_plan.hpp"

namespace gdrag::campaign {

struct SlurmOptions {
  std::filesystem::path executable;     // the gdrag the jobs start
  std::filesystem::path campaign_file;  // passed to every job
  std::vector<std::filesystem::path> archived;
  bool summary = true;
  std::string partition, account;  // empty: the cluster's default
  // --time of each kind of job ([D-]HH:MM:SS or minutes); empty: the partition's default.
  std::string bed_time, run_time, summary_time;
  int threads = 1;                       // --cpus-per-task: the threads of each job
  int ranks = 1;                         // --ntasks: MPI ranks of each job
  std::vector<std::string> sbatch_args;  // more #SBATCH lines, as given ("--mem=4G")
};

struct SubmissionReport {
  std::vector<std::string> lines;     // one per job submitted or left alone
  std::vector<std::string> failures;  // one clear line per refused submission
};

// Writes the job scripts and submits what is missing or failed. UserError when sbatch is not on
// the PATH; a refused submission is a failure line (the jobs that depend on it are not
// submitted, the others are).
SubmissionReport submit_to_slurm(const CampaignPlan& plan, const SlurmOptions& options);

struct JobStatus {
  std::string what;    // "bed NAME", "run LABEL", "summary"
  std::string state;   // "done", "running", "queued", "failed", "not submitted", "not needed"
  std::string job;     // the Slurm job id, when one was submitted
  std::string detail;  // Slurm's state or reason, and for a failure the tail of its log
};

// Each bed's and run's state, from the campaign's folder, `squeue` and, where the cluster keeps
// accounting, `sacct`.
std::vector<JobStatus> slurm_status(const CampaignPlan& plan);

}  // namespace gdrag::campaign
