// `gdrag calibrate CALIBRATION.toml --out DIR`: grain parameters whose simulated impacts
// reproduce measured drag (docs/calibration.md).
#include <fmt/format.h>

#include <iostream>

#include "gdrag/calibration/calibration_run.hpp"
#include "gdrag/campaign/campaign_runner.hpp"
#include "gdrag/cli/cli_support.hpp"
#include "gdrag/core/error.hpp"

namespace gdrag::cli {

void add_calibrate_command(CLI::App& app) {
  struct Options {
    std::string file, out;
    bool resume = false, report = false;
    std::optional<int> jobs, threads;
    std::vector<std::string> archived;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "calibrate",
      "Find grain parameters whose impacts reproduce measured drag (a surrogate-led "
      "search over prepared beds and impacts)");
  cmd->add_option("calibration", o->file, "Calibration file (TOML)")->required();
  cmd->add_option("--out", o->out, "Output folder")->required();
  cmd->add_option("--jobs", o->jobs, "Runs at once (default: the file's jobs, or 1)");
  cmd->add_option("--threads", o->threads,
                  "Threads of all jobs together (default: the file's threads, or all cores)");
  cmd->add_flag("--resume", o->resume,
                "Continue a stopped calibration in --out (finished runs are kept)");
  cmd->add_flag("--report", o->report,
                "Run nothing: write calibration.json, the table and the figure from the sets "
                "whose runs are finished");
  cmd->add_option("--archived", o->archived,
                  "A folder of finished runs kept elsewhere (e.g. docs/calibration/runs): a run "
                  "found there with this calibration's run.json is not run again (repeatable)");
  set_action(*cmd, [o] {
    const calibration::CalibrationSpec spec = calibration::read_calibration(o->file);
    calibration::CalibrationOptions options;
    options.out_dir = std::filesystem::weakly_canonical(std::filesystem::absolute(o->out));
    options.jobs = o->jobs;
    options.threads = o->threads;
    options.resume = o->resume;
    options.report_only = o->report;
    options.archived = {o->archived.begin(), o->archived.end()};
    campaign::SubprocessRunner runner(campaign::current_executable());
    const calibration::CalibrationResult result =
        calibration::run_calibration(spec, options, runner, std::cout);
    fmt::print("calibrate: {} sets; stopped by {}\n", result.sets.size(), result.stopped_because);
    if (result.best) {
      const calibration::ParameterSet& best = result.sets[*result.best];
      fmt::print("  best: set {}, chi2 = {:.4g} over {} targets{}\n", best.index, *best.chi2,
                 spec.targets.size(), best.meets_targets ? " (every target met)" : "");
      for (std::size_t k = 0; k < spec.parameters.size(); ++k)
        fmt::print("    {} = {:.6g}\n", spec.parameters[k].key, best.values[k]);
    }
    if (result.region)
      fmt::print("  consistent region: {} of {} candidates (calibration.json: region)\n",
                 result.region->points, result.region->candidates);
    fmt::print("  {}/calibration.json and {} more files\n", options.out_dir.string(),
               result.files.empty() ? 0 : result.files.size() - 1);
  });
}

}  // namespace gdrag::cli
