#pragma once
// The cross-run analysis as one call: read each run folder, fit it, fit the scaling laws, write
// the table (CSV, Markdown, JSON) and the paper's figures. `gdrag summarize` and the campaign
// runner both call summarize_runs().
//
// A run folder holds trajectory.csv + trajectory.json and optionally run.json with labels:
//   {"label": "...", "g_tilde": 0, "material": "P9230", "bed": "..."}
// g_tilde defaults to gravity / 9.81 from the sidecar.
#include <filesystem>
#include <string>
#include <vector>

#include "gdrag/analysis/scaling_laws.hpp"

namespace gdrag::analysis {

struct SummaryOptions {
  AnalysisOptions analysis;
  ScalingOptions scaling;
  double earth_gravity = 9.81;  // m/s², for g̃ when run.json has none
  double restitution = 0.4;     // e of the Fig. 3 band at 1 + e (the paper's e ≈ 0.4)
  double band_halfwidth =
      0.1;  // relative half-width of the Fig. 3 bands (ρ_b's uncertainty; *assumed*)
  bool figures = true;
};

struct Summary {
  std::vector<RunRecord> runs;
  ScalingLaws laws;
  std::vector<std::filesystem::path> files;  // everything written
};

// Reads and fits one run folder; a failed fit is recorded in RunRecord::error, not thrown.
// UserError only for a folder that is not a run (no trajectory.csv).
RunRecord analyze_run(const std::filesystem::path& dir, const SummaryOptions& options);

// Writes into out_dir: summary.csv, summary.md, summary.json and, with figures,
// fig2_vz, fig3_cgd, fig4_stress, fig5_peak (and fig6_kappa, κ against g̃, when a bed has
// runs at two gravities or more) as .png and .svg. UserError when no run could be
// fitted (the message lists why each failed).
Summary summarize_runs(const std::vector<std::filesystem::path>& dirs,
                       const SummaryOptions& options, const std::filesystem::path& out_dir);

// One figure as gnuplot commands, before the palette (linetype N is colour N) and the terminal.
struct SummaryFigure {
  std::string stem;  // fig2_vz, fig3_cgd, fig4_stress, fig5_peak, fig6_kappa
  std::string script;
  int width = 900, height = 650;  // pixels
};

// What write_summary_figures() renders: one colour per launch speed (the sidecar's v0 to
// 0.01 m/s, else the fitted one), the same in every panel and figure, and no two series of one
// panel in the same colour.
std::vector<SummaryFigure> summary_figure_scripts(const std::vector<RunRecord>& runs,
                                                  const ScalingLaws& laws,
                                                  const SummaryOptions& options);

// The figures alone (called by summarize_runs).
std::vector<std::filesystem::path> write_summary_figures(const std::vector<RunRecord>& runs,
                                                         const ScalingLaws& laws,
                                                         const SummaryOptions& options,
                                                         const std::filesystem::path& out_dir);

}  // namespace gdrag::analysis
