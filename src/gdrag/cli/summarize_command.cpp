// `gdrag summarize DIRS...`: the cross-run analysis (see docs/analysis.md).
#include <fmt/format.h>

#include "gdrag/analysis/run_summary.hpp"
#include "gdrag/cli/cli_support.hpp"

namespace gdrag::cli {

void add_summarize_command(CLI::App& app) {
  auto dirs = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>("summary");
  auto options = std::make_shared<analysis::SummaryOptions>();
  auto no_figures = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand(
      "summarize", "Fit many runs, the scaling laws, and write the table and the paper's figures");
  cmd->add_option("dirs", *dirs, "run folders (trajectory.csv + trajectory.json [+ run.json])")
      ->required();
  cmd->add_option("--out", *out, "output folder")->capture_default_str();
  cmd->add_option("--restitution", options->restitution, "e of the Fig. 3 band at 1 + e")
      ->capture_default_str();
  cmd->add_option("--reference-speed", options->scaling.peak_reference_speed,
                  "v_b of F_p = w (v0/v_b)^beta, m/s")
      ->capture_default_str();
  cmd->add_option("--delay", options->analysis.stress_delay, "s after onset before the stress fit")
      ->capture_default_str();
  cmd->add_flag("--no-figures", *no_figures, "write the tables only");
  set_action(*cmd, [dirs, out, options, no_figures] {
    options->figures = !*no_figures;
    std::vector<std::filesystem::path> paths(dirs->begin(), dirs->end());
    const analysis::Summary s = analysis::summarize_runs(paths, *options, *out);
    std::size_t fitted = 0;
    for (const auto& run : s.runs) {
      if (run.analysis)
        ++fitted;
      else
        fmt::print("  {}: failed: {}\n", run.name, run.error);
    }
    fmt::print("{} of {} runs fitted\n", fitted, s.runs.size());
    for (const auto& g : s.laws.groups)
      fmt::print("  g~ = {:.3g}, rho_b = {:.4g}: C_gd = {:.3f} ± {:.3f} ({} runs)\n", g.g_tilde,
                 g.bulk_density, g.cgd.mean, g.cgd.error, g.cgd.points);
    if (s.laws.k && s.laws.c_inf)
      fmt::print("  C'_gd = k/v0 + C_inf: k = {:.3f} ± {:.3f} m/s, C_inf = {:.3f} ± {:.3f}\n",
                 s.laws.k->mean, s.laws.k->error, s.laws.c_inf->mean, s.laws.c_inf->error);
    if (s.laws.stress_through_zero)
      fmt::print("  stress slope (g = 0, through zero): {:.3f} ± {:.3f}\n",
                 s.laws.stress_through_zero->slope, s.laws.stress_through_zero->slope_err);
    for (const auto& p : s.laws.peaks)
      fmt::print("  F_p/rho_b = w (v0/v_b)^beta at g~ = {:.3g}: beta = {:.2f} ± {:.2f}\n",
                 p.g_tilde, p.beta, p.beta_err);
    fmt::print("wrote {} files to {}\n", s.files.size(), *out);
  });
}

}  // namespace gdrag::cli
