#include "gdrag/analysis/run_summary.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "gdrag/core/error.hpp"
#include "gdrag/io/atomic_file.hpp"
#include "gdrag/io/csv.hpp"

namespace gdrag::analysis {
namespace {

const std::vector<std::string> kColumns = {"run",
                                           "material",
                                           "bed",
                                           "g_tilde",
                                           "bulk_density",
                                           "v0",
                                           "v0_err",
                                           "gamma",
                                           "gamma_err",
                                           "kappa",
                                           "kappa_err",
                                           "cgd",
                                           "cgd_err",
                                           "stress_slope",
                                           "stress_slope_err",
                                           "peak_force",
                                           "peak_time",
                                           "peak_per_density",
                                           "points",
                                           "status",
                                           "wall_time",
                                           "particle_steps_per_second"};

std::string text_label(const io::Json& labels, const char* key, const std::string& fallback) {
  if (!labels.contains(key)) return fallback;
  const io::Json& value = labels[key];
  return value.is_string() ? value.get<std::string>() : value.dump();
}

io::Json optional_line(const std::optional<Line>& line) {
  if (!line) return nullptr;
  return {{"slope", line->slope},
          {"slope_err", line->slope_err},
          {"intercept", line->intercept},
          {"intercept_err", line->intercept_err},
          {"points", line->points}};
}

io::Json mean_json(const MeanValue& m) {
  return {{"mean", m.mean}, {"error", m.error}, {"spread", m.spread}, {"runs", m.points}};
}

io::Json laws_json(const ScalingLaws& laws, const std::vector<RunRecord>& runs) {
  io::Json json;
  io::Json groups = io::Json::array();
  for (const DragGroup& g : laws.groups) {
    io::Json names = io::Json::array();
    for (std::size_t i : g.runs) names.push_back(runs[i].name);
    groups.push_back({{"g_tilde", g.g_tilde},
                      {"bulk_density", g.bulk_density},
                      {"runs", names},
                      {"cgd", mean_json(g.cgd)},
                      {"inverse_speed_fit", optional_line(g.inverse_speed)},
                      {"kappa", g.kappa ? mean_json(*g.kappa) : io::Json(nullptr)},
                      {"kappa_over_rho_g_area",
                       g.kappa_scaled ? mean_json(*g.kappa_scaled) : io::Json(nullptr)}});
  }
  json["cgd_groups"] = groups;
  json["k"] = laws.k ? mean_json(*laws.k) : io::Json(nullptr);
  json["c_inf"] = laws.c_inf ? mean_json(*laws.c_inf) : io::Json(nullptr);
  json["stress"] = {{"points", laws.stress_points},
                    {"through_zero", optional_line(laws.stress_through_zero)},
                    {"free", optional_line(laws.stress_free)}};
  io::Json peaks = io::Json::array();
  for (const PeakLaw& p : laws.peaks)
    peaks.push_back({{"g_tilde", p.g_tilde},
                     {"beta", p.beta},
                     {"beta_err", p.beta_err},
                     {"w", p.w},
                     {"w_err", p.w_err},
                     {"runs", p.points}});
  json["peak_laws"] = {{"reference_speed", laws.peak_reference_speed}, {"fits", peaks}};
  io::Json kappa_laws = io::Json::array();
  for (const KappaLaw& k : laws.kappa_laws)
    kappa_laws.push_back({{"material", k.material},
                          {"slope", k.line.slope},
                          {"slope_err", k.line.slope_err},
                          {"runs", k.line.points}});
  json["kappa_laws"] = kappa_laws;
  return json;
}

std::vector<std::string> table_row(const RunRecord& run) {
  if (!run.analysis) {
    std::vector<std::string> row(kColumns.size(), "");
    row[0] = run.name;
    row[1] = run.material;
    row[2] = run.bed;
    row[3] = fmt::format("{}", run.g_tilde);
    const auto status = std::find(kColumns.begin(), kColumns.end(), "status");
    row[static_cast<std::size_t>(status - kColumns.begin())] = "failed: " + run.error;
    return row;
  }
  const TrajectoryAnalysis& a = *run.analysis;
  const auto& s = a.stress.through_zero;
  auto number = [](double v) { return fmt::format("{:.6g}", v); };
  return {run.name,
          run.material,
          run.bed,
          number(run.g_tilde),
          number(a.bulk_density),
          number(a.fit.v0),
          number(a.fit.v0_err),
          number(a.fit.gamma),
          number(a.fit.gamma_err),
          number(a.fit.kappa),
          number(a.fit.kappa_err),
          number(a.cgd),
          number(a.cgd_err),
          s ? number(s->slope) : "",
          s ? number(s->slope_err) : "",
          number(a.peak.force),
          number(a.peak.time_after_onset),
          number(a.peak.force / a.bulk_density),
          fmt::format("{}", a.fit.points),
          a.warnings.empty() ? "ok" : "warning: " + a.warnings.front(),
          run.cost ? number(run.cost->wall_time) : "",
          run.cost ? number(run.cost->particle_steps_per_second) : ""};
}

std::string csv_cell(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

std::string error_text(const std::optional<MeanValue>& m) {
  return m ? fmt::format("{:.3f} ± {:.3f}", m->mean, m->error) : "n/a";
}

std::string markdown(const std::vector<RunRecord>& runs, const ScalingLaws& laws) {
  std::string md =
      "# Drag-law summary\n\n| run | material | g̃ | ρ_b (kg/m³) | v0 (m/s) | C_gd | "
      "κ (N/m) | stress slope | F_p (N) | status | wall (s) | particle-steps/s |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const RunRecord& run : runs) {
    const std::string cost = run.cost ? fmt::format("{:.1f} | {:.3g}", run.cost->wall_time,
                                                    run.cost->particle_steps_per_second)
                                      : " | ";
    if (!run.analysis) {
      md += fmt::format("| {} | {} | {:.3g} | | | | | | | failed: {} | {} |\n", run.name,
                        run.material, run.g_tilde, run.error, cost);
      continue;
    }
    const TrajectoryAnalysis& a = *run.analysis;
    const auto& s = a.stress.through_zero;
    md += fmt::format(
        "| {} | {} | {:.3g} | {:.4g} | {:.3f} | {:.3f} ± {:.3f} | {:.3g} | {} | {:.4g} | {} | {} "
        "|\n",
        run.name, run.material, run.g_tilde, a.bulk_density, a.fit.v0, a.cgd, a.cgd_err,
        a.fit.kappa, s ? fmt::format("{:.3f} ± {:.3f}", s->slope, s->slope_err) : "n/a",
        a.peak.force, a.warnings.empty() ? "ok" : "warning", cost);
  }
  md += "\n## Scaling laws\n\n| law | ours | paper |\n|---|---|---|\n";
  for (const DragGroup& g : laws.groups) {
    md += fmt::format(
        "| C_gd, g̃ = {:.3g}, ρ_b = {:.4g} | {:.3f} ± {:.3f} (spread {:.3f}, {} runs) | {} |\n",
        g.g_tilde, g.bulk_density, g.cgd.mean, g.cgd.error, g.cgd.spread, g.cgd.points,
        g.g_tilde < 0.01 ? "1.2 ± 0.2 (exp.), 1.22 ± 0.01 (sim.)" : "");
    if (g.inverse_speed)
      md += fmt::format(
          "| C'_gd = k/v0 + C∞, g̃ = {:.3g}, ρ_b = {:.4g} | k = {:.3f} ± {:.3f} m/s, C∞ = {:.3f} ± "
          "{:.3f} | |\n",
          g.g_tilde, g.bulk_density, g.inverse_speed->slope, g.inverse_speed->slope_err,
          g.inverse_speed->intercept, g.inverse_speed->intercept_err);
    if (g.kappa)
      md += fmt::format(
          "| κ, g̃ = {:.3g}, ρ_b = {:.4g} | {:.3f} N/m (spread {:.3f}); κ/(ρ_b g A) = {:.2f} | |\n",
          g.g_tilde, g.bulk_density, g.kappa->mean, g.kappa->spread, g.kappa_scaled->mean);
  }
  md += fmt::format("| k (average of the fits) | {} m/s | 2.1 m/s |\n", error_text(laws.k));
  md += fmt::format("| C∞ (average of the fits) | {} | 1.3 |\n", error_text(laws.c_inf));
  if (laws.stress_through_zero)
    md += fmt::format(
        "| F_d0/A vs ρ_b v², g̃ = 0, through zero | {:.3f} ± {:.3f} ({} points) | 1.2 ± 0.2 (exp.), "
        "1.12 ± 0.02 (sim.) |\n",
        laws.stress_through_zero->slope, laws.stress_through_zero->slope_err, laws.stress_points);
  for (const PeakLaw& p : laws.peaks)
    md += fmt::format(
        "| F_p/ρ_b = w (v0/v_b)^β, g̃ = {:.3g} (v_b = {} m/s) | β = {:.2f} ± {:.2f}, w = {:.3g} ± "
        "{:.2g} | β = {} |\n",
        p.g_tilde, laws.peak_reference_speed, p.beta, p.beta_err, p.w, p.w_err,
        p.g_tilde < 0.01 ? "1.6 ± 0.4" : "1.3 ± 0.1 (1 g)");
  for (const KappaLaw& k : laws.kappa_laws)
    md += fmt::format("| κ = s g̃{} | s = {:.3f} ± {:.3f} N/m ({} runs) | |\n",
                      k.material.empty() ? "" : ", " + k.material, k.line.slope, k.line.slope_err,
                      k.line.points);
  return md;
}

// The impact stage's cost from a `gdrag run` summary.json; nothing when the file is absent or
// is not one (an IMU or camera run has none).
std::optional<RunRecord::Cost> simulation_cost(const std::filesystem::path& file) {
  if (!std::filesystem::exists(file)) return std::nullopt;
  const io::Json summary = io::read_json(file);
  if (!summary.is_object() || !summary.contains("stages") || !summary["stages"].is_array())
    return std::nullopt;
  for (const io::Json& stage : summary["stages"]) {
    if (!stage.is_object() || stage.value("stage", "") != "impact") continue;
    RunRecord::Cost cost;
    cost.wall_time = stage.value("wall_time", 0.0);
    cost.particle_steps_per_second = stage.value("particle_steps_per_second", 0.0);
    cost.steps = stage.value("steps", std::uint64_t{0});
    cost.threads = summary.value("threads", 0);
    return cost;
  }
  return std::nullopt;
}

}  // namespace

RunRecord analyze_run(const std::filesystem::path& dir, const SummaryOptions& options) {
  const std::filesystem::path csv = dir / "trajectory.csv";
  if (!std::filesystem::exists(csv))
    fail("{}: not a run folder: it has no trajectory.csv", dir.string());
  RunRecord run;
  run.name =
      dir.filename().empty() ? dir.parent_path().filename().string() : dir.filename().string();
  io::Json labels = io::Json::object();
  if (std::filesystem::exists(dir / "run.json")) labels = io::read_json(dir / "run.json");
  run.name = text_label(labels, "label", run.name);
  run.material = text_label(labels, "material", "");
  run.bed = text_label(labels, "bed", "");
  try {
    run.cost = simulation_cost(dir / "summary.json");
    const io::Trajectory trajectory = io::read_trajectory(csv);
    run.launch_speed = trajectory.meta.v0;
    if (labels.contains("g_tilde") && labels["g_tilde"].is_number()) {
      run.g_tilde = labels["g_tilde"].get<double>();
    } else {
      const std::optional<double> g = options.analysis.overrides.gravity
                                          ? options.analysis.overrides.gravity
                                          : trajectory.meta.gravity;
      run.g_tilde = g ? *g / options.earth_gravity : 0.0;
    }
    run.analysis = analyze_trajectory(trajectory, options.analysis, csv.string());
  } catch (const UserError& error) {
    run.error = error.what();
  }
  return run;
}

Summary summarize_runs(const std::vector<std::filesystem::path>& dirs,
                       const SummaryOptions& options, const std::filesystem::path& out_dir) {
  Summary summary;
  std::string failures;
  for (const auto& dir : dirs) {
    summary.runs.push_back(analyze_run(dir, options));
    if (!summary.runs.back().analysis) failures += "\n  " + summary.runs.back().error;
  }
  const bool any = std::any_of(summary.runs.begin(), summary.runs.end(),
                               [](const RunRecord& r) { return r.analysis.has_value(); });
  if (!any) fail("summarize: none of the {} runs could be fitted:{}", dirs.size(), failures);
  summary.laws = fit_scaling_laws(summary.runs, options.scaling);

  io::ensure_directory(out_dir);
  const auto csv = out_dir / "summary.csv";
  io::write_file_atomically(csv, [&](std::ostream& out) {
    out << fmt::format("{}\n", fmt::join(kColumns, ","));
    for (const RunRecord& run : summary.runs) {
      std::vector<std::string> cells;
      for (const std::string& cell : table_row(run)) cells.push_back(csv_cell(cell));
      out << fmt::format("{}\n", fmt::join(cells, ","));
    }
  });
  const auto md = out_dir / "summary.md";
  io::write_file_atomically(
      md, [&](std::ostream& out) { out << markdown(summary.runs, summary.laws); });
  const auto json = out_dir / "summary.json";
  io::Json runs = io::Json::array();
  for (const RunRecord& run : summary.runs)
    runs.push_back({{"run", run.name},
                    {"material", run.material},
                    {"bed", run.bed},
                    {"g_tilde", run.g_tilde},
                    {"simulation", run.cost ? io::Json{{"wall_time", run.cost->wall_time},
                                                       {"particle_steps_per_second",
                                                        run.cost->particle_steps_per_second},
                                                       {"steps", run.cost->steps},
                                                       {"threads", run.cost->threads}}
                                            : io::Json(nullptr)},
                    {"fit", run.analysis ? analysis_to_json(*run.analysis) : io::Json(nullptr)},
                    {"error", run.error.empty() ? io::Json(nullptr) : io::Json(run.error)}});
  io::write_json(json, {{"runs", runs}, {"laws", laws_json(summary.laws, summary.runs)}});
  summary.files = {csv, md, json};
  if (options.figures) {
    const auto figures = write_summary_figures(summary.runs, summary.laws, options, out_dir);
    summary.files.insert(summary.files.end(), figures.begin(), figures.end());
  }
  return summary;
}

}  // namespace gdrag::analysis
