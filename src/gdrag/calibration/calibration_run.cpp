#include "gdrag/calibration/calibration_run.hpp"

#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <thread>

#include "gdrag/analysis/run_summary.hpp"
#include "gdrag/campaign/campaign_execution.hpp"
#include "gdrag/campaign/campaign_plan.hpp"
#include "gdrag/core/error.hpp"
#include "gdrag/io/atomic_file.hpp"
#include "gdrag/io/gnuplot.hpp"
#include "gdrag/io/json_file.hpp"

namespace gdrag::calibration {
namespace {

using campaign::append_sets;
using campaign::assignments;
using campaign::thread_budget;
using campaign::toml_float;

// Candidates the search and the region are judged on (Halton points in the unit cube).
constexpr std::size_t kCandidates = 4096;

// A parameter's value at a unit-cube coordinate, rounded to the decimal digit below a
// ten-thousandth of its range, so that folder labels and --set values read well (0.6, not
// 0.6000000000000001: dividing by an exact power of ten rounds once); the set's coordinate
// follows the rounding.
double parameter_value(const Parameter& p, double unit) {
  const double digits = std::ceil(-std::log10((p.high - p.low) * 1e-4));
  const double value = p.low + unit * (p.high - p.low);
  if (digits < 0) {
    const double quantum = std::pow(10.0, -digits);  // a whole number: exact
    return std::round(value / quantum) * quantum;
  }
  const double scale = std::pow(10.0, digits);
  return std::round(value * scale) / scale;
}

std::string assignment(const std::string& key, double value) {
  return key + "=" + toml_float(value);
}

// Builds each set's campaign plan, reusing a bed wherever the settings that shape it recur.
class SetPlanner {
 public:
  SetPlanner(const CalibrationSpec& spec, const CalibrationOptions& options)
      : spec_(spec), out_(options.out_dir) {
    plan_jobs_ = options.jobs.value_or(spec.jobs);
    const int budget = thread_budget(options.threads.value_or(spec.threads));
    if (plan_jobs_ < 1) fail("calibrate: --jobs must be at least 1, found {}", plan_jobs_);
    if (plan_jobs_ > budget)
      fail("calibrate: {} jobs at once do not fit in a budget of {} threads (--threads)",
           plan_jobs_, budget);
    threads_per_job_ = budget / plan_jobs_;
  }

  campaign::CampaignPlan plan(const ParameterSet& set) {
    campaign::CampaignPlan plan;
    plan.jobs = plan_jobs_;
    plan.threads_per_job = threads_per_job_;
    const std::string config = spec_.base_config.string();
    const std::string config_from_out = io::relative_to(config, out_);
    const std::string threads = std::to_string(threads_per_job_);
    std::vector<std::string> bed_sets = assignments(spec_.common_overrides);
    std::vector<std::string> impact_sets;
    for (std::size_t k = 0; k < spec_.parameters.size(); ++k) {
      const Parameter& p = spec_.parameters[k];
      (p.shapes_bed ? bed_sets : impact_sets).push_back(assignment(p.key, set.values[k]));
    }
    std::map<double, std::size_t> bed_of_gravity;  // index into plan.beds
    for (const auto& [v0, gravity] : impacts_per_set(spec_)) {
      const double g_tilde = gravity / spec_.earth_gravity;
      std::vector<std::string> sets = bed_sets;
      // The impact config takes gravity as a vector pointing down.
      sets.push_back(fmt::format("{}=[0.0, 0.0, {}]", spec_.gravity_key,
                                 toml_float(gravity > 0 ? -gravity : 0.0)));
      if (!bed_of_gravity.contains(gravity)) {
        bed_of_gravity[gravity] = plan.beds.size();
        plan.beds.push_back(bed(set, gravity, sets, config, config_from_out, threads));
      }
      const campaign::BedJob& bed = plan.beds[bed_of_gravity[gravity]];
      campaign::RunJob run;
      run.label = fmt::format("s{:03}_g{:.3g}_v{:.2f}", set.index, g_tilde, v0);
      run.bed_job = bed_of_gravity[gravity];
      run.bed = bed.name;
      run.material = fmt::format("s{:03}", set.index);
      run.gravity = gravity;
      run.g_tilde = g_tilde;
      run.v0 = v0;
      run.dir = out_ / "runs" / run.label;
      std::vector<std::string> run_sets = sets;
      run_sets.insert(run_sets.end(), impact_sets.begin(), impact_sets.end());
      run_sets.push_back(spec_.v0_key + "=" + toml_float(v0));
      campaign::set_run_command(run, bed, config, out_, threads, run_sets);
      plan.runs.push_back(std::move(run));
    }
    return plan;
  }

 private:
  // The bed for these settings at this gravity: the one an earlier set made, or a new one
  // named after this set.
  campaign::BedJob bed(const ParameterSet& set, double gravity,
                       const std::vector<std::string>& sets, const std::string& config,
                       const std::string& config_from_out, const std::string& threads) {
    const std::string key = fmt::format("{}", fmt::join(sets, "\n"));
    const auto it = bed_owner_.emplace(key, set.index).first;
    campaign::BedJob bed;
    bed.name = fmt::format("b{:03}_g{:.3g}", it->second, gravity / spec_.earth_gravity);
    bed.bed = bed.name;
    bed.gravity = gravity;
    bed.dir = out_ / "beds" / bed.name;
    bed.checkpoint = bed.dir / "relaxed.gdck";
    bed.arguments = {"prepare", config, "--out", bed.dir.string(), "--threads", threads};
    append_sets(bed.arguments, sets);
    bed.settings = {
        {"bed", bed.name}, {"gravity", gravity}, {"config", config_from_out}, {"set", sets}};
    return bed;
  }

  const CalibrationSpec& spec_;
  std::filesystem::path out_;
  int plan_jobs_ = 1, threads_per_job_ = 1;
  std::map<std::string, std::size_t> bed_owner_;
};

// Every quantity one finished run measures, from its trajectory's fit and its summary.json:
// written once to outcome.json beside it and read from there afterwards, so that an archived
// copy (thinned rows) gives the same numbers.
io::Json measure_run(const std::filesystem::path& dir) {
  const std::filesystem::path file = dir / "outcome.json";
  if (std::filesystem::is_regular_file(file)) return io::read_json(file);
  const analysis::RunRecord record = analysis::analyze_run(dir, analysis::SummaryOptions{});
  if (!record.analysis)
    fail("{}: the trajectory could not be fitted: {}", dir.string(), record.error);
  const analysis::TrajectoryAnalysis& a = *record.analysis;
  io::Json out = {{"cgd", a.cgd}, {"cgd_err", a.cgd_err}, {"v0", a.fit.v0}};
  if (a.fit.kappa_fitted) {
    out["kappa"] = a.fit.kappa;
    out["kappa_err"] = a.fit.kappa_err;
  }
  if (a.stress.through_zero) {
    out["stress_slope"] = a.stress.through_zero->slope;
    out["stress_slope_err"] = a.stress.through_zero->slope_err;
  }
  const io::Json summary = io::read_json(dir / "summary.json");
  if (summary.contains("impact") && summary["impact"].contains("max_depth"))
    out["depth"] = summary["impact"]["max_depth"];
  io::write_json(file, out);
  return out;
}

std::optional<Measurement> measurement(const io::Json& outcome, Quantity quantity,
                                       const std::string& run) {
  const std::string key = quantity_name(quantity);
  if (!outcome.contains(key)) return std::nullopt;
  Measurement m;
  m.value = outcome[key].get<double>();
  // The deepest point has no fit error: it is exact for the run.
  m.error = outcome.value(key + "_err", 0.0);
  m.run = run;
  return m;
}

void measure_set(const CalibrationSpec& spec, const campaign::CampaignPlan& plan,
                 ParameterSet& set) {
  const std::vector<std::pair<double, double>> impacts = impacts_per_set(spec);
  set.measured.assign(spec.targets.size(), std::nullopt);
  double chi2 = 0.0;
  bool meets = true;
  for (std::size_t t = 0; t < spec.targets.size(); ++t) {
    const Target& target = spec.targets[t];
    const auto impact =
        std::find(impacts.begin(), impacts.end(), std::make_pair(target.v0, target.gravity));
    const campaign::RunJob& run = plan.runs[impact - impacts.begin()];
    try {
      set.measured[t] = measurement(measure_run(run.results()), target.quantity, run.label);
    } catch (const UserError& error) {
      set.error = error.what();
      return;
    }
    if (!set.measured[t]) {
      set.error = fmt::format("run {} measures no {}", run.label, quantity_name(target.quantity));
      return;
    }
    const double pull = (set.measured[t]->value - target.value) / target.error;
    chi2 += pull * pull;
    meets = meets && std::abs(pull) <= 1.0;
  }
  set.chi2 = chi2;
  set.meets_targets = meets;
}

// The surrogate over the sets measured so far; none until there are two.
std::optional<Surrogate> surrogate_of(const CalibrationSpec& spec,
                                      const std::vector<ParameterSet>& sets) {
  std::vector<const ParameterSet*> measured;
  for (const ParameterSet& s : sets)
    if (s.chi2) measured.push_back(&s);
  if (measured.size() < 2) return std::nullopt;
  const Eigen::Index n = static_cast<Eigen::Index>(measured.size());
  const Eigen::Index dims = static_cast<Eigen::Index>(spec.parameters.size());
  const Eigen::Index targets = static_cast<Eigen::Index>(spec.targets.size());
  Eigen::MatrixXd points(n, dims), values(n, targets), errors(n, targets);
  for (Eigen::Index i = 0; i < n; ++i) {
    points.row(i) = measured[i]->unit;
    for (Eigen::Index t = 0; t < targets; ++t) {
      values(i, t) = measured[i]->measured[t]->value;
      errors(i, t) = measured[i]->measured[t]->error;
    }
  }
  std::vector<TargetValue> goal;
  for (const Target& t : spec.targets) goal.push_back({t.value, t.error});
  return fit_surrogate(points, values, errors, goal);
}

io::Json parameter_values(const CalibrationSpec& spec, const Eigen::VectorXd& unit) {
  io::Json out = io::Json::object();
  for (std::size_t k = 0; k < spec.parameters.size(); ++k) {
    const Parameter& p = spec.parameters[k];
    out[p.key] = p.low + unit[static_cast<Eigen::Index>(k)] * (p.high - p.low);
  }
  return out;
}

io::Json set_values(const CalibrationSpec& spec, const ParameterSet& set) {
  io::Json out = io::Json::object();
  for (std::size_t k = 0; k < spec.parameters.size(); ++k)
    out[spec.parameters[k].key] = set.values[k];
  return out;
}

io::Json predictions_json(const CalibrationSpec& spec, const Surrogate::Misfit& m) {
  io::Json out = io::Json::array();
  for (std::size_t t = 0; t < spec.targets.size(); ++t)
    out.push_back({{"target", spec.targets[t].name},
                   {"mean", m.predictions[t].mean},
                   {"sigma", m.predictions[t].sigma}});
  return out;
}

io::Json result_json(const CalibrationSpec& spec, const CalibrationOptions& options,
                     const CalibrationResult& result) {
  io::Json j;
  j["base"] = io::relative_to(spec.base_config, options.out_dir);
  j["budget"] = spec.runs;
  j["stopped_because"] = result.stopped_because;
  io::Json parameters = io::Json::array();
  for (const Parameter& p : spec.parameters)
    parameters.push_back(
        {{"key", p.key}, {"range", {p.low, p.high}}, {"shapes_bed", p.shapes_bed}});
  j["parameters"] = parameters;
  io::Json targets = io::Json::array();
  for (const Target& t : spec.targets) {
    io::Json entry = {{"name", t.name},   {"quantity", quantity_name(t.quantity)},
                      {"value", t.value}, {"error", t.error},
                      {"v0", t.v0},       {"gravity", t.gravity}};
    if (!t.fit.empty()) entry["fit"] = io::relative_to(t.fit, options.out_dir);
    targets.push_back(entry);
  }
  j["targets"] = targets;
  if (result.best) {
    const ParameterSet& best = result.sets[*result.best];
    j["best"] = set_values(spec, best);
    j["best_set"] = best.index;
    j["best_chi2"] = *best.chi2;
    j["targets_met"] = best.meets_targets;
  } else {
    j["best"] = nullptr;
  }
  if (result.region) {
    const Region& r = *result.region;
    io::Json region = {{"candidates", r.candidates},
                       {"points", r.points},
                       {"rule", "the surrogate's mean of every target within its error"}};
    if (r.points > 0) {
      region["low"] = parameter_values(spec, r.low);
      region["high"] = parameter_values(spec, r.high);
    }
    region["surrogate_best"] = parameter_values(spec, r.best);
    region["surrogate_best_expected_chi2"] = r.best_misfit.expected;
    region["surrogate_best_predictions"] = predictions_json(spec, r.best_misfit);
    j["region"] = region;
  } else {
    j["region"] = nullptr;
  }
  io::Json runs = io::Json::array();
  for (const ParameterSet& s : result.sets) {
    io::Json entry = {{"set", s.index}, {"origin", s.origin}, {"parameters", set_values(spec, s)}};
    io::Json folders = io::Json::array();
    for (std::size_t r = 0; r < s.runs.size(); ++r)
      folders.push_back(
          {{"label", s.runs[r]}, {"folder", io::relative_to(s.folders[r], options.out_dir)}});
    entry["runs"] = folders;
    io::Json outcome = io::Json::array();
    for (std::size_t t = 0; t < s.measured.size(); ++t) {
      if (!s.measured[t]) continue;
      const Measurement& m = *s.measured[t];
      outcome.push_back({{"target", spec.targets[t].name},
                         {"value", m.value},
                         {"error", m.error},
                         {"pull", (m.value - spec.targets[t].value) / spec.targets[t].error},
                         {"run", m.run}});
    }
    entry["outcome"] = outcome;
    if (s.chi2) entry["chi2"] = *s.chi2;
    entry["meets_targets"] = s.meets_targets;
    if (!s.error.empty()) entry["error"] = s.error;
    runs.push_back(entry);
  }
  j["runs"] = runs;
  return j;
}

std::string number(double v) {
  return fmt::format("{:.6g}", v);
}

// misfit.csv and misfit.md: one row per set.
void write_tables(const CalibrationSpec& spec, const CalibrationResult& result,
                  const std::filesystem::path& dir, std::vector<std::filesystem::path>& files) {
  std::string csv = "set,origin";
  std::string md = "| set | origin |";
  std::string rule = "|---|---|";
  for (const Parameter& p : spec.parameters) {
    csv += "," + p.key;
    md += " " + p.key + " |";
    rule += "---|";
  }
  for (const Target& t : spec.targets) {
    csv += "," + t.column + "," + t.column + "_err";
    md += fmt::format(" {} (target {} ± {}) |", t.name, number(t.value), number(t.error));
    rule += "---|";
  }
  csv += ",chi2\n";
  md += " χ² |\n" + rule + "---|\n";
  for (const ParameterSet& s : result.sets) {
    csv += fmt::format("{},{}", s.index, s.origin);
    md += fmt::format("| {} | {} |", s.index, s.origin);
    for (double v : s.values) {
      csv += "," + number(v);
      md += " " + number(v) + " |";
    }
    for (const std::optional<Measurement>& m : s.measured) {
      csv += m ? "," + number(m->value) + "," + number(m->error) : ",,";
      md += m ? fmt::format(" {} ± {} |", number(m->value), number(m->error)) : " – |";
    }
    csv += "," + (s.chi2 ? number(*s.chi2) : std::string()) + "\n";
    md += " " + (s.chi2 ? number(*s.chi2) : std::string("not measured")) + " |\n";
  }
  io::write_file_atomically(dir / "misfit.csv", [&](std::ostream& out) { out << csv; });
  io::write_file_atomically(dir / "misfit.md", [&](std::ostream& out) { out << md; });
  files.push_back(dir / "misfit.csv");
  files.push_back(dir / "misfit.md");
}

// The predicted misfit over the first two parameters (the others at the surrogate's best) as a
// map, with the sets run; over the first parameter alone when there is one.
void write_figure(const CalibrationSpec& spec, const CalibrationResult& result,
                  const Surrogate& surrogate, const std::filesystem::path& dir,
                  std::vector<std::filesystem::path>& files) {
  if (!io::gnuplot_available()) return;
  const Eigen::VectorXd centre = result.region->best;
  const auto scaled = [](const Parameter& p, double u) { return p.low + u * (p.high - p.low); };
  const auto log_chi2 = [](double chi2) { return std::log10(std::max(chi2, 1e-3)); };
  const Parameter& px = spec.parameters[0];
  std::vector<std::vector<double>> runs;
  for (const ParameterSet& s : result.sets)
    if (s.chi2)
      runs.push_back({s.values[0], s.values.size() > 1 ? s.values[1] : 0.0, log_chi2(*s.chi2)});
  std::string script =
      "set encoding utf8\nset title " +
      io::gnuplot_quote("calibration: the misfit χ² of the sets run, the surrogate's E[χ²]") + "\n";
  if (spec.parameters.size() == 1) {
    std::vector<std::vector<double>> curve;
    for (int i = 0; i <= 200; ++i) {
      Eigen::VectorXd u = centre;
      u[0] = i / 200.0;
      curve.push_back({scaled(px, u[0]), log_chi2(surrogate.misfit(u).expected)});
    }
    script += io::gnuplot_datablock("curve", curve) + io::gnuplot_datablock("runs", runs);
    script += fmt::format(
        "set xlabel {}\nset ylabel 'log10 χ²'\nset grid\n"
        "plot $curve using 1:2 with lines lw 2 title 'surrogate E[χ²]', "
        "$runs using 1:3 with points pt 7 ps 1.5 title 'sets run'\n",
        io::gnuplot_plain(px.key));
  } else {
    const Parameter& py = spec.parameters[1];
    std::vector<std::vector<double>> grid;
    constexpr int n = 80;
    for (int k = 0; k <= n; ++k)
      for (int i = 0; i <= n; ++i) {
        Eigen::VectorXd u = centre;
        u[0] = static_cast<double>(i) / n;
        u[1] = static_cast<double>(k) / n;
        grid.push_back(
            {scaled(px, u[0]), scaled(py, u[1]), log_chi2(surrogate.misfit(u).expected)});
      }
    script += io::gnuplot_datablock("grid", grid) + io::gnuplot_datablock("runs", runs);
    script += fmt::format(
        "set xlabel {}\nset ylabel {}\nset cblabel 'log10 χ²'\nset palette rgb 33,13,10\n"
        "set xrange [{}:{}]\nset yrange [{}:{}]\n"
        "plot $grid using 1:2:3 with image title 'surrogate E[χ²]', "
        "$runs using 1:2 with points pt 7 ps 1.8 lc 'black' title 'sets run', "
        "$runs using 1:2:(sprintf('%.2g', 10**$3)) with labels offset 0,1.2 textcolor 'black' "
        "notitle\n",
        io::gnuplot_plain(px.key), io::gnuplot_plain(py.key), px.low, px.high, py.low, py.high);
  }
  const std::vector<std::filesystem::path> outputs = {dir / "fig_misfit.png",
                                                      dir / "fig_misfit.svg"};
  io::render_gnuplot(script, outputs);
  files.insert(files.end(), outputs.begin(), outputs.end());
}

// The base config with the common overrides and the best set, as TOML.
void write_calibrated_config(const CalibrationSpec& spec, const CalibrationResult& result,
                             const CalibrationOptions& options,
                             std::vector<std::filesystem::path>& files) {
  if (!result.best) return;
  const ParameterSet& best = result.sets[*result.best];
  toml::table config;
  try {
    config = toml::parse_file(spec.base_config.string());
  } catch (const toml::parse_error& error) {
    fail("{}: {}", spec.base_config.string(), error.description());
  }
  std::vector<io::ConfigOverride> changes = spec.common_overrides;
  for (std::size_t k = 0; k < spec.parameters.size(); ++k)
    changes.push_back(io::make_override(spec.parameters[k].key, toml_float(best.values[k])));
  io::apply_overrides(config, changes, spec.base_config.string());
  std::ostringstream text;
  text << "# Made by gdrag calibrate: " << io::relative_to(spec.base_config, options.out_dir)
       << " (paths in it are relative to that file's folder)\n# with the best set of "
          "calibration.json (set "
       << best.index << ", chi2 " << number(*best.chi2) << "):\n";
  for (const std::string& line : assignments(changes)) text << "#   " << line << "\n";
  text << "\n" << config << "\n";
  io::write_file_atomically(options.out_dir / "calibrated.toml",
                            [&](std::ostream& out) { out << text.str(); });
  files.push_back(options.out_dir / "calibrated.toml");
}

void write_outputs(const CalibrationSpec& spec, const CalibrationOptions& options,
                   CalibrationResult& result) {
  result.files.clear();
  const std::optional<Surrogate> surrogate = surrogate_of(spec, result.sets);
  if (surrogate)
    result.region = consistent_region(
        *surrogate,
        candidate_points(static_cast<Eigen::Index>(spec.parameters.size()), kCandidates));
  io::write_json(options.out_dir / "calibration.json", result_json(spec, options, result));
  result.files.push_back(options.out_dir / "calibration.json");
  write_tables(spec, result, options.out_dir, result.files);
  if (surrogate) write_figure(spec, result, *surrogate, options.out_dir, result.files);
  write_calibrated_config(spec, result, options, result.files);
}

}  // namespace

CalibrationResult run_calibration(const CalibrationSpec& spec, const CalibrationOptions& options,
                                  campaign::CampaignRunner& runner, std::ostream& progress) {
  const std::filesystem::path state = options.out_dir / "calibration.json";
  if (std::filesystem::exists(state) && !options.resume && !options.report_only)
    fail("{} holds a calibration already: --resume continues it, or give another --out",
         options.out_dir.string());
  io::ensure_directory(options.out_dir);
  SetPlanner planner(spec, options);
  const Eigen::Index dims = static_cast<Eigen::Index>(spec.parameters.size());
  const std::vector<Eigen::VectorXd> candidates = candidate_points(dims, kCandidates);
  const std::size_t per_set = impacts_per_set(spec).size();
  const std::size_t budget_sets = static_cast<std::size_t>(spec.runs) / per_set;

  CalibrationResult result;
  for (std::size_t i = 0;; ++i) {
    if (i >= budget_sets) {
      result.stopped_because =
          fmt::format("the budget: {} impacts ({} sets of {})", spec.runs, budget_sets, per_set);
      break;
    }
    ParameterSet set;
    set.index = i;
    Eigen::VectorXd unit;
    if (i < static_cast<std::size_t>(spec.initial_sets)) {
      unit = halton_point(i + 1, dims);
      set.origin = "initial design";
    } else if (const std::optional<Surrogate> surrogate = surrogate_of(spec, result.sets)) {
      std::vector<Eigen::VectorXd> done;
      for (const ParameterSet& s : result.sets) done.push_back(s.unit);
      unit = next_point(*surrogate, done, candidates);
      set.origin = "surrogate";
    } else {
      unit = halton_point(i + 1, dims);  // too few sets measured for a surrogate yet
      set.origin = "initial design";
    }
    set.unit.resize(dims);
    for (Eigen::Index k = 0; k < dims; ++k) {
      const Parameter& p = spec.parameters[static_cast<std::size_t>(k)];
      set.values.push_back(parameter_value(p, unit[k]));
      set.unit[k] = (set.values.back() - p.low) / (p.high - p.low);
    }

    campaign::CampaignPlan plan = planner.plan(set);
    campaign::adopt_archived_runs(plan, options.archived);
    bool finished = true;
    for (const campaign::RunJob& run : plan.runs) finished = finished && campaign::is_finished(run);
    if (!finished && options.report_only) {
      result.stopped_because = fmt::format("set {} is not run yet (a report runs nothing)", i);
      break;
    }
    progress << fmt::format("calibrate: set {} ({}): {}\n", i, set.origin,
                            set_values(spec, set).dump());
    if (!finished) {
      const campaign::CampaignOutcome outcome =
          campaign::execute_campaign(plan, runner, std::nullopt, progress);
      if (!outcome.failures.empty()) {
        result.sets.push_back(set);
        result.stopped_because = fmt::format("set {} failed", i);
        write_outputs(spec, options, result);
        fail(
            "calibrate: set {} failed:\n  {}\nrerun with --resume to retry it (finished runs "
            "are kept)",
            i, fmt::join(outcome.failures, "\n  "));
      }
    }
    for (const campaign::RunJob& run : plan.runs) {
      set.runs.push_back(run.label);
      set.folders.push_back(run.results());
    }
    measure_set(spec, plan, set);
    progress << (set.chi2 ? fmt::format("calibrate: set {}: chi2 = {:.4g}{}\n", i, *set.chi2,
                                        set.meets_targets ? ", every target met" : "")
                          : fmt::format("calibrate: set {}: not measured: {}\n", i, set.error));
    result.sets.push_back(set);
    if (set.chi2 && (!result.best || *set.chi2 < *result.sets[*result.best].chi2))
      result.best = result.sets.size() - 1;
    write_outputs(spec, options, result);
    if (set.meets_targets) {
      result.stopped_because = fmt::format("set {} meets every target within its error", i);
      break;
    }
  }
  write_outputs(spec, options, result);
  return result;
}

}  // namespace gdrag::calibration
