#include "gdrag/campaign/slurm.hpp"

#include <sys/stat.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "gdrag/core/error.hpp"
#include "gdrag/io/atomic_file.hpp"
#include "gdrag/io/json_file.hpp"

namespace gdrag::campaign {
namespace {

struct CommandOutput {
  int exit_code = -1;
  std::string text;  // stdout and stderr together
};

// Runs a command (words quoted for the shell) and collects what it prints.
CommandOutput run_command(const std::vector<std::string>& words) {
  std::vector<std::string> rest(words.begin() + 1, words.end());
  const std::string line = command_line(words.front(), rest) + " 2>&1";
  CommandOutput out;
  FILE* pipe = popen(line.c_str(), "r");
  if (pipe == nullptr) return out;
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) out.text.append(buffer.data(), n);
  const int status = pclose(pipe);
  out.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

bool on_path(const std::string& tool) {
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path != nullptr ? path : "");
  std::string dir;
  while (std::getline(dirs, dir, ':'))
    if (!dir.empty() && access((std::filesystem::path(dir) / tool).c_str(), X_OK) == 0) return true;
  return false;
}

// The last non-empty line of a command's output, for one-line messages.
std::string last_line(const std::string& text) {
  std::istringstream in(text);
  std::string line, last;
  while (std::getline(in, line))
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  return last;
}

// The last `count` non-empty lines of a log, joined with " | ".
std::string log_tail(const std::filesystem::path& log, std::size_t count = 2) {
  std::ifstream in(log);
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) {
    // Progress lines redraw themselves with carriage returns: keep the last drawing.
    if (const auto cr = line.find_last_of('\r'); cr != std::string::npos)
      line = line.substr(cr + 1);
    if (line.find_first_not_of(" \t") != std::string::npos) lines.push_back(line);
  }
  std::string tail;
  for (std::size_t i = lines.size() > count ? lines.size() - count : 0; i < lines.size(); ++i)
    tail += (tail.empty() ? "" : " | ") + lines[i];
  return tail.empty() ? "(" + log.string() + " is empty or missing)" : tail;
}

std::filesystem::path slurm_dir(const CampaignPlan& plan) {
  return plan.out_dir / "slurm";
}

// jobs.json: "bed:NAME", "run:LABEL", "summary" → the last job id submitted for it.
std::map<std::string, std::string> read_records(const CampaignPlan& plan) {
  std::map<std::string, std::string> records;
  const std::filesystem::path file = slurm_dir(plan) / "jobs.json";
  if (!std::filesystem::exists(file)) return records;
  const io::Json j = io::read_json(file);
  if (!j.is_object()) fail("{}: expected an object of job ids", file.string());
  for (const auto& [key, value] : j.items())
    if (value.is_string()) records[key] = value.get<std::string>();
  return records;
}

void write_records(const CampaignPlan& plan, const std::map<std::string, std::string>& records) {
  io::Json j = io::Json::object();
  for (const auto& [key, value] : records) j[key] = value;
  io::write_json(slurm_dir(plan) / "jobs.json", j);
}

struct QueueEntry {
  std::string state, reason;
};

// squeue's view of every job it still holds (finished ones for MinJobAge), array tasks one by
// one: job id ("123" or "123_4") → state and reason.
std::map<std::string, QueueEntry> read_queue() {
  std::map<std::string, QueueEntry> queue;
  const CommandOutput out = run_command({"squeue", "-h", "-r", "--states=all", "-o", "%i|%T|%r"});
  if (out.exit_code != 0) fail("campaign: squeue failed: {}", last_line(out.text));
  std::istringstream in(out.text);
  std::string line;
  while (std::getline(in, line)) {
    const auto a = line.find('|'), b = line.rfind('|');
    if (a == std::string::npos || a == b) continue;
    queue[line.substr(0, a)] = {line.substr(a + 1, b - a - 1), line.substr(b + 1)};
  }
  return queue;
}

// sacct's states of jobs squeue has forgotten, where the cluster keeps accounting; empty when
// it does not (then sacct says so and fails).
std::map<std::string, std::string> read_accounting(const std::vector<std::string>& ids) {
  std::map<std::string, std::string> states;
  if (ids.empty() || !on_path("sacct")) return states;
  std::string list;
  for (const std::string& id : ids) list += (list.empty() ? "" : ",") + id;
  const CommandOutput out =
      run_command({"sacct", "-n", "-P", "-X", "-o", "JobID,State", "-j", list});
  if (out.exit_code != 0) return states;
  std::istringstream in(out.text);
  std::string line;
  while (std::getline(in, line)) {
    const auto bar = line.find('|');
    if (bar == std::string::npos) continue;
    std::string state = line.substr(bar + 1);
    if (const auto space = state.find(' '); space != std::string::npos) state.resize(space);
    states[line.substr(0, bar)] = state;  // "CANCELLED by 0" → "CANCELLED"
  }
  return states;
}

bool is_queued(const std::string& state) {
  return state == "PENDING" || state == "REQUEUED" || state == "REQUEUE_HOLD" ||
         state == "REQUEUE_FED" || state == "RESV_DEL_HOLD" || state == "SUSPENDED";
}
bool is_running(const std::string& state) {
  return state == "RUNNING" || state == "CONFIGURING" || state == "COMPLETING" ||
         state == "STAGE_OUT" || state == "RESIZING" || state == "SIGNALING";
}

// What one bed's or run's job is doing. `finished`: its outputs are complete.
JobStatus status_of(const std::string& what, const std::string& key, bool finished,
                    const std::filesystem::path& log,
                    const std::map<std::string, std::string>& records,
                    const std::map<std::string, QueueEntry>& queue,
                    const std::map<std::string, std::string>& accounting) {
  JobStatus s;
  s.what = what;
  if (const auto r = records.find(key); r != records.end()) s.job = r->second;
  if (finished) {
    s.state = "done";
    return s;
  }
  if (s.job.empty()) {
    s.state = "not submitted";
    return s;
  }
  if (const auto q = queue.find(s.job); q != queue.end()) {
    const QueueEntry& e = q->second;
    if (e.reason == "DependencyNeverSatisfied") {
      s.state = "failed";
      s.detail = e.state + ": never started, the job it waited for failed";
    } else if (is_queued(e.state)) {
      s.state = "queued";
      s.detail = e.reason == "None" ? e.state : e.state + ", " + e.reason;
    } else if (is_running(e.state)) {
      s.state = "running";
      s.detail = log_tail(log, 1);
    } else {
      s.state = "failed";
      s.detail = e.state + ": " + log_tail(log);
    }
    return s;
  }
  s.state = "failed";
  const auto a = accounting.find(s.job);
  s.detail = (a != accounting.end() ? a->second : "ended") + ": " + log_tail(log);
  return s;
}

std::vector<JobStatus> status_with(const CampaignPlan& plan,
                                   const std::map<std::string, std::string>& records,
                                   const std::map<std::string, QueueEntry>& queue) {
  std::vector<std::string> forgotten;
  for (const auto& [key, id] : records)
    if (!queue.contains(id)) forgotten.push_back(id);
  const std::map<std::string, std::string> accounting = read_accounting(forgotten);
  std::vector<bool> needed(plan.beds.size(), false);
  for (const RunJob& run : plan.runs)
    if (!is_finished(run)) needed[run.bed_job] = true;
  std::vector<JobStatus> out;
  for (std::size_t b = 0; b < plan.beds.size(); ++b) {
    const BedJob& bed = plan.beds[b];
    out.push_back(status_of("bed " + bed.name, "bed:" + bed.name, is_prepared(bed),
                            bed.dir / "prepare.log", records, queue, accounting));
    // A bed whose runs are all finished (here or archived) is not needed any more.
    if (!needed[b] && out.back().state == "not submitted") out.back().state = "not needed";
  }
  for (const RunJob& run : plan.runs)
    out.push_back(status_of("run " + run.label, "run:" + run.label, is_finished(run),
                            run.dir / "run.log", records, queue, accounting));
  // The summary, once one was submitted: done when its job has ended and left its table.
  if (const auto r = records.find("summary"); r != records.end()) {
    const auto q = queue.find(r->second);
    const bool ended =
        q == queue.end() || !(is_queued(q->second.state) || is_running(q->second.state));
    const bool written = std::filesystem::is_regular_file(plan.summary_dir / "summary.json");
    out.push_back(status_of("summary", "summary", ended && written,
                            slurm_dir(plan) / "logs" / ("summary-" + r->second + ".out"), records,
                            queue, accounting));
  }
  return out;
}

// The script's header: what every job of the campaign asks of Slurm.
std::string script_head(const SlurmOptions& o, const std::string& name, const std::string& time,
                        const std::filesystem::path& output) {
  std::string head = "#!/bin/bash\n";
  head += "# A job of gdrag campaign " + o.campaign_file.string() +
          ", written by `gdrag campaign --scheduler slurm`.\n"
          "# Submit it again by hand with `sbatch THIS_FILE` (a job array: `sbatch --array=N "
          "THIS_FILE`).\n";
  head += "#SBATCH --job-name=" + name + "\n";
  head += "#SBATCH --output=" + output.string() + "\n";
  head += fmt::format("#SBATCH --ntasks={}\n#SBATCH --cpus-per-task={}\n", o.ranks, o.threads);
  if (!time.empty()) head += "#SBATCH --time=" + time + "\n";
  if (!o.partition.empty()) head += "#SBATCH --partition=" + o.partition + "\n";
  if (!o.account.empty()) head += "#SBATCH --account=" + o.account + "\n";
  for (const std::string& arg : o.sbatch_args) head += "#SBATCH " + arg + "\n";
  return head + "set -euo pipefail\n";
}

// The job's command: one job of the campaign, done as the local executor does it.
std::string job_command(const CampaignPlan& plan, const SlurmOptions& o, const std::string& job) {
  std::vector<std::string> arguments = {
      "campaign",  o.campaign_file.string(), "--out", plan.out_dir.string(), "--jobs", "1",
      "--threads", std::to_string(o.threads)};
  for (const std::filesystem::path& a : o.archived) {
    arguments.push_back("--archived");
    arguments.push_back(a.string());
  }
  if (!o.summary) arguments.push_back("--no-summary");
  if (o.ranks > 1) {  // the job's gdrag runs under mpiexec on the job's tasks
    arguments.push_back("--ranks");
    arguments.push_back(std::to_string(o.ranks));
  }
  arguments.push_back("--job");
  // The array's index picks the run; the word stays unquoted for the shell to expand.
  const std::string line = command_line(o.executable, arguments);
  return "exec " + line + " " + job + "\n";
}

void write_script(const std::filesystem::path& file, const std::string& text) {
  io::write_file_atomically(file, [&](std::ostream& out) { out << text; });
  chmod(file.c_str(), 0755);
}

// sbatch FILE with `extra` options; the job id, or the error line.
struct Submitted {
  std::string id, error;
};
Submitted sbatch(const std::vector<std::string>& extra, const std::filesystem::path& script) {
  std::vector<std::string> words = {"sbatch", "--parsable"};
  words.insert(words.end(), extra.begin(), extra.end());
  words.push_back(script.string());
  const CommandOutput out = run_command(words);
  const std::string last = last_line(out.text);
  if (out.exit_code != 0 || last.empty() || last.find_first_not_of("0123456789;") == 0)
    return {"", last.empty() ? fmt::format("sbatch exited with code {}", out.exit_code) : last};
  return {last.substr(0, last.find(';')), ""};
}

}  // namespace

std::vector<JobStatus> slurm_status(const CampaignPlan& plan) {
  if (!on_path("squeue"))
    fail("campaign --status: squeue is not on the PATH (is this a Slurm cluster's node?)");
  return status_with(plan, read_records(plan), read_queue());
}

SubmissionReport submit_to_slurm(const CampaignPlan& plan, const SlurmOptions& options) {
  for (const char* tool : {"sbatch", "squeue"})
    if (!on_path(tool))
      fail(
          "campaign --scheduler slurm: {} is not on the PATH: run this on a node of the Slurm "
          "cluster (a login node), or without --scheduler to run here",
          tool);
  for (const BedJob& bed : plan.beds) check_settings(bed.dir / "bed.json", bed.settings);
  for (const RunJob& run : plan.runs) check_settings(run.dir / "run.json", run.labels);
  const std::filesystem::path dir = slurm_dir(plan);
  io::ensure_directory(dir / "logs");

  std::map<std::string, std::string> records = read_records(plan);
  const std::vector<JobStatus> status = status_with(plan, records, read_queue());
  const auto state_of = [&](const std::string& what) {
    for (const JobStatus& s : status)
      if (s.what == what) return s;
    return JobStatus{};
  };
  SubmissionReport report;
  std::vector<std::string> waited;  // jobs the summary waits for
  // A job left pending forever (its bed failed) is cancelled before its run is submitted again.
  const auto cancel_stuck = [&](const JobStatus& s) {
    if (s.state == "failed" && s.detail.starts_with("PENDING"))
      (void)run_command({"scancel", s.job});
  };

  for (std::size_t b = 0; b < plan.beds.size(); ++b) {
    const BedJob& bed = plan.beds[b];
    std::vector<std::size_t> runs;  // indices into plan.runs, in the bed's order
    for (std::size_t r = 0; r < plan.runs.size(); ++r)
      if (plan.runs[r].bed_job == b) runs.push_back(r);
    std::vector<std::size_t> to_submit;  // places in `runs`
    for (std::size_t k = 0; k < runs.size(); ++k) {
      const JobStatus s = state_of("run " + plan.runs[runs[k]].label);
      if (s.state == "failed" || s.state == "not submitted") {
        cancel_stuck(s);
        to_submit.push_back(k);
      } else if (s.state == "queued" || s.state == "running") {
        waited.push_back(s.job);
        report.lines.push_back(
            fmt::format("run {}: {} (job {})", plan.runs[runs[k]].label, s.state, s.job));
      }
    }
    // The bed: done, on its way, or submitted now when its runs need it.
    const JobStatus bed_state = state_of("bed " + bed.name);
    std::string bed_job;
    if (bed_state.state == "queued" || bed_state.state == "running") {
      bed_job = bed_state.job;
      report.lines.push_back(
          fmt::format("bed {}: {} (job {})", bed.name, bed_state.state, bed_job));
    } else if (bed_state.state != "done" && !to_submit.empty()) {
      cancel_stuck(bed_state);
      const std::filesystem::path script = dir / ("bed-" + bed.name + ".sh");
      write_script(script, script_head(options, "gdrag-bed-" + bed.name, options.bed_time,
                                       dir / "logs" / ("bed-" + bed.name + "-%j.out")) +
                               job_command(plan, options, "bed:" + bed.name));
      const Submitted s = sbatch({}, script);
      if (!s.error.empty()) {
        report.failures.push_back(
            fmt::format("bed {}: sbatch refused {}: {}; its {} runs are not "
                        "submitted",
                        bed.name, script.string(), s.error, to_submit.size()));
        continue;
      }
      bed_job = s.id;
      records["bed:" + bed.name] = bed_job;
      write_records(plan, records);
      report.lines.push_back(fmt::format("bed {}: submitted as job {}", bed.name, bed_job));
    }
    if (!bed_job.empty()) waited.push_back(bed_job);
    if (to_submit.empty()) continue;

    std::string labels, indices;
    for (const std::size_t r : runs) labels += " " + plan.runs[r].label;
    for (const std::size_t k : to_submit)
      indices += (indices.empty() ? "" : ",") + std::to_string(k);
    const std::filesystem::path script = dir / ("runs-" + bed.name + ".sh");
    write_script(script, script_head(options, "gdrag-runs-" + bed.name, options.run_time,
                                     dir / "logs" / ("run-" + bed.name + "-%A_%a.out")) +
                             "# The runs of bed " + bed.name + ", by the array's index:\n" +
                             "labels=(" + labels.substr(1) + ")\n" +
                             job_command(plan, options, "\"run:${labels[$SLURM_ARRAY_TASK_ID]}\""));
    std::vector<std::string> extra = {"--array=" + indices};
    // Cancelled, not left pending, when the bed fails: so the summary after it can start.
    if (!bed_job.empty())
      extra.insert(extra.end(), {"--dependency=afterok:" + bed_job, "--kill-on-invalid-dep=yes"});
    const Submitted s = sbatch(extra, script);
    if (!s.error.empty()) {
      report.failures.push_back(
          fmt::format("runs of bed {}: sbatch refused {}: {}", bed.name, script.string(), s.error));
      continue;
    }
    for (const std::size_t k : to_submit)
      records["run:" + plan.runs[runs[k]].label] = fmt::format("{}_{}", s.id, k);
    write_records(plan, records);
    waited.push_back(s.id);
    report.lines.push_back(fmt::format("runs of bed {}: submitted as job array {} ({} runs{})",
                                       bed.name, s.id, to_submit.size(),
                                       bed_job.empty() ? "" : ", after job " + bed_job));
  }

  if (options.summary && !waited.empty()) {
    const std::filesystem::path script = dir / "summary.sh";
    write_script(script, script_head(options, "gdrag-summary", options.summary_time,
                                     dir / "logs" / "summary-%j.out") +
                             job_command(plan, options, "summary"));
    std::set<std::string> jobs;  // array tasks wait as their array
    for (const std::string& id : waited) jobs.insert(id.substr(0, id.find('_')));
    std::string after;
    for (const std::string& id : jobs) after += ":" + id;
    const Submitted s = sbatch({"--dependency=afterany" + after}, script);
    if (!s.error.empty()) {
      report.failures.push_back(
          fmt::format("summary: sbatch refused {}: {}", script.string(), s.error));
    } else {
      records["summary"] = s.id;
      write_records(plan, records);
      report.lines.push_back(fmt::format("summary: submitted as job {}, after the others", s.id));
    }
  }
  if (waited.empty() && report.failures.empty())
    report.lines.push_back("nothing to submit: every bed and run is finished");
  return report;
}

}  // namespace gdrag::campaign
