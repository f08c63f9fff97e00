#pragma once
// Carrying a calibration out: one parameter set at a time, each a small campaign (the beds the
// set needs, prepared or reused, and one impact per launch speed and gravity of the targets)
// done by a campaign runner; each finished run measured once (outcome.json beside it), the
// set's misfit, then the next set from the search (calibration_search.hpp). The folder layout:
//
//   OUT/beds/bNNN_gG/        a bed, named after the first set that needed it
//   OUT/runs/sNNN_gG_vV/     set NNN's impact at g̃ = G and v0 = V: the campaign's run files,
//                            and outcome.json (every quantity the run measures)
//   OUT/calibration.json     best, region, runs; misfit.csv/.md, fig_misfit.png/.svg,
//   OUT/calibrated.toml      the base config with the best set
//
// A stopped calibration resumes (finished runs are kept, the sets are chosen again from the
// same outcomes and so come out the same); --archived folders hold finished runs kept elsewhere.
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "gdrag/calibration/calibration_search.hpp"
#include "gdrag/calibration/calibration_spec.hpp"
#include "gdrag/campaign/campaign_runner.hpp"

namespace gdrag::calibration {

struct CalibrationOptions {
  std::filesystem::path out_dir;
  std::optional<int> jobs, threads;  // default: the file's
  bool resume = false;
  bool report_only = false;  // run nothing: report the sets whose runs are all finished
  std::vector<std::filesystem::path> archived;
};

// One target's measurement in one set.
struct Measurement {
  double value = 0.0, error = 0.0;
  std::string run;  // the run's label
};

struct ParameterSet {
  std::size_t index = 0;
  Eigen::VectorXd unit;                              // coordinates in the unit cube of the ranges
  std::vector<double> values;                        // the parameters' values
  std::string origin;                                // "initial design" or "surrogate"
  std::vector<std::string> runs;                     // labels
  std::vector<std::filesystem::path> folders;        // where each run's results are
  std::vector<std::optional<Measurement>> measured;  // per target
  std::string error;           // why a run could not be measured (then chi2 is unset)
  std::optional<double> chi2;  // Σ ((measured − value) / error)²
  bool meets_targets = false;  // every target within its error
};

struct CalibrationResult {
  std::vector<ParameterSet> sets;
  std::optional<std::size_t> best;  // the set of least χ²
  std::optional<Region> region;     // once a surrogate could be fitted
  std::string stopped_because;
  std::vector<std::filesystem::path> files;
};

CalibrationResult run_calibration(const CalibrationSpec& spec, const CalibrationOptions& options,
                                  campaign::CampaignRunner& runner, std::ostream& progress);

}  // namespace gdrag::calibration
