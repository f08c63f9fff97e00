#pragma once
// Who does a campaign's jobs. The real runner starts the `gdrag` executable itself for each job
// (`gdrag prepare` / `gdrag run` with the job's arguments); tests put in a runner that writes
// synthetic results instead, so that scheduling, resumption and the summary are tested without
// an engine. Runners are called from several threads at once.
#include <filesystem>

#include "gdrag/campaign/campaign_plan.hpp"

namespace gdrag::campaign {

class CampaignRunner {
 public:
  virtual ~CampaignRunner() = default;
  // Each returns when the job has finished and throws UserError saying why when it failed.
  virtual void prepare_bed(const BedJob& bed) = 0;
  virtual void run_impact(const RunJob& run) = 0;
};

// Runs `executable ARGUMENTS` with stdout and stderr going to DIR/prepare.log or DIR/run.log;
// with ranks > 1, as `mpiexec -n RANKS executable ARGUMENTS` (mpiexec from the PATH: Open MPI's
// reads a Slurm job's allocation when it runs in one).
class SubprocessRunner : public CampaignRunner {
 public:
  explicit SubprocessRunner(std::filesystem::path executable, int ranks = 1);
  void prepare_bed(const BedJob& bed) override;
  void run_impact(const RunJob& run) override;

 private:
  // append: the log goes on after what it holds (a resumed run), else it starts empty.
  void execute(const std::vector<std::string>& arguments, const std::filesystem::path& log,
               const std::string& what, bool append = false) const;
  std::filesystem::path executable_;
  int ranks_;
};

// The running gdrag binary (/proc/self/exe), for the runner and for --list.
std::filesystem::path current_executable();

}  // namespace gdrag::campaign
