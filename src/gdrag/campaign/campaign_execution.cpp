#include "gdrag/campaign/campaign_execution.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <functional>
#include <mutex>
#include <thread>

#include "gdrag/core/error.hpp"
#include "gdrag/io/atomic_file.hpp"

namespace gdrag::campaign {
namespace {

// Calls job(i) for each i in [0, count), `workers` at a time. job reports its own failures.
void run_parallel(std::size_t count, int workers, const std::function<void(std::size_t)>& job) {
  std::atomic<std::size_t> next{0};
  const auto work = [&] {
    for (std::size_t i = next++; i < count; i = next++) job(i);
  };
  std::vector<std::thread> threads;
  const auto extra = std::min<std::size_t>(static_cast<std::size_t>(workers), count);
  for (std::size_t t = 1; t < extra; ++t) threads.emplace_back(work);
  work();
  for (std::thread& thread : threads) thread.join();
}

// Progress lines and failures from several workers.
class Journal {
 public:
  explicit Journal(std::ostream& out) : out_(out) {}
  void line(const std::string& text) {
    const std::lock_guard lock(mutex_);
    out_ << text << '\n' << std::flush;
  }
  void failure(const std::string& text) {
    const std::lock_guard lock(mutex_);
    out_ << "  failed: " << text << '\n' << std::flush;
    failures_.push_back(text);
  }
  std::vector<std::string> failures() const { return failures_; }

 private:
  std::ostream& out_;
  std::mutex mutex_;
  std::vector<std::string> failures_;
};

// Runs one job, timing it, and turns any exception into a failure line.
bool attempt(Journal& journal, const std::string& what, const std::function<void()>& job) {
  const auto start = std::chrono::steady_clock::now();
  journal.line("  start " + what);
  try {
    job();
  } catch (const std::exception& error) {
    journal.failure(error.what());
    return false;
  }
  const std::chrono::duration<double> took = std::chrono::steady_clock::now() - start;
  journal.line(fmt::format("  done  {} in {:.1f} s", what, took.count()));
  return true;
}

void write_bed_settings(const BedJob& bed) {
  io::ensure_directory(bed.dir);
  io::write_json(bed.dir / "bed.json", bed.settings);
}

void write_run_labels(const RunJob& run) {
  io::ensure_directory(run.dir);
  io::write_json(run.dir / "run.json", run.labels);
}

// The runs still to do, by index (execute_campaign sorts them out itself, labelling the others).
std::vector<std::size_t> pending_runs(const CampaignPlan& plan) {
  std::vector<std::size_t> pending;
  for (std::size_t i = 0; i < plan.runs.size(); ++i)
    if (!is_finished(plan.runs[i])) pending.push_back(i);
  return pending;
}

// Per bed: whether one of the pending runs starts from it (only those beds are prepared or
// listed).
std::vector<bool> beds_needed(const CampaignPlan& plan, const std::vector<std::size_t>& pending) {
  std::vector<bool> needed(plan.beds.size(), false);
  for (std::size_t i : pending) needed[plan.runs[i].bed_job] = true;
  return needed;
}

}  // namespace

CampaignOutcome execute_campaign(const CampaignPlan& plan, CampaignRunner& runner,
                                 const std::optional<analysis::SummaryOptions>& summary,
                                 std::ostream& progress) {
  // Settings first, for every job: a changed campaign file stops before anything runs.
  for (const BedJob& bed : plan.beds) check_settings(bed.dir / "bed.json", bed.settings);
  for (const RunJob& run : plan.runs) check_settings(run.dir / "run.json", run.labels);

  CampaignOutcome outcome;
  Journal journal(progress);
  std::vector<std::size_t> runs;
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    if (!is_finished(plan.runs[i])) {
      runs.push_back(i);
      continue;
    }
    // Labels for runs done elsewhere by --list lines (an archived copy has its own).
    if (plan.runs[i].archived.empty()) write_run_labels(plan.runs[i]);
    ++outcome.runs_skipped;
  }
  const std::vector<bool> needed = beds_needed(plan, runs);
  std::vector<std::size_t> beds;
  for (std::size_t i = 0; i < plan.beds.size(); ++i) {
    if (is_prepared(plan.beds[i]))
      ++outcome.beds_reused;
    else if (needed[i])
      beds.push_back(i);
  }
  journal.line(fmt::format(
      "campaign: beds: {} to prepare, {} ready; runs: {} to do, {} finished; {} at a time on "
      "{} threads each",
      beds.size(), outcome.beds_reused, runs.size(), outcome.runs_skipped, plan.jobs,
      plan.threads_per_job));

  std::vector<char> bed_ok(plan.beds.size(), 1);
  std::atomic<std::size_t> prepared{0};
  run_parallel(beds.size(), plan.jobs, [&](std::size_t k) {
    const BedJob& bed = plan.beds[beds[k]];
    write_bed_settings(bed);
    bed_ok[beds[k]] = attempt(journal, "bed " + bed.name, [&] {
      runner.prepare_bed(bed);
      if (!is_prepared(bed))
        fail("bed {}: the preparation ended without writing {}", bed.name, bed.checkpoint.string());
    });
    if (bed_ok[beds[k]]) ++prepared;
  });
  outcome.beds_prepared = prepared;

  std::atomic<std::size_t> done{0};
  run_parallel(runs.size(), plan.jobs, [&](std::size_t k) {
    const RunJob& run = plan.runs[runs[k]];
    if (!bed_ok[run.bed_job]) {
      journal.failure(fmt::format("run {}: not run, its bed {} failed", run.label,
                                  plan.beds[run.bed_job].name));
      return;
    }
    write_run_labels(run);
    const bool ok = attempt(journal, "run " + run.label, [&] {
      runner.run_impact(run);
      if (!is_finished(run))
        fail("run {}: the run ended without a complete {}", run.label,
             (run.dir / "summary.json").string());
    });
    if (ok) ++done;
  });
  outcome.runs_done = done;
  outcome.failures = journal.failures();

  if (summary) {
    std::vector<std::filesystem::path> finished;
    for (const RunJob& run : plan.runs)
      if (is_finished(run)) finished.push_back(run.results());
    if (finished.empty()) {
      outcome.failures.push_back("no run finished, so there is nothing to summarize");
    } else {
      try {
        outcome.summary = analysis::summarize_runs(finished, *summary, plan.summary_dir);
      } catch (const UserError& error) {
        outcome.failures.push_back(error.what());
      }
    }
  }
  return outcome;
}

void execute_job(const CampaignPlan& plan, CampaignRunner& runner, const std::string& job,
                 const std::optional<analysis::SummaryOptions>& summary, std::ostream& progress) {
  Journal journal(progress);
  const auto run_or_fail = [&](const std::string& what, const std::function<void()>& body) {
    if (!attempt(journal, what, body))
      fail("campaign: {} failed: {}", what, journal.failures().back());
  };
  if (job.starts_with("bed:")) {
    const std::string name = job.substr(4);
    const auto bed = std::find_if(plan.beds.begin(), plan.beds.end(),
                                  [&](const BedJob& b) { return b.name == name; });
    if (bed == plan.beds.end())
      fail("campaign: --job {}: this campaign has no bed '{}'", job, name);
    check_settings(bed->dir / "bed.json", bed->settings);
    if (is_prepared(*bed)) {
      journal.line("  bed " + name + " is prepared already");
      return;
    }
    write_bed_settings(*bed);
    run_or_fail("bed " + name, [&] {
      runner.prepare_bed(*bed);
      if (!is_prepared(*bed))
        fail("bed {}: the preparation ended without writing {}", name, bed->checkpoint.string());
    });
  } else if (job.starts_with("run:")) {
    const std::string label = job.substr(4);
    const auto run = std::find_if(plan.runs.begin(), plan.runs.end(),
                                  [&](const RunJob& r) { return r.label == label; });
    if (run == plan.runs.end())
      fail("campaign: --job {}: this campaign has no run '{}'", job, label);
    check_settings(run->dir / "run.json", run->labels);
    if (is_finished(*run)) {
      journal.line("  run " + label + " is finished already");
      return;
    }
    const BedJob& bed = plan.beds[run->bed_job];
    if (!is_prepared(bed))
      fail("campaign: run {}: its bed {} is not prepared ({} is missing)", label, bed.name,
           bed.checkpoint.string());
    write_run_labels(*run);
    run_or_fail("run " + label, [&] {
      runner.run_impact(*run);
      if (!is_finished(*run))
        fail("run {}: the run ended without a complete {}", label,
             (run->dir / "summary.json").string());
    });
  } else if (job == "summary") {
    if (!summary) return;
    std::vector<std::filesystem::path> finished;
    for (const RunJob& run : plan.runs)
      if (is_finished(run)) finished.push_back(run.results());
    if (finished.empty()) fail("campaign: no run finished, so there is nothing to summarize");
    const analysis::Summary s = analysis::summarize_runs(finished, *summary, plan.summary_dir);
    journal.line(fmt::format("  summary of {} runs: {}/summary.md", s.runs.size(),
                             plan.summary_dir.string()));
  } else {
    fail("campaign: --job {}: expected bed:NAME, run:LABEL or summary", job);
  }
}

// A listed command line, as the runner would start it.
std::string listed(const std::filesystem::path& exe, const std::vector<std::string>& arguments,
                   int ranks) {
  const std::string line = command_line(exe, arguments);
  return ranks > 1 ? fmt::format("mpiexec -n {} {}", ranks, line) : line;
}

PendingCommands list_pending_runs(const CampaignPlan& plan, const std::filesystem::path& exe,
                                  int ranks) {
  for (const RunJob& run : plan.runs) check_settings(run.dir / "run.json", run.labels);
  PendingCommands pending;
  std::vector<bool> missing(plan.beds.size(), false);
  for (const RunJob& run : plan.runs) {
    if (is_finished(run)) continue;
    write_run_labels(run);
    pending.lines.push_back(listed(exe, run_arguments(run), ranks));
    if (!is_prepared(plan.beds[run.bed_job])) missing[run.bed_job] = true;
  }
  pending.beds_missing = static_cast<std::size_t>(std::count(missing.begin(), missing.end(), true));
  return pending;
}

PendingCommands list_pending_beds(const CampaignPlan& plan, const std::filesystem::path& exe,
                                  int ranks) {
  for (const BedJob& bed : plan.beds) check_settings(bed.dir / "bed.json", bed.settings);
  const std::vector<bool> needed = beds_needed(plan, pending_runs(plan));
  PendingCommands pending;
  for (std::size_t i = 0; i < plan.beds.size(); ++i) {
    const BedJob& bed = plan.beds[i];
    if (is_prepared(bed) || !needed[i]) continue;
    write_bed_settings(bed);
    pending.lines.push_back(listed(exe, prepare_arguments(bed), ranks));
    ++pending.beds_missing;
  }
  return pending;
}

}  // namespace gdrag::campaign
