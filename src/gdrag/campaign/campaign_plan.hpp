#pragma once
// What a campaign does, as data: one preparation per (bed, gravity) — the bed relaxes at the
// impact's gravity, so each gravity needs its own — and one run per (bed, gravity, v0), each
// with its folder and the `gdrag` arguments that do it. The folder layout:
//
//   OUT/beds/NAME_gG/            relaxed.gdck, bed.json (its settings), prepare.log
//   OUT/runs/NAME_gG_vV/         trajectory.csv/.json, summary.json, run.json (labels), run.log
//   OUT/summary/                 the cross-run table and figures
//
// G is g̃ (3 significant digits), V is v0 in m/s (2 decimals).
#include <filesystem>
#include <string>
#include <vector>

#include "gdrag/campaign/campaign_spec.hpp"
#include "gdrag/io/json_file.hpp"

namespace gdrag::campaign {

struct BedJob {
  std::string name;  // NAME_gG
  std::string bed;   // the variant's name
  double gravity = 0.0;
  std::filesystem::path dir;
  std::filesystem::path checkpoint;
  std::vector<std::string> arguments;  // after the executable: prepare CONFIG --out ... --set ...
  io::Json settings;                   // what makes the bed; bed.json
};

struct RunJob {
  std::string label;        // NAME_gG_vV
  std::size_t bed_job = 0;  // index into CampaignPlan::beds
  std::string bed;
  std::string material;
  double gravity = 0.0;
  double g_tilde = 0.0;
  double v0 = 0.0;
  std::filesystem::path dir;
  std::vector<std::string> arguments;  // run CONFIG --out ... --from CKPT --threads T --set ...
  io::Json labels;                     // run.json: the labels summarize_runs reads, and settings
  // A finished copy of this run kept elsewhere (adopt_archived_runs): it counts as done, and
  // the summary reads it from there. Empty: none.
  std::filesystem::path archived;
  // Where the run's finished outputs are: its archived copy, or its folder.
  const std::filesystem::path& results() const { return archived.empty() ? dir : archived; }
};

struct CampaignPlan {
  std::vector<BedJob> beds;
  std::vector<RunJob> runs;
  std::filesystem::path out_dir;
  std::filesystem::path summary_dir;
  int jobs = 1;
  int threads_per_job = 1;
};

// `jobs` runs at once share `threads` (0: all cores); each gets threads / jobs.
CampaignPlan plan_campaign(const CampaignSpec& spec, int jobs, int threads);

// A bed is prepared when its checkpoint exists (written whole by `gdrag prepare`); a run is
// finished when its summary.json is complete JSON (written last, whole, by `gdrag run`), in its
// folder or in its archived copy.
bool is_prepared(const BedJob& bed);
bool is_finished(const RunJob& run);

// Finished runs kept outside the campaign's folder, such as a repository's committed results
// (archives/LABEL/, as scripts/archive-run.sh leaves them): a run found finished there, with the
// run.json this campaign writes, is not run again. UserError when the copy was made with other
// settings.
void adopt_archived_runs(CampaignPlan& plan, const std::vector<std::filesystem::path>& archives);
// The command's arguments for a run: with --resume when an interrupted run left an impact
// checkpoint in its folder (gdrag run --resume then continues it to the same outputs).
std::vector<std::string> run_arguments(const RunJob& run);
// The same for a bed: with --resume when an interrupted preparation left a stage checkpoint or
// its settled bed (prepared.gdck) in its folder.
std::vector<std::string> prepare_arguments(const BedJob& bed);

// UserError when the folder holds a bed or run made with other settings (a changed campaign
// file): mixing them would be silent nonsense.
void check_settings(const std::filesystem::path& file, const io::Json& expected);

// What a plan's argument lists are made of, for the campaign and the plans like it (a
// calibration's sets): a TOML float that reads back as the same double ("0.3", "2.0"); overrides
// as KEY=VALUE; each of them after a --set; the thread budget (threads, or all cores for 0).
std::string toml_float(double value);
std::vector<std::string> assignments(const std::vector<io::ConfigOverride>& overrides);
void append_sets(std::vector<std::string>& arguments, const std::vector<std::string>& sets);
int thread_budget(int threads);

// A run's `gdrag run` arguments and its run.json labels, from its fields (label, bed, material,
// gravity, v0, dir), its bed, the config and the --set assignments; paths in the labels are
// relative to the plan's output folder.
void set_run_command(RunJob& run, const BedJob& bed, const std::string& config,
                     const std::filesystem::path& out_dir, const std::string& threads,
                     const std::vector<std::string>& sets);

// One line a shell runs: the executable and the arguments, quoted where needed.
std::string command_line(const std::filesystem::path& executable,
                         const std::vector<std::string>& arguments);

}  // namespace gdrag::campaign
