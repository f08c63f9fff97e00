// `gdrag fit TRAJ.csv`: the drag-law fit of one trajectory (see docs/analysis.md).
#include <fmt/format.h>

#include "gdrag/analysis/figures.hpp"
#include "gdrag/analysis/trajectory_analysis.hpp"
#include "gdrag/cli/cli_support.hpp"
#include "gdrag/core/error.hpp"
#include "gdrag/io/atomic_file.hpp"

namespace gdrag::cli {
namespace {

struct FitArguments {
  std::string trajectory;
  analysis::AnalysisOptions options;
  std::vector<double> depth_range;
  double onset = 0.0;
  std::string out, plot, residuals;
};

void print_summary(const analysis::TrajectoryAnalysis& a) {
  const analysis::DragFit& f = a.fit;
  fmt::print("{}: onset at t = {:.6g} s ({}), {} points to {} (depth {:.4g}–{:.4g} m)\n", a.source,
             a.onset.time, a.onset.method, f.points, a.window.end_reason,
             a.window.depth[a.window.indices.front()], a.window.depth[a.window.indices.back()]);
  fmt::print("  gamma = {:.5g} ± {:.2g} kg/m   C_gd = {:.4f} ± {:.4f}\n", f.gamma, f.gamma_err,
             a.cgd, a.cgd_err);
  fmt::print("  kappa = {:.5g} ± {:.2g} N/m{}   v0 = {:.4f} ± {:.4f} m/s\n", f.kappa, f.kappa_err,
             f.kappa_fitted ? ""
             : a.kappa_held ? " (held: --kappa)"
                            : " (held: g = 0)",
             f.v0, f.v0_err);
  fmt::print("  residual rms {:.3g} m/s, R² {:.5f}\n", f.residual_rms, f.r_squared);
  if (f.bootstrap)
    fmt::print("  bootstrap ({} resamples, blocks of {}): gamma ± {:.2g}, C_gd ± {:.4f}\n",
               f.bootstrap->resamples, f.bootstrap->block_length, f.bootstrap->gamma_err,
               f.bootstrap->gamma_err / (a.bulk_density * a.area));
  if (a.stress.through_zero)
    fmt::print("  stress F/A vs rho_b v² after {:.0f} ms: slope {:.3f} ± {:.3f} ({} points)\n",
               a.stress.delay * 1e3, a.stress.through_zero->slope, a.stress.through_zero->slope_err,
               a.stress.stress.size());
  fmt::print("  initial force peak {:.4g} N at {:.2f} ms after onset\n", a.peak.force,
             a.peak.time_after_onset * 1e3);
  for (const std::string& warning : a.warnings) fmt::print("  warning: {}\n", warning);
}

}  // namespace

void add_fit_command(CLI::App& app) {
  auto args = std::make_shared<FitArguments>();
  CLI::App* cmd = app.add_subcommand(
      "fit", "Fit the drag law m dv/dt = m g - gamma v^2 - kappa z to one trajectory");
  analysis::MetaOverrides& given = args->options.overrides;
  cmd->add_option("trajectory", args->trajectory, "TRAJ.csv (with its sidecar TRAJ.json)")
      ->required();
  cmd->add_option("--mass", given.mass, "projectile mass, kg (wins over the sidecar)");
  cmd->add_option("--diameter", given.diameter, "projectile diameter, m");
  cmd->add_option("--bulk-density", given.bulk_density, "bed bulk density, kg/m^3");
  cmd->add_option("--gravity", given.gravity, "gravity, m/s^2 (magnitude)");
  cmd->add_option("--onset", args->onset, "impact onset time, s (default: detected)");
  cmd->add_option("--skip-time", args->options.window.skip_time,
                  "s after onset left out of the fit");
  cmd->add_option("--depth-range", args->depth_range, "fit only depths MIN MAX, m")->expected(2);
  cmd->add_option("--bootstrap", args->options.bootstrap, "block-bootstrap resamples (0: none)");
  cmd->add_option("--seed", args->options.seed, "bootstrap seed");
  cmd->add_flag("--free-kappa", args->options.free_kappa, "fit kappa also at g = 0");
  cmd->add_option("--kappa", args->options.kappa,
                  "hold kappa at this value, N/m (e.g. s g~ from the 1 g runs), at any gravity")
      ->excludes("--free-kappa");
  cmd->add_option("--bins", args->options.profile_bins, "depth bins of the C_gd profile");
  cmd->add_option("--delay", args->options.stress_delay, "s after onset before the stress fit");
  cmd->add_option("--out", args->out, "write the results as JSON (FIT.json)");
  cmd->add_option("--plot", args->plot, "draw v(z) with the fit (.png or .svg)");
  cmd->add_option("--residuals", args->residuals, "write depth, speed, model, residual (CSV)");
  set_action(*cmd, [args, cmd] {
    if (cmd->count("--onset") > 0) args->options.onset.time = args->onset;
    if (args->depth_range.size() == 2) {
      if (!(args->depth_range[0] < args->depth_range[1]))
        fail("--depth-range: MIN {} must be below MAX {}", args->depth_range[0],
             args->depth_range[1]);
      args->options.window.depth_min = args->depth_range[0];
      args->options.window.depth_max = args->depth_range[1];
    }
    const analysis::TrajectoryAnalysis result =
        analysis::analyze_trajectory_file(args->trajectory, args->options);
    print_summary(result);
    if (!args->out.empty()) {
      // FIT.json names its trajectory as seen from its own folder.
      analysis::TrajectoryAnalysis named = result;
      named.source =
          io::relative_to(args->trajectory, std::filesystem::absolute(args->out).parent_path());
      io::write_json(args->out, analysis::analysis_to_json(named));
    }
    if (!args->residuals.empty()) analysis::write_residuals(args->residuals, result);
    if (!args->plot.empty()) analysis::plot_fit(result, {args->plot});
  });
}

}  // namespace gdrag::cli
