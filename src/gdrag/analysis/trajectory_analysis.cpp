#include "gdrag/analysis/trajectory_analysis.hpp"

#include <cmath>
#include <numbers>

#include "gdrag/core/error.hpp"
#include "gdrag/io/atomic_file.hpp"
#include "gdrag/io/csv.hpp"

namespace gdrag::analysis {
namespace {

// The override, else the sidecar's value; it must pass `valid`.
double required_value(const std::optional<double>& override_value,
                      const std::optional<double>& sidecar_value, const char* key,
                      const char* option, const std::string& source, bool positive) {
  const std::optional<double> value = override_value ? override_value : sidecar_value;
  if (!value)
    fail("{}: '{}' is unknown: put it in the sidecar {} or give {}", source, key,
         io::sidecar_path(source).string(), option);
  if (!std::isfinite(*value) || (positive ? *value <= 0.0 : *value < 0.0))
    fail("{}: {} must be {} (got {}); check {} or the sidecar", source, key,
         positive ? "positive" : "zero or positive", *value, option);
  return *value;
}

io::Json line_json(const std::optional<Line>& line, bool with_intercept) {
  if (!line) return nullptr;
  io::Json json = {{"slope", line->slope}, {"slope_err", line->slope_err}};
  if (with_intercept) {
    json["intercept"] = line->intercept;
    json["intercept_err"] = line->intercept_err;
  }
  return json;
}

}  // namespace

TrajectoryAnalysis analyze_trajectory(const io::Trajectory& trajectory,
                                      const AnalysisOptions& options, const std::string& source) {
  TrajectoryAnalysis a;
  a.source = source;
  const io::TrajectoryMeta& meta = trajectory.meta;
  const MetaOverrides& given = options.overrides;
  a.mass = required_value(given.mass, meta.mass, "mass", "--mass", source, true);
  a.diameter =
      required_value(given.diameter, meta.diameter, "diameter", "--diameter", source, true);
  a.bulk_density = required_value(given.bulk_density, meta.bulk_density, "bulk_density",
                                  "--bulk-density", source, true);
  a.gravity = required_value(given.gravity, meta.gravity, "gravity", "--gravity", source, false);
  a.area = std::numbers::pi * a.diameter * a.diameter / 4.0;
  if (trajectory.samples.size() < options.window.min_points)
    fail("{}: {} samples are too few for a fit (at least {})", source, trajectory.samples.size(),
         options.window.min_points);

  a.motion = vertical_motion(trajectory, a.mass, a.gravity);
  // A record whose maker found its impact (an IMU reconstruction's phases) says when in the
  // sidecar's impact_time; a given --onset still wins.
  OnsetOptions onset_options = options.onset;
  const bool from_sidecar = !onset_options.time && meta.extra.contains("impact_time") &&
                            meta.extra["impact_time"].is_number();
  if (from_sidecar) onset_options.time = meta.extra["impact_time"].get<double>();
  a.onset = detect_onset(a.motion, a.gravity, onset_options, source);
  if (from_sidecar) a.onset.method = "sidecar impact_time";
  a.window = select_window(a.motion, a.onset, a.diameter, meta.surface_z, meta.floor_z,
                           options.window, source);
  a.entry_depth = a.window.depth[a.onset.index];

  DragFitData data{{}, {}, a.entry_depth, a.mass, a.gravity};
  for (std::size_t i : a.window.indices) {
    data.depth.push_back(a.window.depth[i]);
    data.speed.push_back(a.motion.speed[i]);
  }
  DragFitOptions fit_options;
  fit_options.fit_kappa =
      !options.kappa && (a.gravity >= options.microgravity || options.free_kappa);
  fit_options.held_kappa = options.kappa.value_or(0.0);
  a.kappa_held = options.kappa.has_value();
  fit_options.initial_gamma = 1.2 * a.bulk_density * a.area;  // the paper's C_gd ≈ 1.2
  fit_options.bootstrap = options.bootstrap;
  fit_options.seed = options.seed;
  a.fit = fit_drag_law(data, fit_options);
  a.cgd = a.fit.gamma / (a.bulk_density * a.area);
  a.cgd_err = a.fit.gamma_err / (a.bulk_density * a.area);

  ProfileInput profile{
      data.depth, data.speed, {}, a.mass, a.gravity, a.fit.kappa, a.bulk_density * a.area, a.cgd};
  if (a.motion.force_source != ForceSource::velocity_derivative)
    for (std::size_t i : a.window.indices) profile.drag_force.push_back(a.motion.drag_force[i]);
  a.profile = local_drag_profile(profile, options.profile_bins);
  if (a.profile.curvature_warning) a.warnings.push_back(*a.profile.curvature_warning);
  if (a.fit.residual_autocorrelation > 0.5)
    a.warnings.push_back(fmt::format(
        "the residuals are correlated (lag-1 autocorrelation {:.2f}): the covariance errors are "
        "too small; use --bootstrap for block-bootstrap errors",
        a.fit.residual_autocorrelation));

  StressSeries series;
  for (std::size_t i = a.onset.index; i <= a.window.last; ++i) {
    series.time.push_back(a.motion.time[i] - a.onset.time);
    series.speed.push_back(a.motion.speed[i]);
    series.drag_force.push_back(a.motion.drag_force[i]);
  }
  a.stress = effective_stress(series, options.stress_delay, a.area, a.bulk_density);
  a.peak = initial_force_peak(series, options.peak_window, options.peak_smoothing);
  return a;
}

TrajectoryAnalysis analyze_trajectory_file(const std::filesystem::path& csv,
                                           const AnalysisOptions& options) {
  return analyze_trajectory(io::read_trajectory(csv), options, csv.string());
}

io::Json analysis_to_json(const TrajectoryAnalysis& a) {
  const DragFit& f = a.fit;
  io::Json json = {{"gamma", f.gamma},
                   {"gamma_err", f.gamma_err},
                   {"kappa", f.kappa},
                   {"kappa_err", f.kappa_err},
                   {"kappa_fitted", f.kappa_fitted},
                   {"cgd", a.cgd},
                   {"cgd_err", a.cgd_err},
                   {"v0", f.v0},
                   {"v0_err", f.v0_err},
                   {"onset_time", a.onset.time}};
  if (a.kappa_held) json["kappa_held"] = true;  // given with --kappa (absent otherwise)
  json["source"] = a.source;
  json["inputs"] = {{"mass", a.mass},
                    {"diameter", a.diameter},
                    {"bulk_density", a.bulk_density},
                    {"gravity", a.gravity},
                    {"area", a.area}};
  json["onset"] = {
      {"method", a.onset.method}, {"noise", a.onset.noise}, {"threshold", a.onset.threshold}};
  json["window"] = {{"depth_reference", a.window.depth_reference},
                    {"entry_depth", a.entry_depth},
                    {"start_time", a.motion.time[a.window.indices.front()]},
                    {"end_time", a.motion.time[a.window.indices.back()]},
                    {"depth_min", a.window.depth[a.window.indices.front()]},
                    {"depth_max", a.window.depth[a.window.indices.back()]},
                    {"end_reason", a.window.end_reason},
                    {"points", f.points}};
  json["goodness"] = {{"dof", f.dof},
                      {"residual_rms", f.residual_rms},
                      {"r_squared", f.r_squared},
                      {"residual_autocorrelation", f.residual_autocorrelation},
                      {"iterations", f.iterations}};
  json["covariance"] = {{f.covariance(0, 0), f.covariance(0, 1), f.covariance(0, 2)},
                        {f.covariance(1, 0), f.covariance(1, 1), f.covariance(1, 2)},
                        {f.covariance(2, 0), f.covariance(2, 1), f.covariance(2, 2)}};
  json["bootstrap"] = nullptr;
  if (f.bootstrap)
    json["bootstrap"] = {{"resamples", f.bootstrap->resamples},
                         {"block_length", f.bootstrap->block_length},
                         {"gamma_err", f.bootstrap->gamma_err},
                         {"kappa_err", f.bootstrap->kappa_err},
                         {"v0_err", f.bootstrap->v0_err},
                         {"cgd_err", f.bootstrap->gamma_err / (a.bulk_density * a.area)}};
  io::Json bins = io::Json::array();
  for (const ProfileBin& b : a.profile.bins)
    bins.push_back({{"depth_min", b.depth_min},
                    {"depth_max", b.depth_max},
                    {"points", b.points},
                    {"cgd", b.cgd},
                    {"cgd_err", b.cgd_err}});
  json["profile"] = {{"method", a.profile.method},
                     {"chi_squared_per_dof", a.profile.chi_squared_per_dof},
                     {"bins", bins}};
  json["stress"] = {{"delay", a.stress.delay},
                    {"points", a.stress.stress.size()},
                    {"through_zero", line_json(a.stress.through_zero, false)},
                    {"free", line_json(a.stress.free, true)}};
  json["force_peak"] = {{"force", a.peak.force},
                        {"time_after_onset", a.peak.time_after_onset},
                        {"per_bulk_density", a.peak.force / a.bulk_density},
                        {"force_source", to_string(a.motion.force_source)}};
  json["warnings"] = a.warnings;
  return json;
}

void write_residuals(const std::filesystem::path& csv, const TrajectoryAnalysis& a) {
  io::write_file_atomically(csv, [&](std::ostream& out) {
    io::CsvWriter writer(out, {"time", "depth", "speed", "model", "residual"});
    for (std::size_t k = 0; k < a.window.indices.size(); ++k) {
      const std::size_t i = a.window.indices[k];
      writer.row(a.motion.time[i], a.window.depth[i], a.motion.speed[i], a.fit.model[k],
                 a.fit.residuals[k]);
    }
  });
}

}  // namespace gdrag::analysis
